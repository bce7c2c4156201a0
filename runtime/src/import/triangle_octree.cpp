#include "triangle_octree.hpp"

#include <algorithm>

#include <tbb/parallel_for.h>

#include <array>
#include <bit>
#include <glm/vector_relational.hpp>
#include <numeric>
#include <optional>

#include "huge_pages.hpp"
#include "path_parity.hpp"

namespace octaray::import {
namespace {

using Label = TriangleOctree::Label;
using Tree = TriangleOctree::Tree;
// Bounds triangles_of's walk stack: 7 entries per level and 8 more.
constexpr int k_max_octree_level = 30;

using List = std::vector<std::uint32_t>;
using Span = std::span<const std::uint32_t>;

// The eight children's lists of one node, back to back.
struct Bins {
  std::vector<std::uint32_t> items;
  std::array<std::uint32_t, 9> offsets{};
  Span operator[](int slot) const { return {items.data() + offsets[slot], offsets[slot + 1] - offsets[slot]}; }
};

// What one walk reuses: a node's bins live while its children are walked,
// so each level has its own, shared by all the nodes of that level in turn
// (no allocation per node once they have grown); the masks are per node.
struct Scratch {
  std::array<Bins, k_max_octree_level> levels;  // splits happen above max_level
  std::vector<std::uint8_t> masks;
};


glm::ivec3 child_coords(glm::ivec3 parent, int slot) {
  return parent * 2 + glm::ivec3(slot & 1, slot >> 1 & 1, slot >> 2 & 1);
}

// Builds trees top-down. Each node's list is filtered from its parent's, so
// a triangle is only ever tested against cubes whose parent it may overlap.
class OctreeBuilder {
 public:
  OctreeBuilder(std::span<const MeshTriangle> triangles, const TriangleOctree::Desc& desc)
      : triangles_(triangles), desc_(desc) {
    desc_.max_level = std::clamp(desc_.max_level, 0, k_max_octree_level);
  }

  Tree build() const;

 private:
  struct Bounds {
    glm::dvec3 lo, hi;
  };

  bool may_overlap(std::uint32_t triangle, const Bounds& b, const Cube& cube) const;
  void bin_children(int level, glm::ivec3 coords, Span triangles, Bins& out, std::vector<std::uint8_t>& masks) const;
  bool wants_split(int level, Span triangles) const;
  static void store(Tree& tree, std::uint32_t node, int level, Span triangles);
  void split(Tree& tree, std::uint32_t node, int level, glm::ivec3 coords, Span triangles, Scratch& scratch) const;
  std::optional<Label> root_label() const;
  Label child_label(Tree& tree, Label parent, const Cube& parent_cube, const Cube& child_cube,
                    Span parent_triangles) const;
  static void splice(Tree& into, std::uint32_t node, Tree&& part);

