#include "triangle_octree.hpp"

#include <numeric>

#include "path_parity.hpp"

namespace octaray::import {

TriangleOctree::TriangleOctree(std::span<const MeshTriangle> triangles, const Desc& desc)
    : triangles_(triangles), desc_(desc) {
  std::vector<std::uint32_t> all(triangles.size());
  std::iota(all.begin(), all.end(), 0u);
  std::vector<std::uint32_t> in_root;
  Cube root;
  for (std::uint32_t t : all) {
    if (triangle_may_overlap_cube(triangles[t], root)) in_root.push_back(t);
  }
  nodes_.emplace_back();
  if (desc_.label_inside) labels_.push_back(root_label());
  split(0, 0, glm::ivec3(0), in_root);
}

// Stores the node's list, then, if it holds too many, its eight children,
// each labelled from this node (while this node's list is at hand) before
// recursing. Depth is bounded by max_level, so recursion is fine.
void TriangleOctree::split(std::uint32_t node, int level, glm::ivec3 coords,
                           const std::vector<std::uint32_t>& triangles) {
  nodes_[node].begin = static_cast<std::uint32_t>(indices_.size());
  nodes_[node].count = static_cast<std::uint32_t>(triangles.size());
  indices_.insert(indices_.end(), triangles.begin(), triangles.end());
  levels_ = std::max(levels_, level);
  if (triangles.size() <= desc_.split_above || level >= desc_.max_level) return;

  auto first = static_cast<std::uint32_t>(nodes_.size());
  nodes_[node].first_child = first;
  nodes_.resize(nodes_.size() + 8);
  if (desc_.label_inside) labels_.resize(nodes_.size());
  Cube cube = cell_cube(level, coords);
  std::vector<std::uint32_t> inside_child;
  for (int slot = 0; slot < 8; ++slot) {
    glm::ivec3 child = coords * 2 + glm::ivec3(slot & 1, slot >> 1 & 1, slot >> 2 & 1);
    Cube child_cube = cell_cube(level + 1, child);
    inside_child.clear();  // reused: each recursion keeps its own vector
    for (std::uint32_t t : triangles) {
      if (triangle_may_overlap_cube(triangles_[t], child_cube)) inside_child.push_back(t);
    }
    if (desc_.label_inside) labels_[first + slot] = child_label(node, cube, child_cube, triangles);
    split(first + static_cast<std::uint32_t>(slot), level + 1, child, inside_child);
  }
}

// The root's reference point is labelled by a path to a point outside the
// bounding box of every triangle (so surely outside), tested against all
// triangles, those outside the unit cube included.
TriangleOctree::Label TriangleOctree::root_label() const {
  glm::dvec3 hi(1.0);
  for (const MeshTriangle& t : triangles_) {
    for (const glm::dvec3& c : t.corner) hi = glm::max(hi, c);
  }
  glm::dvec3 outside(hi.x + 1.0, 0.5, 0.5);
  std::vector<std::uint32_t> all(triangles_.size());
  std::iota(all.begin(), all.end(), 0u);
  Cube root;
  for (int k = 0; k < k_probe_points; ++k) {
    if (auto odd = path_parity(probe_point(root, k), outside, triangles_, all, root)) {
      return {*odd, static_cast<std::uint8_t>(k)};
    }
  }
  return {};
}

// A child's reference point is labelled from its parent's: the path between
// them lies inside the parent's cube, so only the parent's triangles can
// cross it.
TriangleOctree::Label TriangleOctree::child_label(std::uint32_t parent, const Cube& parent_cube,
                                                  const Cube& child_cube,
                                                  const std::vector<std::uint32_t>& parent_triangles) {
  Label from = labels_[parent];
  glm::dvec3 start = probe_point(parent_cube, from.probe);
  for (int k = 0; k < k_probe_points; ++k) {
    if (auto odd = path_parity(start, probe_point(child_cube, k), triangles_, parent_triangles, parent_cube)) {
      return {from.inside != *odd, static_cast<std::uint8_t>(k)};
    }
  }
  ++unresolved_;
  return {from.inside, 0};
}

TriangleOctree::Cell TriangleOctree::locate(int level, glm::ivec3 coords) const {
  std::uint32_t node = 0;
  int at = 0;
  while (at < level && nodes_[node].first_child != 0) {
    int shift = level - at - 1;
    glm::ivec3 bit = (coords >> shift) & 1;
    node = nodes_[node].first_child + static_cast<std::uint32_t>(bit.x | bit.y << 1 | bit.z << 2);
    ++at;
  }
  return {node, at, coords >> (level - at)};
}

std::span<const std::uint32_t> TriangleOctree::triangles_of(const Cell& cell) const {
  const Node& n = nodes_[cell.node];
  return {indices_.data() + n.begin, n.count};
}

bool TriangleOctree::inside(const Cell& cell, glm::dvec3 p) const {
  Label label = labels_[cell.node];
  Cube cube = cell_cube(cell.level, cell.coords);
  auto odd = path_parity(probe_point(cube, label.probe), p, triangles_, triangles_of(cell), cube);
  return label.inside != odd.value_or(false);
}

}  // namespace octaray::import
