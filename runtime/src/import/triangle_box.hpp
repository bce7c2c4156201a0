// Exact triangle / axis-aligned cube overlap: the separating-axis test of
// Akenine-Möller ("Fast 3D Triangle-Box Overlap Testing", 2001).
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "octaray/gltf.hpp"

namespace octaray::import {

// A cube of the volume: centre and half edge length.
struct Cube {
  glm::dvec3 centre{0.5};
  double half = 0.5;
};

// Cell `coords` of the 2^level grid over the unit cube (exact in double).
inline Cube cell_cube(int level, glm::ivec3 coords) {
  double size = std::ldexp(1.0, -level);
  return {(glm::dvec3(coords) + 0.5) * size, 0.5 * size};
}

// Widening, in volume units, for tests that must be conservative (binning,
// classify): rounding in the exact test is ~1e-16 for coordinates near the
// unit cube (more only for needle-thin triangles), so when the exact test
// says a triangle touches a voxel, the widened test says so for every cube
// containing it, and classify() never says empty where sample() is solid.
inline constexpr double k_overlap_slack = 1e-9;

namespace detail {
inline bool separated(double p0, double p1, double p2, double radius) {
  return std::min({p0, p1, p2}) > radius || std::max({p0, p1, p2}) < -radius;
}
}  // namespace detail

// True when the triangle and the closed cube share a point. Two convex sets
// are disjoint iff a separating axis exists; for a triangle and a box it is
// among 13: the box's face normals, the triangle normal and the 9 cross
// products of a box axis with a triangle edge. Degenerate triangles (zero
// edges or normal) give zero axes, which never separate, so the remaining
// axes still decide exactly.
inline bool triangle_overlaps_cube(const MeshTriangle& t, const Cube& cube) {
  const glm::dvec3 v[3] = {t.corner[0] - cube.centre, t.corner[1] - cube.centre, t.corner[2] - cube.centre};
  const double h = cube.half;
  // Box face normals: the triangle's bounding box against the cube (cheapest, rejects most).
  for (int i = 0; i < 3; ++i) {
    if (detail::separated(v[0][i], v[1][i], v[2][i], h)) return false;
  }
  // Triangle normal: the plane's distance against the cube's projected radius.
  glm::dvec3 n = glm::cross(v[1] - v[0], v[2] - v[0]);
  if (std::abs(glm::dot(n, v[0])) > h * (std::abs(n.x) + std::abs(n.y) + std::abs(n.z))) return false;
  // Axis i x edge: with j, k the other two axes the projection of a point p
  // is e[j] p[k] - e[k] p[j] and the cube's radius h (|e[j]| + |e[k]|).
  for (int edge = 0; edge < 3; ++edge) {
    glm::dvec3 e = v[(edge + 1) % 3] - v[edge];
    for (int i = 0; i < 3; ++i) {
      int j = (i + 1) % 3, k = (i + 2) % 3;
      double p0 = e[j] * v[0][k] - e[k] * v[0][j];
      double p1 = e[j] * v[1][k] - e[k] * v[1][j];
      double p2 = e[j] * v[2][k] - e[k] * v[2][j];
      if (detail::separated(p0, p1, p2, h * (std::abs(e[j]) + std::abs(e[k])))) return false;
    }
  }
  return true;
}

// The conservative form: the cube widened by k_overlap_slack.
inline bool triangle_may_overlap_cube(const MeshTriangle& t, const Cube& cube) {
  return triangle_overlaps_cube(t, {cube.centre, cube.half + k_overlap_slack});
}

}  // namespace octaray::import
