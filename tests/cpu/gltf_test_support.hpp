// Helpers for the glTF importer tests: references of their own (a brute
// force that clips every triangle by every nearby voxel, not the library's
// separating-axis test; a closest point by another route; even-odd rays),
// random triangle soups in several encodings, and loading shorthands.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vector_relational.hpp>
#include <limits>
#include <memory>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gltf_writer.hpp"
#include "octaray/builder.hpp"
#include "octaray/gltf.hpp"

namespace octaray::test {

using Grid = std::vector<std::uint8_t>;  // n^3 flags, x fastest

inline constexpr int k_depth = 6;
inline const glm::mat4 k_identity(1.0f);

inline std::size_t cell(glm::ivec3 v, int n) { return (static_cast<std::size_t>(v.z) * n + v.y) * n + v.x; }

// ---- independent references -------------------------------------------------

// Sutherland-Hodgman: clip the triangle by the six closed half-spaces of the
// box; it touches the box iff something (even a single point) is left.
inline bool clip_touches(const MeshTriangle& t, glm::dvec3 lo, glm::dvec3 hi) {
  std::vector<glm::dvec3> poly(t.corner, t.corner + 3), next;
  for (int axis = 0; axis < 3; ++axis) {
    for (int side = 0; side < 2; ++side) {
      double bound = side == 0 ? lo[axis] : hi[axis];
      auto in = [&](const glm::dvec3& p) { return side == 0 ? p[axis] >= bound : p[axis] <= bound; };
      next.clear();
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const glm::dvec3 &a = poly[i], &b = poly[(i + 1) % poly.size()];
        if (in(a)) next.push_back(a);
        if (in(a) != in(b)) {
          glm::dvec3 p = a + (b - a) * ((bound - a[axis]) / (b[axis] - a[axis]));
          p[axis] = bound;
          next.push_back(p);
        }
      }
      poly.swap(next);
      if (poly.empty()) return false;
    }
  }
  return true;
}

// Solid voxels by brute force: each triangle clipped against every voxel of
// its bounding box grown by one voxel (voxels further away cannot touch it).
// `grow` widens (or, negative, narrows) every voxel's box.
inline Grid brute_force_voxels(std::span<const MeshTriangle> tris, int depth, double grow = 0.0) {
  int n = 1 << depth;
  double h = 1.0 / n;
  Grid grid(static_cast<std::size_t>(n) * n * n, 0);
  for (const MeshTriangle& t : tris) {
    glm::dvec3 lo = glm::min(glm::min(t.corner[0], t.corner[1]), t.corner[2]);
    glm::dvec3 hi = glm::max(glm::max(t.corner[0], t.corner[1]), t.corner[2]);
    glm::ivec3 a = glm::clamp(glm::ivec3(glm::floor(lo * double(n))) - 1, 0, n - 1);
    glm::ivec3 b = glm::clamp(glm::ivec3(glm::floor(hi * double(n))) + 1, 0, n - 1);
    if (glm::any(glm::lessThan(hi, glm::dvec3(0.0))) || glm::any(glm::greaterThan(lo, glm::dvec3(1.0)))) continue;
    for (int z = a.z; z <= b.z; ++z)
      for (int y = a.y; y <= b.y; ++y)
        for (int x = a.x; x <= b.x; ++x) {
          glm::dvec3 v0 = glm::dvec3(x, y, z) * h;
          if (!grid[cell({x, y, z}, n)] && clip_touches(t, v0 - grow, v0 + h + grow)) grid[cell({x, y, z}, n)] = 1;
        }
  }
  return grid;
}

// Clipping rounds where a triangle exactly touches a voxel (common with
// dyadic coordinates), so such meshes are checked between two brute forces:
// every voxel solid with boxes narrowed by 1e-12 is sampled solid, and every
// sampled voxel is solid with boxes widened by 1e-12.
inline void expect_sandwiched(const Grid& sampled, std::span<const MeshTriangle> tris, int depth) {
  Grid inner = brute_force_voxels(tris, depth, -1e-12), outer = brute_force_voxels(tris, depth, 1e-12);
  for (std::size_t i = 0; i < sampled.size(); ++i) {
    ASSERT_TRUE(!inner[i] || sampled[i]) << "voxel " << i << " missing";
    ASSERT_TRUE(!sampled[i] || outer[i]) << "voxel " << i << " solid but touches nothing";
  }
}

inline Grid sampled_voxels(const Generator& gen, int depth) {
  int n = 1 << depth;
  Grid grid(static_cast<std::size_t>(n) * n * n, 0);
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) grid[cell({x, y, z}, n)] = gen.sample({x, y, z}, depth) != k_empty;
  return grid;
}

inline std::size_t count(const Grid& g) { return static_cast<std::size_t>(std::count(g.begin(), g.end(), 1)); }

