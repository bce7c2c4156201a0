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

// The same test for the eight half-size children of `parent` at once: bit
// s (x | y << 1 | z << 2 of the child) of the result is whether the
// triangle shares a point with child s's closed cube, for the children in
// `wanted`. The triangle is projected on the 13 axes once, relative to the
// parent's centre; a child's projections differ by one shift per axis.
// The voxeliser asks every voxel this way (one child, or all eight), so a
// voxel's answer does not depend on how it was asked.
inline unsigned triangle_touches_children(const MeshTriangle& t, const Cube& parent, unsigned wanted = 0xFFu) {
  const glm::dvec3 u[3] = {t.corner[0] - parent.centre, t.corner[1] - parent.centre, t.corner[2] - parent.centre};
  const double h = 0.5 * parent.half, size = parent.half;  // a child's half edge; its cube is [0, size] or [-size, 0]
  // Box face normals: which side of each centre plane the triangle reaches.
  unsigned reach = wanted;
  for (int i = 0; i < 3; ++i) {
    const double lo = std::min({u[0][i], u[1][i], u[2][i]}), hi = std::max({u[0][i], u[1][i], u[2][i]});
    const bool low = lo <= 0.0 && hi >= -size, high = hi >= 0.0 && lo <= size;
    for (unsigned s = 0; s < 8; ++s) {
      if (!((s >> i & 1u) ? high : low)) reach &= ~(1u << s);
    }
  }
  if (reach == 0) return 0;
  // Triangle normal: n . u0 against the child's shift n . d and radius.
  const glm::dvec3 n = glm::cross(u[1] - u[0], u[2] - u[0]);
  const double pn = glm::dot(n, u[0]), rn = h * (std::abs(n.x) + std::abs(n.y) + std::abs(n.z));
  // Axis i x edge: projections e[j] p[k] - e[k] p[j], radius h (|e[j]| + |e[k]|).
  struct EdgeAxis {
    double lo, hi, ej, ek, r;
    int j, k;
  };
  EdgeAxis axes[9];
  for (int edge = 0; edge < 3; ++edge) {
    const glm::dvec3 e = u[(edge + 1) % 3] - u[edge];
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      const double p0 = e[j] * u[0][k] - e[k] * u[0][j];
      const double p1 = e[j] * u[1][k] - e[k] * u[1][j];
      const double p2 = e[j] * u[2][k] - e[k] * u[2][j];
      axes[edge * 3 + i] = {std::min({p0, p1, p2}), std::max({p0, p1, p2}), h * e[j], h * e[k],
                            h * (std::abs(e[j]) + std::abs(e[k])), j, k};
    }
  }
  unsigned result = 0;
  for (unsigned s = 0; s < 8; ++s) {
    if (!(reach >> s & 1u)) continue;
    const double sign[3] = {(s & 1u) ? 1.0 : -1.0, (s & 2u) ? 1.0 : -1.0, (s & 4u) ? 1.0 : -1.0};
    const double shift = h * (sign[0] * n.x + sign[1] * n.y + sign[2] * n.z);
    if (std::abs(pn - shift) > rn) continue;
    bool separated = false;
    for (const EdgeAxis& a : axes) {
      const double c = sign[a.k] * a.ej - sign[a.j] * a.ek;  // e[j] d[k] - e[k] d[j], d = h sign
      if (a.lo - c > a.r || a.hi - c < -a.r) {
        separated = true;
        break;
      }
    }
    if (!separated) result |= 1u << s;
  }
  return result;
}

// The conservative form: the cube widened by k_overlap_slack.
inline bool triangle_may_overlap_cube(const MeshTriangle& t, const Cube& cube) {
  return triangle_overlaps_cube(t, {cube.centre, cube.half + k_overlap_slack});
}

}  // namespace octaray::import
