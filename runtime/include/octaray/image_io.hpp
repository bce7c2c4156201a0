// octaray::import: image files through OpenImageIO.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>
#include <glm/vec3.hpp>

#include "octaray/render.hpp"
#include "octaray/result.hpp"

namespace octaray {

// An RGB image, row 0 at the top.
struct Image {
  int width = 0, height = 0;
  std::vector<glm::vec3> rgb{};  // linear 0..1 (PNGs are decoded from sRGB)
};

// Writes linear RGB by extension: .png as 8-bit sRGB (clamped), .exr as
// 32-bit float linear; anything OpenImageIO knows otherwise. Written to a
// temporary name and renamed, so an existing file is replaced whole or not at all.
Status save_image(const std::filesystem::path& path, int width, int height, std::span<const glm::vec3> linear_rgb);

// Writes per-pixel hit data as a float EXR with channels
//   t          distance from the camera to the hit, world units (+inf on a miss)
//   x, y, z    the hit node's lowest corner, finest-level voxels (-1 on a miss)
//   level      the hit node's tree level, 0 = root (-1 on a miss)
//   iterations loop steps of the ray
Status save_aov_exr(const std::filesystem::path& path, int width, int height, std::span<const PixelHit> hits);

// The most pixels load_image reads (16384 x 16384): a header may claim any size.
inline constexpr std::uint64_t k_max_image_pixels = 1ull << 28;
// Reads an image as linear RGB (8- and 16-bit integer files are taken as
// sRGB, float files as linear). Errors: missing, unreadable, empty, or
// larger than k_max_image_pixels.
Result<Image> load_image(const std::filesystem::path& path);

// sRGB encoding of one linear channel (clamped to 0..1).
float linear_to_srgb(float linear);
float srgb_to_linear(float encoded);

}  // namespace octaray