// classify() of every cube of every size is exact: empty iff no voxel in it
// is solid (surface only: never uniform).
inline void expect_classify_exact(const Generator& gen, const Grid& solid, int depth) {
  Grid level = solid;
  for (int log2 = 1; log2 <= depth; ++log2) {
    int n = 1 << (depth - log2), m = n * 2;
    Grid up(static_cast<std::size_t>(n) * n * n, 0);
    for (int z = 0; z < m; ++z)
      for (int y = 0; y < m; ++y)
        for (int x = 0; x < m; ++x) up[cell({x / 2, y / 2, z / 2}, n)] |= level[cell({x, y, z}, m)];
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          Classification c = gen.classify({glm::ivec3(x, y, z) << log2, log2}, depth);
          Coverage want = up[cell({x, y, z}, n)] ? Coverage::mixed : Coverage::empty;
          ASSERT_EQ(c.coverage, want) << "cube " << x << "," << y << "," << z << " of size 2^" << log2;
        }
    level.swap(up);
  }
}

// The SVO built from the generator holds exactly sample() at every voxel.
inline void expect_svo_matches(const Generator& gen, int depth, int threads = 2) {
  auto svo = build(gen, {.depth = depth, .threads = threads});
  ASSERT_TRUE(svo.ok()) << svo.error().message;
  int n = 1 << depth;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        ASSERT_EQ(svo->payload_at({x, y, z}), gen.sample({x, y, z}, depth)) << "voxel " << x << "," << y << "," << z;
      }
}

inline std::unique_ptr<MeshGenerator> load_ok(std::span<const std::uint8_t> bytes, MeshDesc desc = {}) {
  auto gen = load_gltf_generator_from_memory(bytes, desc);
  EXPECT_TRUE(gen.ok()) << gen.error().message;
  return gen.ok() ? std::move(*gen) : nullptr;
}

inline std::string load_error(std::span<const std::uint8_t> bytes, MeshDesc desc = {}) {
  auto gen = load_gltf_generator_from_memory(bytes, desc);
  return gen.ok() ? std::string("(loaded)") : gen.error().message;
}

// ---- random meshes ------------------------------------------------------------

struct SoupMesh {
  std::vector<glm::vec3> corners;  // three per triangle
};

// Triangles of every size, a few reaching out of the unit cube.
inline SoupMesh random_soup(std::uint32_t seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> pos(-0.1f, 1.1f), size(-1.0f, 1.0f);
  SoupMesh m;
  for (int i = 0; i < count; ++i) {
    glm::vec3 c(pos(rng), pos(rng), pos(rng));
    float scale = i % 5 == 0 ? 0.5f : i % 2 == 0 ? 0.08f : 0.01f;
    for (int k = 0; k < 3; ++k) m.corners.push_back(c + scale * glm::vec3(size(rng), size(rng), size(rng)));
  }
  return m;
}

inline std::vector<MeshTriangle> as_triangles(const std::vector<glm::vec3>& corners) {
  std::vector<MeshTriangle> out(corners.size() / 3);
  for (std::size_t i = 0; i < out.size(); ++i) {
    for (int k = 0; k < 3; ++k) out[i].corner[k] = glm::dvec3(corners[i * 3 + k]);
  }
  return out;
}

