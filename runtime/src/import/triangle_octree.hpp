// Triangles binned top-down into an octree over the unit cube, so a query
// for a cube looks at a handful of triangles instead of all of them.
#pragma once

#include <array>
#include <cstdint>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

#include "octaray/gltf.hpp"
#include "triangle_box.hpp"

namespace octaray::import {

// Each leaf keeps the triangles that may overlap its cube (the widened
// exact test, so the list is never missing one that touches); a leaf with
// no triangle is empty space. Nodes split until they hold few triangles
// or reach the deepest level; inner nodes keep no list (it would be every
// triangle again at every level: 18 references per triangle instead of 4). Immutable once built: const queries are safe
// from any number of threads.
class TriangleOctree {
 public:
  struct Desc {
    int max_level = 10;           // deepest level (cells 2^-max_level wide)
    // A node with more triangles than this splits. 12 rather than 8: the
    // 810k-triangle dragon loads in 449 ms instead of 738 (half the nodes),
    // and the build at depth 11 pays 2352 ms instead of 2219 for it.
    std::size_t split_above = 12;
    bool label_inside = false;    // compute even-odd inside labels (closed meshes only)
    // Labels each of the root's eight subtrees tries to decide (each costs up
    // to 32 x 32 path tests) before it stops trying: faces that coincide or
    // cross everywhere (a 1 KB hostile file) made it take seconds.
    std::size_t max_unresolved = 64;
  };

  // The node a query ends in: the query's own cell, or a leaf above it.
  struct Cell {
    std::uint32_t node = 0;
    int level = 0;         // the node's level (0 = the unit cube)
    glm::ivec3 coords{0};  // the node's cell in the 2^level grid
  };

  TriangleOctree() = default;
  // `triangles` must outlive the octree.
  TriangleOctree(std::span<const MeshTriangle> triangles, const Desc& desc);

  // The deepest node on the way to cell `coords` (each in 0..2^level-1) of the 2^level grid.
  Cell locate(int level, glm::ivec3 coords) const;
  // Whether the cell is an inner node (a query coarser than the leaves):
  // it holds more triangles than a leaf may, so it is never empty.
  bool is_inner(const Cell& cell) const { return tree_.nodes[cell.node].first_child != 0; }
  // Indices of the triangles that may overlap the node's cube, ascending
  // (none: empty space). A leaf's list is returned as it is; an inner node's
  // is gathered from its leaves into `scratch`.
  std::span<const std::uint32_t> triangles_of(const Cell& cell, std::vector<std::uint32_t>& scratch) const;
  // Even-odd inside label of point `p` of the node's cube, which must be off
  // every triangle (label_inside only): the node's reference point's label and
  // the parity of the path from it to `p`; `candidates` is triangles_of(cell).
  bool inside(const Cell& cell, glm::dvec3 p, std::span<const std::uint32_t> candidates) const;

  std::size_t node_count() const { return tree_.nodes.size(); }
  int levels() const { return tree_.levels; }
  std::size_t reference_count() const { return tree_.indices.size(); }
  // Inside labels the build could not decide robustly and guessed (0 in practice).
  std::size_t unresolved_labels() const { return tree_.unresolved; }

  struct Node {
    std::uint32_t first_child = 0;       // index of 8 consecutive children; 0: a leaf (the root is no one's child)
    std::uint32_t begin = 0, count = 0;  // range of Tree::indices (leaves only)
  };
  // Inside data of a node: the label of its reference point, probe point
  // `probe` of its cube (see probe_point), chosen off every triangle.
  struct Label {
    bool inside = false;
    std::uint8_t probe = 0;
  };
  struct Tree {
    std::vector<Node> nodes;             // nodes[0] is the root
    std::vector<std::uint32_t> indices;  // every leaf's triangle list
    std::vector<Label> labels;           // one per node with label_inside
    int levels = 0;
    std::size_t unresolved = 0;
  };

 private:
  std::span<const MeshTriangle> triangles_;
  Tree tree_;
};

}  // namespace octaray::import