  std::span<const MeshTriangle> triangles_;
  TriangleOctree::Desc desc_;
  // A triangle's bounding box, worked out where it is needed (storing it
  // cost 48 bytes a triangle: 39 MB for 810k triangles).
  Bounds bounds(std::uint32_t triangle) const {
    const MeshTriangle& t = triangles_[triangle];
    return {glm::min(glm::min(t.corner[0], t.corner[1]), t.corner[2]),
            glm::max(glm::max(t.corner[0], t.corner[1]), t.corner[2])};
  }
};

// triangle_may_overlap_cube, with the triangle's bounding box first: most
// triangles lie well inside or well outside a small cube, and only those
// straddling its faces need the separating-axis test.
bool OctreeBuilder::may_overlap(std::uint32_t triangle, const Bounds& b, const Cube& cube) const {
  double reach = cube.half + k_overlap_slack;
  glm::dvec3 lo = cube.centre - reach, hi = cube.centre + reach;
  if (glm::any(glm::greaterThan(b.lo, hi)) || glm::any(glm::lessThan(b.hi, lo))) return false;
  if (glm::all(glm::greaterThanEqual(b.lo, lo)) && glm::all(glm::lessThanEqual(b.hi, hi))) return true;
  return triangle_may_overlap_cube(triangles_[triangle], cube);
}

// Each triangle is tested only against the children its bounding box
// reaches (one or two per axis, decided against the cube's centre planes).
// Two passes: which children each triangle goes to (a mask) and how many
// each child gets, then the lists, each in its parent's (ascending) order.
void OctreeBuilder::bin_children(int level, glm::ivec3 coords, Span triangles, Bins& out,
                                 std::vector<std::uint8_t>& masks) const {
  std::array<Cube, 8> cubes;
  for (int slot = 0; slot < 8; ++slot)
    cubes[static_cast<std::size_t>(slot)] = cell_cube(level + 1, child_coords(coords, slot));
  const Cube parent = cell_cube(level, coords);
  const glm::dvec3 centre = parent.centre;
  const double reach = parent.half + k_overlap_slack;
  std::array<std::uint32_t, 8> counts{};
  masks.resize(triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const std::uint32_t t = triangles[i];
    const Bounds b = bounds(t);
    glm::bvec3 low = glm::lessThanEqual(b.lo, centre + k_overlap_slack);
    glm::bvec3 high = glm::greaterThanEqual(b.hi, centre - k_overlap_slack);
    // The triangle is in the parent's list. On one side of every centre
    // plane, the only child it reaches holds all of it that is in the
    // parent. Across one plane only, and inside the parent: being
    // connected, it meets the plane's slab inside the parent, so it meets
    // both children. Only the rest needs the separating-axis test.
    int straddled = (low.x && high.x) + (low.y && high.y) + (low.z && high.z);
    bool certain = straddled == 0 || (straddled == 1 && glm::all(glm::greaterThanEqual(b.lo, centre - reach)) &&
                                      glm::all(glm::lessThanEqual(b.hi, centre + reach)));
    std::uint8_t mask = 0;
    for (std::size_t slot = 0; slot < 8; ++slot) {
      bool reaches = (slot & 1 ? high.x : low.x) && (slot & 2 ? high.y : low.y) && (slot & 4 ? high.z : low.z);
      if (reaches && (certain || may_overlap(t, b, cubes[slot]))) {
        mask |= static_cast<std::uint8_t>(1u << slot);
        ++counts[slot];
      }
    }
    masks[i] = mask;
  }
  out.offsets[0] = 0;
  for (int slot = 0; slot < 8; ++slot) out.offsets[slot + 1] = out.offsets[slot] + counts[slot];
  out.items.resize(out.offsets[8]);
  std::array<std::uint32_t, 8> cursor;
  std::copy_n(out.offsets.begin(), 8, cursor.begin());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    for (unsigned mask = masks[i]; mask != 0; mask &= mask - 1) {
      out.items[cursor[static_cast<std::size_t>(std::countr_zero(mask))]++] = triangles[i];
    }
  }
}

// Whether a node with this list splits (when its children divide the list).
bool OctreeBuilder::wants_split(int level, Span triangles) const {
  return triangles.size() > desc_.split_above && level < desc_.max_level;
}

// Makes the node a leaf holding `triangles`.
void OctreeBuilder::store(Tree& tree, std::uint32_t node, int level, Span triangles) {
  tree.nodes[node].begin = static_cast<std::uint32_t>(tree.indices.size());
  tree.nodes[node].count = static_cast<std::uint32_t>(triangles.size());
  tree.indices.insert(tree.indices.end(), triangles.begin(), triangles.end());
  tree.levels = std::max(tree.levels, level);
}

// Whether splitting sorts the triangles at all: some child that holds any
// holds fewer than the node, or one child holds them all (a cluster in a
// corner: the next split shrinks the cube around it). Coincident triangles
// (a face repeated, a mesh instanced in place) otherwise fill every child
// along their surface with the whole list, down to max_level: a small file
// could take gigabytes. (Stopping at one full child too left a 1,464-
// triangle cluster of the dragon in a leaf at level 3: 14.5 candidates per
// sample where 4 will do.)
bool divides(const Bins& bins, std::size_t count) {
  int full = 0;
  for (int slot = 0; slot < 8; ++slot) {
    std::size_t size = bins[slot].size();
    if (size > 0 && size < count) return true;
    full += size == count;
  }
  return full == 1;
}

// A leaf holding the node's list, or its eight children, each labelled from
// this node (while this node's list is at hand) before recursing. Only
// leaves keep lists (triangles_of gathers an inner node's). Depth is bounded
// by max_level, so recursion is fine.
void OctreeBuilder::split(Tree& tree, std::uint32_t node, int level, glm::ivec3 coords, Span triangles,
                          Scratch& scratch) const {
  if (!wants_split(level, triangles)) return store(tree, node, level, triangles);
  Bins& bins = scratch.levels[static_cast<std::size_t>(level)];
  bin_children(level, coords, triangles, bins, scratch.masks);
  if (!divides(bins, triangles.size())) return store(tree, node, level, triangles);
  auto first = static_cast<std::uint32_t>(tree.nodes.size());
  tree.nodes[node].first_child = first;
  tree.nodes.resize(tree.nodes.size() + 8);
  if (desc_.label_inside) tree.labels.resize(tree.nodes.size());
  Cube cube = cell_cube(level, coords);
  for (int slot = 0; slot < 8; ++slot) {
    glm::ivec3 child = child_coords(coords, slot);
    if (desc_.label_inside) {
      tree.labels[first + slot] = child_label(tree, tree.labels[node], cube, cell_cube(level + 1, child), triangles);
    }
    split(tree, first + static_cast<std::uint32_t>(slot), level + 1, child, bins[slot], scratch);
  }
}

// The root and its eight children are built here; the children's subtrees
// on worker threads, each into a tree of its own, spliced in slot order, so
// the result does not depend on the thread count.
Tree OctreeBuilder::build() const {
  Tree tree;
  tree.nodes.emplace_back();
  List in_root;
  for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
    if (may_overlap(t, bounds(t), Cube{})) in_root.push_back(t);
  }
  if (desc_.label_inside) {
    // Every label derives from the root's: without it none can be trusted.
    std::optional<Label> root = root_label();
    if (!root) tree.unresolved = desc_.max_unresolved;
    tree.labels.push_back(root.value_or(Label{}));
  }
  if (!wants_split(0, in_root)) {
    store(tree, 0, 0, in_root);
    return tree;
  }
  Bins lists;
  std::vector<std::uint8_t> masks;
  bin_children(0, glm::ivec3(0), in_root, lists, masks);
  if (!divides(lists, in_root.size())) {
    store(tree, 0, 0, in_root);
    return tree;
  }
  tree.nodes[0].first_child = 1;
  std::array<Tree, 8> parts;
  for (int slot = 0; slot < 8; ++slot) {
    parts[slot].nodes.emplace_back();
    if (desc_.label_inside) {
      parts[slot].labels.push_back(
          child_label(parts[slot], tree.labels[0], Cube{}, cell_cube(1, child_coords({0, 0, 0}, slot)), in_root));
    }
  }
  tbb::parallel_for(0, 8, [&](int slot) {
    Scratch scratch;
    split(parts[slot], 0, 1, child_coords({0, 0, 0}, slot), lists[slot], scratch);
  });
  std::size_t nodes = 9, indices = tree.indices.size();
  for (const Tree& part : parts) nodes += part.nodes.size() - 1, indices += part.indices.size();
  tree.nodes.reserve(nodes);
  tree.indices.reserve(indices);
  advise_huge_pages(tree.nodes.data(), nodes * sizeof(TriangleOctree::Node));
  advise_huge_pages(tree.indices.data(), indices * sizeof(std::uint32_t));
  tree.nodes.resize(9);
  if (desc_.label_inside) tree.labels.reserve(nodes), tree.labels.resize(9);
  for (int slot = 0; slot < 8; ++slot) splice(tree, 1 + static_cast<std::uint32_t>(slot), std::move(parts[slot]));
  return tree;
}

