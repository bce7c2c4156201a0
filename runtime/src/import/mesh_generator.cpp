#include <algorithm>
#include <bit>
#include <glm/geometric.hpp>
#include <iterator>
#include <optional>

#include "closest_point.hpp"
#include "mesh_generator_impl.hpp"
#include "octaray/layout.h"
#include "triangle_box.hpp"

namespace octaray {
namespace {

using import::Cube;
using import::TriangleOctree;

struct Hit {
  std::uint32_t triangle = 0;
  import::ClosestPoint point;
};

bool in_grid(glm::ivec3 v, int depth) {
  int n = 1 << depth;
  return v.x >= 0 && v.y >= 0 && v.z >= 0 && v.x < n && v.y < n && v.z < n;
}

// A voxel as the child `slot` of its parent's cube: how every voxel is
// tested against triangles (import::triangle_touches_children).
struct VoxelCell {
  Cube parent;
  unsigned slot;
  Cube cube;
};
VoxelCell voxel_cell(glm::ivec3 v, int depth) {
  return {import::cell_cube(depth - 1, v >> 1), static_cast<unsigned>((v.x & 1) | (v.y & 1) << 1 | (v.z & 1) << 2),
          import::cell_cube(depth, v)};
}

// The triangle touching the voxel whose closest point is nearest its
// centre. Candidate lists are in ascending index order, so keeping the
// first of equals breaks ties by index, whatever thread asks.
std::optional<Hit> nearest_touching(const import::MeshModel& model, std::span<const std::uint32_t> candidates,
                                    const VoxelCell& voxel) {
  std::optional<Hit> best;
  for (std::uint32_t t : candidates) {
    if (!import::triangle_touches_children(model.triangles[t], voxel.parent, 1u << voxel.slot)) continue;
    import::ClosestPoint p = import::closest_point(model.triangles[t], voxel.cube.centre);
    if (!best || p.distance2 < best->point.distance2) best = Hit{t, p};
  }
  return best;
}

glm::vec3 surface_normal(const import::MeshModel& model, const Hit& hit) {
  const import::TriangleAttributes& a = model.attributes[hit.triangle];
  glm::dvec3 w = hit.point.weights;
  if (a.flags & import::TriangleAttributes::has_normals) {
    const auto& normal = model.normals;
    glm::dvec3 n = w.x * glm::dvec3(normal[a.vertex[0]]) + w.y * glm::dvec3(normal[a.vertex[1]]) +
                   w.z * glm::dvec3(normal[a.vertex[2]]);
    if (glm::length(n) > 1e-12) return glm::vec3(glm::normalize(n));
  }
  const MeshTriangle& t = model.triangles[hit.triangle];
  glm::dvec3 n = glm::cross(t.corner[1] - t.corner[0], t.corner[2] - t.corner[0]);
  if (a.flags & import::TriangleAttributes::mirrored) n = -n;  // glTF: a mirroring node flips the front face
  double length = glm::length(n);
  return length > 0.0 ? glm::vec3(n / length) : glm::vec3(0.0f, 0.0f, 1.0f);
}

glm::vec3 surface_color(const import::MeshModel& model, const Hit& hit) {
  const import::TriangleAttributes& a = model.attributes[hit.triangle];
  const import::MeshMaterial& m = model.materials[a.material];
  glm::dvec3 w = hit.point.weights;
  glm::vec3 color = m.base_color;
  if (a.flags & import::TriangleAttributes::has_colors) {
    const auto& c = model.colors;
    glm::dvec3 vertex = w.x * glm::dvec3(c[a.vertex[0]]) + w.y * glm::dvec3(c[a.vertex[1]]) + w.z * glm::dvec3(c[a.vertex[2]]);
    color *= glm::vec3(vertex);
  }
  if (m.texture >= 0 && (a.flags & import::TriangleAttributes::has_uv)) {
    const auto& uvs = model.uvs;
    glm::dvec2 uv = w.x * glm::dvec2(uvs[a.vertex[0]]) + w.y * glm::dvec2(uvs[a.vertex[1]]) + w.z * glm::dvec2(uvs[a.vertex[2]]);
    color *= model.textures[static_cast<std::size_t>(m.texture)].texel(glm::vec2(uv));
  }
  return color;
}

// Solid or not, without working out a payload.
bool solid(const MeshGenerator::Impl& m, glm::ivec3 v, int depth) {
  const VoxelCell voxel = voxel_cell(v, depth);
  TriangleOctree::Cell cell = m.octree.locate(depth, v);
  std::vector<std::uint32_t> scratch;
  std::span<const std::uint32_t> candidates = m.octree.triangles_of(cell, scratch);
  bool touched = std::any_of(candidates.begin(), candidates.end(), [&](std::uint32_t t) {
    return import::triangle_touches_children(m.model.triangles[t], voxel.parent, 1u << voxel.slot) != 0;
  });
  return touched || (m.fill && m.octree.inside(cell, voxel.cube.centre, candidates));
}

// A surface voxel is hidden when all six face neighbours are solid; the grid
// boundary counts as open.
bool hidden(const MeshGenerator::Impl& m, glm::ivec3 v, int depth) {
  static constexpr glm::ivec3 k_faces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  return std::all_of(std::begin(k_faces), std::end(k_faces),
                     [&](glm::ivec3 step) { return in_grid(v + step, depth) && solid(m, v + step, depth); });
}

// The builder only asks for aligned boxes inside the grid; anything else gets "mixed".
bool valid_box(VoxelBox box, int depth) {
  if (depth < 0 || depth > OCTARAY_MAX_DEPTH || box.log2_size < 0 || box.log2_size > depth) return false;
  int mask = (1 << box.log2_size) - 1;
  return ((box.origin.x | box.origin.y | box.origin.z) & mask) == 0 && in_grid(box.origin, depth);
}

}  // namespace

MeshGenerator::MeshGenerator(std::unique_ptr<const Impl> impl) : impl_(std::move(impl)) {}
MeshGenerator::~MeshGenerator() = default;

const MeshStats& MeshGenerator::stats() const { return impl_->model.stats; }
std::span<const MeshTriangle> MeshGenerator::triangles() const { return impl_->model.triangles; }
Payload MeshGenerator::interior_payload() const { return impl_->interior; }

Payload MeshGenerator::sample(glm::ivec3 v, int depth) const {
  if (depth < 0 || depth > OCTARAY_MAX_DEPTH || !in_grid(v, depth)) return k_empty;
  const Impl& m = *impl_;
  const VoxelCell voxel = voxel_cell(v, depth);
  TriangleOctree::Cell cell = m.octree.locate(depth, v);
  std::vector<std::uint32_t> scratch;  // allocates only for a query coarser than the octree's leaves
  std::span<const std::uint32_t> candidates = m.octree.triangles_of(cell, scratch);
  std::optional<Hit> hit = nearest_touching(m.model, candidates, voxel);
  if (!hit) return m.fill && m.octree.inside(cell, voxel.cube.centre, candidates) ? m.interior : k_empty;
  if (m.fill && hidden(m, v, depth)) return m.interior;
  return make_payload(surface_color(m.model, *hit), surface_normal(m.model, *hit));
}

void MeshGenerator::sample_octet(glm::ivec3 origin, int depth, Payload out[8]) const {
  const Impl& m = *impl_;
  const glm::ivec3 parent = origin >> 1;
  TriangleOctree::Cell cell;
  bool shared = depth >= 1 && depth <= OCTARAY_MAX_DEPTH && !m.fill && ((origin.x | origin.y | origin.z) & 1) == 0 &&
                in_grid(origin, depth);
  if (shared) cell = m.octree.locate(depth - 1, parent);
  // Solid fill asks about neighbours, and an inner node would give each
  // voxel a finer list: those go voxel by voxel.
  if (!shared || m.octree.is_inner(cell)) return Generator::sample_octet(origin, depth, out);
  std::vector<std::uint32_t> unused;  // a leaf's list is returned in place
  std::span<const std::uint32_t> candidates = m.octree.triangles_of(cell, unused);
  // Each candidate is tested against all eight voxels at once; ascending
  // order and a strict "nearer" keep the first of equals, as sample() does.
  const Cube cube = import::cell_cube(depth - 1, parent);
  std::optional<Hit> best[8];
  for (std::uint32_t t : candidates) {
    unsigned touched = import::triangle_touches_children(m.model.triangles[t], cube);
    for (; touched != 0; touched &= touched - 1) {
      const int i = std::countr_zero(touched);
      const glm::ivec3 v = origin + octet_offset(i);
      import::ClosestPoint p = import::closest_point(m.model.triangles[t], import::cell_cube(depth, v).centre);
      if (!best[i] || p.distance2 < best[i]->point.distance2) best[i] = Hit{t, p};
    }
  }
  for (int i = 0; i < 8; ++i) {
    out[i] = best[i] ? make_payload(surface_color(m.model, *best[i]), surface_normal(m.model, *best[i])) : k_empty;
  }
}

Classification MeshGenerator::classify(VoxelBox box, int depth) const {
  if (!valid_box(box, depth)) return {};
  const Impl& m = *impl_;
  int level = depth - box.log2_size;
  glm::ivec3 coords = box.origin >> box.log2_size;
  Cube cube = import::cell_cube(level, coords);
  TriangleOctree::Cell cell = m.octree.locate(level, coords);
  if (m.octree.is_inner(cell)) return {};  // many triangles may touch this cube
  std::vector<std::uint32_t> unused;     // a leaf's list is returned in place
  std::span<const std::uint32_t> candidates = m.octree.triangles_of(cell, unused);
  if (!candidates.empty()) {
    if (cell.level == level) return {};  // the node's list is exactly what may touch this cube
    for (std::uint32_t t : candidates) {
      if (import::triangle_may_overlap_cube(m.model.triangles[t], cube)) return {};
    }
  }
  // No triangle reaches the cube: it is all inside or all outside.
  if (m.fill && m.octree.inside(cell, cube.centre, candidates)) return {Coverage::uniform, m.interior};
  return {Coverage::empty, k_empty};
}

}  // namespace octaray
