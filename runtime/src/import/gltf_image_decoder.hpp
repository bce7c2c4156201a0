// Decodes glTF images (PNG, JPEG) for tinygltf, with checks tinygltf lacks.
#pragma once

#include <cstdint>
#include <string>

namespace tinygltf {
class Model;
struct Image;
}  // namespace tinygltf

namespace octaray::import {

struct ImageDecodeContext {
  const tinygltf::Model* model = nullptr;  // the model being parsed: buffer views are checked against it
  std::uint64_t max_pixels = 0;            // larger images are refused before decoding
};

// A tinygltf::LoadImageDataFunction; `context` is an ImageDecodeContext.
// Leaves 8-bit RGBA (sRGB as stored) in image->image, or fails with a
// message in `err` naming the image.
bool decode_gltf_image(tinygltf::Image* image, int index, std::string* err, std::string* warn, int, int,
                       const unsigned char* bytes, int size, void* context);

}  // namespace octaray::import