// Appends `part` (its root becoming node `node` of `into`), renumbering its
// node and index offsets.
void OctreeBuilder::splice(Tree& into, std::uint32_t node, Tree&& part) {
  auto index_base = static_cast<std::uint32_t>(into.indices.size());
  auto node_base = static_cast<std::uint32_t>(into.nodes.size()) - 1;  // part's node k > 0 goes to node_base + k
  for (TriangleOctree::Node& n : part.nodes) {
    n.begin += index_base;
    if (n.first_child != 0) n.first_child += node_base;
  }
  into.nodes[node] = part.nodes[0];
  into.nodes.insert(into.nodes.end(), part.nodes.begin() + 1, part.nodes.end());
  if (!part.labels.empty()) {
    into.labels[node] = part.labels[0];
    into.labels.insert(into.labels.end(), part.labels.begin() + 1, part.labels.end());
  }
  into.indices.insert(into.indices.end(), part.indices.begin(), part.indices.end());
  into.levels = std::max(into.levels, part.levels);
  into.unresolved += part.unresolved;
}

// The root's reference point is labelled by a path to a point outside the
// bounding box of every triangle (so surely outside), tested against all
// triangles, those outside the unit cube included.
std::optional<Label> OctreeBuilder::root_label() const {
  glm::dvec3 hi(1.0);
  for (std::uint32_t t = 0; t < triangles_.size(); ++t) hi = glm::max(hi, bounds(t).hi);
  glm::dvec3 outside(hi.x + 1.0, 0.5, 0.5);
  List all(triangles_.size());
  std::iota(all.begin(), all.end(), 0u);
  for (int k = 0; k < k_probe_points; ++k) {
    if (auto odd = path_parity(probe_point(Cube{}, k), outside, triangles_, all, Cube{})) {
      return Label{*odd, static_cast<std::uint8_t>(k)};
    }
  }
  return std::nullopt;
}