// The soup in one of several encodings: non-indexed; u8, u16 or u32
// indices over deduplicated-then-shuffled vertices; interleaved with a
// stride; as .gltf or .glb.
inline std::vector<std::uint8_t> encode_soup(const SoupMesh& m, int variant) {
  GltfWriter w;
  std::vector<glm::vec3> verts = m.corners;
  std::vector<std::uint32_t> idx(verts.size());
  for (std::uint32_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<std::uint32_t>(idx.size()) - 1 - i;
  std::reverse(verts.begin(), verts.end());  // so idx maps back to the original corners
  int positions = -1, indices = -1;
  switch (variant % 5) {
    case 0:
      positions = w.add_vec3(m.corners);
      break;
    case 1:
      positions = w.add_vec3(verts), indices = w.add_indices(std::vector<std::uint8_t>(idx.begin(), idx.end()));
      break;
    case 2:
      positions = w.add_vec3(verts), indices = w.add_indices(std::vector<std::uint16_t>(idx.begin(), idx.end()));
      break;
    case 3:
      positions = w.add_vec3(verts), indices = w.add_indices(idx);
      break;
    default: {  // positions interleaved with 12 bytes of padding: byteStride 24
      std::vector<float> inter;
      for (const glm::vec3& v : m.corners) inter.insert(inter.end(), {v.x, v.y, v.z, 7.0f, 7.0f, 7.0f});
      positions = w.add_accessor(w.add_view(inter.data(), inter.size() * 4, 24), k_gl_float, m.corners.size(), "VEC3");
    }
  }
  w.add_node({{"mesh", w.add_mesh(positions, indices)}});
  w.set_scene({0});
  return variant % 2 == 0 ? w.gltf() : w.glb();
}

// Closest point of a triangle by a different route than the library's
// region walk: the projection onto the plane if it is inside, else the best
// of the three edges. Returns barycentric weights and the squared distance.
inline std::pair<glm::dvec3, double> nearest_on_triangle(const MeshTriangle& t, glm::dvec3 p) {
  const glm::dvec3 &a = t.corner[0], &b = t.corner[1], &c = t.corner[2];
  glm::dvec3 n = glm::cross(b - a, c - a);
  double nn = glm::dot(n, n);
  if (nn > 0.0) {
    glm::dvec3 q = p - n * (glm::dot(p - a, n) / nn);
    double wa = glm::dot(glm::cross(c - b, q - b), n) / nn, wb = glm::dot(glm::cross(a - c, q - c), n) / nn;
    if (wa >= 0 && wb >= 0 && wa + wb <= 1) return {{wa, wb, 1 - wa - wb}, glm::dot(p - q, p - q)};
  }
  std::pair<glm::dvec3, double> best{{}, std::numeric_limits<double>::infinity()};
  const glm::dvec3* v[3] = {&a, &b, &c};
  for (int e = 0; e < 3; ++e) {
    glm::dvec3 from = *v[e], to = *v[(e + 1) % 3], d = to - from;
    double s = glm::dot(d, d) > 0 ? std::clamp(glm::dot(p - from, d) / glm::dot(d, d), 0.0, 1.0) : 0.0;
    glm::dvec3 q = from + s * d;
    glm::dvec3 w(0.0);
    w[e] = 1 - s, w[(e + 1) % 3] = s;
    if (glm::dot(p - q, p - q) < best.second) best = {w, glm::dot(p - q, p - q)};
  }
  return best;
}

// Inside by even-odd ray casting, here: one ray along +x per voxel row;
// rows whose ray passes too near an edge are left undecided (2).
inline Grid rays_inside(std::span<const MeshTriangle> tris, int depth) {
  int n = 1 << depth;
  Grid inside(static_cast<std::size_t>(n) * n * n, 2);
  std::vector<std::vector<std::uint32_t>> rows(static_cast<std::size_t>(n) * n);
  for (std::uint32_t t = 0; t < tris.size(); ++t) {  // bin triangles by the rows their y-z box covers
    glm::dvec3 lo = glm::min(glm::min(tris[t].corner[0], tris[t].corner[1]), tris[t].corner[2]) * double(n) - 0.5;
    glm::dvec3 hi = glm::max(glm::max(tris[t].corner[0], tris[t].corner[1]), tris[t].corner[2]) * double(n) - 0.5;
    for (int z = std::max(0, int(std::ceil(lo.z))); z <= std::min(n - 1, int(std::floor(hi.z))); ++z)
      for (int y = std::max(0, int(std::ceil(lo.y))); y <= std::min(n - 1, int(std::floor(hi.y))); ++y)
        rows[static_cast<std::size_t>(z) * n + y].push_back(t);
  }
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y) {
      double py = (y + 0.5) / n, pz = (z + 0.5) / n;
      std::vector<double> hits;
      bool clean = true;
      for (std::uint32_t t : rows[static_cast<std::size_t>(z) * n + y]) {
        // 2D barycentrics of (py, pz) in the triangle's projection onto the y-z plane.
        const glm::dvec3 &a = tris[t].corner[0], &b = tris[t].corner[1], &c = tris[t].corner[2];
        double det = (b.y - a.y) * (c.z - a.z) - (c.y - a.y) * (b.z - a.z);
        if (std::abs(det) < 1e-14) continue;  // edge-on to the ray: it cannot be crossed
        double u = ((py - a.y) * (c.z - a.z) - (c.y - a.y) * (pz - a.z)) / det;
        double v = ((b.y - a.y) * (pz - a.z) - (py - a.y) * (b.z - a.z)) / det;
        if (u < -1e-9 || v < -1e-9 || u + v > 1 + 1e-9) continue;
        if (u < 1e-9 || v < 1e-9 || u + v > 1 - 1e-9) clean = false;
        hits.push_back(a.x + u * (b.x - a.x) + v * (c.x - a.x));
      }
      if (!clean) continue;
      std::sort(hits.begin(), hits.end());
      for (int x = 0; x < n; ++x) {
        double px = (x + 0.5) / n;
        auto below = std::lower_bound(hits.begin(), hits.end(), px) - hits.begin();
        inside[cell({x, y, z}, n)] = below % 2;
      }
    }
  return inside;
}

inline GltfWriter one_triangle() {
  GltfWriter w;
  std::vector<glm::vec3> tri = {{0.1f, 0.1f, 0.1f}, {0.9f, 0.1f, 0.1f}, {0.1f, 0.9f, 0.1f}};
  std::vector<std::uint16_t> idx = {0, 1, 2};
  int positions = w.add_vec3(tri);   // view 0, bytes 0..35
  int indices = w.add_indices(idx);  // view 1, bytes 36..41
  w.add_node({{"mesh", w.add_mesh(positions, indices)}});
  w.set_scene({0});
  return w;
}

}  // namespace octaray::test
