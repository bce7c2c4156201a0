#include <algorithm>
#include <array>
#include <cmath>

#include "mesh_model.hpp"
#include "octaray/image_io.hpp"

namespace octaray::import {
namespace {

const std::array<float, 256>& srgb_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = srgb_to_linear(static_cast<float>(i) / 255.0f);
    return t;
  }();
  return table;
}

// Texel index along one axis for texture coordinate `coord`. The arithmetic
// stays in double until the index is in range, so huge or non-finite
// coordinates from a file cannot overflow an int.
int texel_index(double coord, int size, int wrap_mode) {
  double t = std::isfinite(coord) ? std::floor(coord * size) : 0.0;
  double n = size;
  switch (wrap_mode) {
    case 33071:  // CLAMP_TO_EDGE
      return static_cast<int>(std::clamp(t, 0.0, n - 1.0));
    case 33648: {  // MIRRORED_REPEAT: period 2n, the second half reversed
      double k = t - 2.0 * n * std::floor(t / (2.0 * n));
      k = std::clamp(k, 0.0, 2.0 * n - 1.0);
      return static_cast<int>(k < n ? k : 2.0 * n - 1.0 - k);
    }
    default: {  // REPEAT
      double k = t - n * std::floor(t / n);
      return static_cast<int>(std::clamp(k, 0.0, n - 1.0));
    }
  }
}

glm::vec3 linear_rgb(const std::uint8_t* rgba) {
  const auto& table = srgb_table();
  return {table[rgba[0]], table[rgba[1]], table[rgba[2]]};
}

}  // namespace

glm::vec3 MeshTexture::texel(glm::vec2 uv) const {
  std::size_t x = static_cast<std::size_t>(texel_index(uv.x, width, wrap_s));
  std::size_t y = static_cast<std::size_t>(texel_index(uv.y, height, wrap_t));
  return linear_rgb(&rgba[(y * static_cast<std::size_t>(width) + x) * 4]);
}

glm::vec3 MeshTexture::mean() const {
  glm::dvec3 sum(0.0);
  std::size_t texels = rgba.size() / 4;
  for (std::size_t i = 0; i < texels; ++i) sum += glm::dvec3(linear_rgb(&rgba[i * 4]));
  return texels == 0 ? glm::vec3(1.0f) : glm::vec3(sum / static_cast<double>(texels));
}

}  // namespace octaray::import