// A child's reference point is labelled from its parent's: the path between
// them lies inside the parent's cube, so only the parent's triangles can
// cross it.
Label OctreeBuilder::child_label(Tree& tree, Label parent, const Cube& parent_cube, const Cube& child_cube,
                                 Span parent_triangles) const {
  if (tree.unresolved >= desc_.max_unresolved) {  // this subtree's labels are not to be trusted anyway
    ++tree.unresolved;
    return {parent.inside, 0};
  }
  glm::dvec3 start = probe_point(parent_cube, parent.probe);
  for (int k = 0; k < k_probe_points; ++k) {
    if (auto odd = path_parity(start, probe_point(child_cube, k), triangles_, parent_triangles, parent_cube)) {
      return {parent.inside != *odd, static_cast<std::uint8_t>(k)};
    }
  }
  ++tree.unresolved;
  return {parent.inside, 0};
}

}  // namespace

TriangleOctree::TriangleOctree(std::span<const MeshTriangle> triangles, const Desc& desc)
    : triangles_(triangles), tree_(OctreeBuilder(triangles, desc).build()) {}

TriangleOctree::Cell TriangleOctree::locate(int level, glm::ivec3 coords) const {
  std::uint32_t node = 0;
  int at = 0;
  while (at < level && tree_.nodes[node].first_child != 0) {
    int shift = level - at - 1;
    glm::ivec3 bit = (coords >> shift) & 1;
    node = tree_.nodes[node].first_child + static_cast<std::uint32_t>(bit.x | bit.y << 1 | bit.z << 2);
    ++at;
  }
  return {node, at, coords >> (level - at)};
}

std::span<const std::uint32_t> TriangleOctree::triangles_of(const Cell& cell, std::vector<std::uint32_t>& scratch) const {
  const Node& n = tree_.nodes[cell.node];
  if (n.first_child == 0) return {tree_.indices.data() + n.begin, n.count};
  // An inner node: the union of its leaves' lists, ascending. Every triangle
  // that touches the node's cube touches one of its leaves' (they tile it),
  // so this holds every triangle the node's own list would have.
  scratch.clear();
  std::uint32_t stack[7 * k_max_octree_level + 8];
  int top = 0;
  stack[top++] = cell.node;
  while (top > 0) {
    const Node& at = tree_.nodes[stack[--top]];
    if (at.first_child == 0) {
      scratch.insert(scratch.end(), tree_.indices.begin() + at.begin, tree_.indices.begin() + at.begin + at.count);
    } else {
      for (std::uint32_t c = 0; c < 8; ++c) stack[top++] = at.first_child + c;
    }
  }
  std::sort(scratch.begin(), scratch.end());
  scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
  return scratch;
}

bool TriangleOctree::inside(const Cell& cell, glm::dvec3 p, std::span<const std::uint32_t> candidates) const {
  Label label = tree_.labels[cell.node];
  Cube cube = cell_cube(cell.level, cell.coords);
  auto odd = path_parity(probe_point(cube, label.probe), p, triangles_, candidates, cube);
  return label.inside != odd.value_or(false);
}

}  // namespace octaray::import
