// Even-odd parity of the triangles a path passes through: the inside test
// behind solid fill.
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include "octaray/gltf.hpp"
#include "triangle_box.hpp"

namespace octaray::import {

// True when segment p -> q passes through an odd number of the triangles
// `subset` picks from `triangles`. The caller promises that those are all
// the triangles that can meet any path inside `detour` (a cube holding p and
// q). Where the segment grazes an edge, corner or plane, detours p -> m -> q
// through points m inside `detour` are taken instead; a closed mesh gives
// every such path the same parity. Nothing when every path tried grazes
// (in practice: p or q lies on a triangle).
// Probe point k of a cube: k = 0 is the centre, k > 0 a fixed
// low-discrepancy sequence inside its middle 90%. Where one point will not
// do (it lies on a triangle, or paths through it graze), the next is tried.
glm::dvec3 probe_point(const Cube& cube, int k);
inline constexpr int k_probe_points = 32;

std::optional<bool> path_parity(glm::dvec3 p, glm::dvec3 q, std::span<const MeshTriangle> triangles,
                                std::span<const std::uint32_t> subset, const Cube& detour);

}  // namespace octaray::import
