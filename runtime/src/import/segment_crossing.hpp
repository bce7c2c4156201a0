// Does a segment pass through a triangle? For even-odd inside tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "octaray/gltf.hpp"

namespace octaray::import {

enum class Crossing {
  none,        // the segment misses the triangle
  through,     // it passes through the interior, endpoints off the plane
  degenerate,  // too close to call: an endpoint on the plane, or the crossing on an edge or corner
};

// Distance, in volume units, under which a point counts as on the plane or
// on an edge. Far above rounding (~1e-16), far below any voxel (>= 1e-6).
inline constexpr double k_crossing_tolerance = 1e-11;

// Signed distances in double with a tolerance band: results inside the band
// are reported as degenerate so the caller can take another path, which is
// what makes the parity robust where a path grazes an edge shared by two
// triangles (counting it once, twice or not at all would flip the parity).
// Zero-area triangles have no interior a path can cross.
inline Crossing segment_crossing(glm::dvec3 p, glm::dvec3 q, const MeshTriangle& t) {
  const glm::dvec3 a = t.corner[0], b = t.corner[1], c = t.corner[2];
  for (int i = 0; i < 3; ++i) {  // bounding boxes apart: the common case, decided cheaply
    double lo = std::min(p[i], q[i]) - k_crossing_tolerance, hi = std::max(p[i], q[i]) + k_crossing_tolerance;
    if ((a[i] < lo && b[i] < lo && c[i] < lo) || (a[i] > hi && b[i] > hi && c[i] > hi)) return Crossing::none;
  }
  glm::dvec3 n = glm::cross(b - a, c - a);
  double area2 = glm::length(n);
  if (!(area2 > 1e-300)) return Crossing::none;
  n /= area2;
  double dp = glm::dot(n, p - a), dq = glm::dot(n, q - a);
  if ((dp > k_crossing_tolerance && dq > k_crossing_tolerance) ||
      (dp < -k_crossing_tolerance && dq < -k_crossing_tolerance)) {
    return Crossing::none;
  }
  bool p_on = std::abs(dp) <= k_crossing_tolerance, q_on = std::abs(dq) <= k_crossing_tolerance;
  if (p_on && q_on) return Crossing::degenerate;  // runs in the plane
  // Where the segment meets the plane (an endpoint, if that is on it).
  glm::dvec3 x = p_on ? p : q_on ? q : p + (q - p) * (dp / (dp - dq));
  // In-plane signed distance of x from each edge line, positive inside.
  const glm::dvec3 corners[3] = {a, b, c};
  bool near_edge = false;
  for (int e = 0; e < 3; ++e) {
    glm::dvec3 from = corners[e], edge = corners[(e + 1) % 3] - from;
    double inside = glm::dot(glm::cross(n, edge), x - from) / glm::length(edge);  // edges are > 0: area > 0
    if (inside < -k_crossing_tolerance) return Crossing::none;
    near_edge = near_edge || inside <= k_crossing_tolerance;
  }
  return near_edge || p_on || q_on ? Crossing::degenerate : Crossing::through;
}

}  // namespace octaray::import
