#include "path_parity.hpp"

#include <optional>

#include "segment_crossing.hpp"

namespace octaray::import {
namespace {

// Parity of one segment, or nothing when some crossing is too close to call.
std::optional<bool> segment_parity(glm::dvec3 p, glm::dvec3 q, std::span<const MeshTriangle> triangles,
                                   std::span<const std::uint32_t> subset) {
  bool odd = false;
  for (std::uint32_t t : subset) {
    Crossing c = segment_crossing(p, q, triangles[t]);
    if (c == Crossing::degenerate) return std::nullopt;
    odd ^= c == Crossing::through;
  }
  return odd;
}

}  // namespace

glm::dvec3 probe_point(const Cube& cube, int k) {
  // R3 sequence (the golden ratio generalised to 3D): well spread for any count.
  const glm::dvec3 step(0.8191725133961645, 0.6710436067037893, 0.5497004779019703);
  glm::dvec3 u = glm::fract(glm::dvec3(0.5) + step * static_cast<double>(k));
  return cube.centre + (u * 2.0 - 1.0) * (0.9 * cube.half);
}

std::optional<bool> path_parity(glm::dvec3 p, glm::dvec3 q, std::span<const MeshTriangle> triangles,
                                std::span<const std::uint32_t> subset, const Cube& detour) {
  if (auto direct = segment_parity(p, q, triangles, subset)) return direct;
  for (int k = 1; k < k_probe_points; ++k) {
    glm::dvec3 m = probe_point(detour, k);
    auto first = segment_parity(p, m, triangles, subset);
    if (!first) continue;
    if (auto second = segment_parity(m, q, triangles, subset)) return *first != *second;
  }
  return std::nullopt;
}

}  // namespace octaray::import
