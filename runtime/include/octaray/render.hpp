// octaray: render settings shared by the CPU reference and the GPU renderer,
// and the CPU raycaster (multithreaded, deterministic).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "octaray/camera.hpp"
#include "octaray/limits.hpp"
#include "octaray/result.hpp"
#include "octaray/svo.hpp"

namespace octaray {

enum class RenderMode {
  shaded,      // Cook-Torrance, one sun + ambient, optional shadows
  normals,     // normal * 0.5 + 0.5
  iterations,  // heat map of loop steps per ray (red at 128)
  depth,       // 1 - view depth / far
  lod,         // heat map of the hit node's tree level
};

// "shaded", "normals", "iterations", "depth", "lod".
Result<RenderMode> render_mode_from_string(std::string_view name);
std::string_view to_string(RenderMode mode);

// What a frame looks like. Defaults give a good picture of any scene.
struct RenderSettings {
  RenderMode mode = RenderMode::shaded;
  float lod_bias = 1.0f;        // stop at nodes smaller than lod_bias pixels; 0 = off
  int max_iterations = 4096;    // loop steps per ray, 1..1<<20; a ray past it is a miss
  bool shadows = false;         // hard shadow ray to the sun
  glm::vec3 sun_direction{0.45f, 0.8f, 0.35f};  // towards the sun, world space (normalised)
  glm::vec3 sun_color{2.6f, 2.45f, 2.2f};       // sun radiance
  glm::vec3 ambient{0.32f, 0.36f, 0.42f};       // sky radiance
  float roughness = 0.75f;      // GGX roughness, 0.05..1
  float exposure = 1.0f;        // scales the shaded colour
  // Beam pre-pass: a conservative walk per beam_tile x beam_tile pixels finds
  // where the tile's rays may start; the image and hits are the same with it
  // on or off (only iterations drop), as long as no ray reaches max_iterations.
  bool beam = true;
  int beam_tile = 8;            // tile edge in pixels, 1..64
  // Reprojection (GPU renderer): the previous frame's hits are moved into
  // the new view and reused; only holes, disocclusions, depth mismatches and
  // pixels reused for refresh_period frames are cast again. The refresh
  // rolls (tiles take turns, about 1/refresh_period of the image per moving
  // frame); a still view reuses exactly and is never refreshed.
  bool reprojection = true;
  int refresh_period = 60;      // frames a pixel may be reused while the view moves; 0 = no limit
  float depth_tolerance = 0.01f;  // relative view-depth difference that rejects a reused pixel, (0, 1]
  // On: a pixel that may show a reprojected surface confirms it with a short
  // ray from just before it (near-exact frames). Off: a pixel whose own
  // reprojected node lies on its ray, in a neighbourhood without holes,
  // misses or nearer surfaces, takes it without a ray (fewer rays, small
  // errors where something never seen moves in front).
  bool reprojection_verify = true;
};
// Errors for NaN or out-of-range settings, naming the field.
Status check_settings(const RenderSettings& settings);

// Error "image size WxH ..." past k_max_frame_side or k_max_frame_pixels
// (limits.hpp); callers check it up front, before building what they will
// render. A GPU may allow less (the GL renderer says so as an Error).
Status check_frame_size(int width, int height);

// Where a volume sits: world = transform * (bounds_min + v * (bounds_max -
// bounds_min)) for v in the unit cube. Rotation, translation and uniform
// scale shade correctly.
struct VolumeTransform {
  glm::mat4 world_from_volume{1.0f};
};
// The matrix from grid space (finest voxels, [0, 2^depth)^3) to world space.
glm::mat4 world_from_grid(const SvoHeader& svo, const VolumeTransform& transform);

// What one pixel's ray found.
struct PixelHit {
  bool hit = false;
  Payload payload = k_empty;
  float t = 0.0f;               // distance from the camera to the hit, world units (+inf on a miss)
  float depth = 0.0f;           // view depth of the hit (+inf on a miss)
  glm::ivec3 node_origin{0};    // hit node's lowest corner, finest voxels
  int level = 0;                // hit node's tree level (0 = root)
  int iterations = 0;           // loop steps of the primary ray (over every instance traced, for a world)
  std::uint32_t instance = 0;   // world renders: InstanceHandle::index of the instance hit (0 otherwise)
};

// Figures of one frame.
struct FrameStats {
  std::uint64_t rays_cast = 0;         // primary + shadow + verification rays
  std::uint64_t primary_rays = 0;      // pixels whose ray was cast in full (the others were reprojected,
                                       // or misses the beam pre-pass proved)
  std::uint64_t verified_rays = 0;     // reprojected pixels confirmed by a short ray (GPU reprojection)
  std::uint64_t total_iterations = 0;  // over primary and verification rays
  double mean_iterations = 0.0;        // total_iterations / (primary_rays + verified_rays)
  std::uint64_t beam_steps = 0;        // cubes the beam pre-pass visited, all tiles
  double recast_fraction = 1.0;        // primary_rays / pixels: the fraction of pixels cast in full
  double wall_ms = 0.0;
  double mrays_per_s = 0.0;            // rays_cast / wall time
};

// The most worker threads a CPU frame takes.
inline constexpr int k_max_render_threads = 1024;

struct CpuRenderDesc {
  int width = 1280;
  int height = 720;
  int threads = 0;  // 0..k_max_render_threads, 0 = all cores; the image is the same for any count
};

// A finished CPU frame: linear RGB per pixel, row 0 at the top.
struct CpuFrame {
  int width = 0, height = 0;
  std::vector<glm::vec3> color{};
  std::vector<PixelHit> hits{};
  FrameStats stats{};
};

// Renders `svo` seen by `camera`. Errors: bad size, bad settings or camera.
Result<CpuFrame> render_cpu(const Svo& svo, const Camera& camera, const RenderSettings& settings,
                            const CpuRenderDesc& desc, const VolumeTransform& transform = {});

}  // namespace octaray
