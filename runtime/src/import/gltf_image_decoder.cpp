#include "gltf_image_decoder.hpp"

#include <memory>

#include "tinygltf_config.hpp"

// stb_image compiled here, private to this file (static functions), only the
// two formats glTF allows and from memory only: a smaller surface for files
// from anywhere.
#define STB_IMAGE_STATIC
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#define STBI_ONLY_JPEG
#define STBI_NO_STDIO
#include <stb/stb_image.h>

namespace octaray::import {
namespace {

// tinygltf hands over &buffer[byteOffset] and byteLength without checking
// that the view lies inside its buffer; do that before touching the bytes.
bool view_in_buffer(const tinygltf::Model& model, int view_index) {
  if (view_index < 0) return true;  // the bytes came from a URI, sized by tinygltf
  const tinygltf::BufferView& view = model.bufferViews.at(static_cast<std::size_t>(view_index));
  const std::vector<unsigned char>& data = model.buffers.at(static_cast<std::size_t>(view.buffer)).data;
  return view.byteOffset <= data.size() && view.byteLength <= data.size() - view.byteOffset;
}

}  // namespace

bool decode_gltf_image(tinygltf::Image* image, int index, std::string* err, std::string*, int, int,
                       const unsigned char* bytes, int size, void* context) {
  const auto& ctx = *static_cast<const ImageDecodeContext*>(context);
  std::string name = "image " + std::to_string(index);
  auto fail = [&](const std::string& why) {
    if (err) *err += name + ": " + why + "\n";
    return false;
  };
  if (!view_in_buffer(*ctx.model, image->bufferView)) return fail("its bufferView reaches past the end of its buffer");
  if (size <= 0) return fail("no image bytes");
  int width = 0, height = 0, channels = 0;
  if (!stbi_info_from_memory(bytes, size, &width, &height, &channels)) {
    return fail(std::string("not a readable PNG or JPEG (") + stbi_failure_reason() + ")");
  }
  if (static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height) > ctx.max_pixels) {
    return fail(std::to_string(width) + " x " + std::to_string(height) + " pixels is more than the limit of " +
                std::to_string(ctx.max_pixels));
  }
  std::unique_ptr<stbi_uc, void (*)(void*)> pixels(stbi_load_from_memory(bytes, size, &width, &height, &channels, 4),
                                                   stbi_image_free);
  if (!pixels) return fail(std::string("cannot decode (") + stbi_failure_reason() + ")");
  image->width = width;
  image->height = height;
  image->component = 4;
  image->bits = 8;
  image->pixel_type = TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE;
  image->image.assign(pixels.get(),
                      pixels.get() + static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  return true;
}

}  // namespace octaray::import
