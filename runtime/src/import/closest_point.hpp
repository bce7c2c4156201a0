// The point of a triangle nearest to a query point, as barycentric weights.
#pragma once

#include <glm/geometric.hpp>

#include "octaray/gltf.hpp"

namespace octaray::import {

struct ClosestPoint {
  glm::dvec3 weights{1.0, 0.0, 0.0};  // barycentric weights of corners 0, 1, 2 (sum 1, each >= 0)
  double distance2 = 0.0;             // squared distance from the query point
};

// Voronoi-region walk (as in Ericson, "Real-Time Collision Detection", 5.1.5):
// the nearest point is a corner, a point on an edge or the projection onto
// the face, decided by signs of dot products with the edges. Zero-length
// edges and zero-area triangles divide by nothing: they fall through to a
// corner or an edge.
inline ClosestPoint closest_point(const MeshTriangle& t, glm::dvec3 p) {
  const glm::dvec3 a = t.corner[0], b = t.corner[1], c = t.corner[2];
  const glm::dvec3 ab = b - a, ac = c - a;
  auto ratio = [](double num, double den) { return den > 0.0 ? num / den : 0.0; };
  auto result = [&](double u, double v, double w) {
    glm::dvec3 q = u * a + v * b + w * c;
    return ClosestPoint{{u, v, w}, glm::dot(p - q, p - q)};
  };

  double d1 = glm::dot(ab, p - a), d2 = glm::dot(ac, p - a);
  if (d1 <= 0.0 && d2 <= 0.0) return result(1, 0, 0);
  double d3 = glm::dot(ab, p - b), d4 = glm::dot(ac, p - b);
  if (d3 >= 0.0 && d4 <= d3) return result(0, 1, 0);
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    double s = ratio(d1, d1 - d3);
    return result(1 - s, s, 0);
  }
  double d5 = glm::dot(ab, p - c), d6 = glm::dot(ac, p - c);
  if (d6 >= 0.0 && d5 <= d6) return result(0, 0, 1);
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    double s = ratio(d2, d2 - d6);
    return result(1 - s, 0, s);
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    double s = ratio(d4 - d3, (d4 - d3) + (d5 - d6));
    return result(0, 1 - s, s);
  }
  double v = ratio(vb, va + vb + vc), w = ratio(vc, va + vb + vc);
  return result(1 - v - w, v, w);
}

}  // namespace octaray::import
