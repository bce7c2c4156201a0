// octaray: the sparse voxel octree, a pointer-free buffer (see layout.h).
// Only the builder makes one; load_svo() validates any buffer from a file.
#pragma once

#include <cstdint>
#include <span>
#include <vector>
#include <glm/vec3.hpp>

#include "octaray/layout.h"
#include "octaray/payload.hpp"
#include "octaray/result.hpp"

namespace octaray {

// Tree broadening: children per node.
enum class Branching : std::uint32_t { b8 = 8, b64 = 64, b512 = 512 };

// Bits per axis per level for a branching (1, 2, 3).
int bits_per_axis(Branching b);
// Parses 8, 64 or 512; an Error names anything else.
Result<Branching> branching_from_int(long value);
// Tree levels below the root for a grid of 2^depth voxels per axis:
// ceil(depth / bits). At 64/512 the top level may be partial (only the low
// corner of the root is inside the grid).
int levels_for(int depth, Branching b);

// One node: a payload and OCTARAY_LEAF or the word offset of its child block.
struct Node {
  Payload payload = k_empty;
  std::uint32_t child = OCTARAY_LEAF;
  bool is_leaf() const { return child == OCTARAY_LEAF; }
};

// Fixed facts about a tree; the file header holds the same fields.
struct SvoHeader {
  Branching branching = Branching::b8;
  std::uint32_t depth = 0;       // the grid has 2^depth voxels per axis
  std::uint32_t levels = 0;      // tree levels below the root
  Node root{};                     // the root node (not in the word array)
  std::uint32_t node_count = 0;  // nodes in the tree, root included
  glm::vec3 bounds_min{0.0f};    // world box of the volume (unit cube default)
  glm::vec3 bounds_max{1.0f};
};

// Per-level figures of a tree (level 0 = root).
struct LevelCounts {
  std::vector<std::uint64_t> nodes;   // nodes at each level
  std::vector<std::uint64_t> leaves;  // solid childless nodes at each level
  std::vector<std::uint64_t> blocks;  // child blocks holding that level's nodes
};

// An immutable sparse voxel octree. Thread-safety: const methods are safe
// from any number of threads.
class Svo {
 public:
  Svo() = default;
  // Takes a header and word array as the builder or loader made them.
  // Callers outside the library use build() or load_svo() instead.
  Svo(SvoHeader header, std::vector<std::uint32_t> words);

  const SvoHeader& header() const { return header_; }
  Branching branching() const { return header_.branching; }
  int bits() const { return bits_per_axis(header_.branching); }
  int depth() const { return static_cast<int>(header_.depth); }
  int levels() const { return static_cast<int>(header_.levels); }
  const Node& root() const { return header_.root; }
  // The node buffer, exactly as uploaded to the GPU.
  std::span<const std::uint32_t> words() const { return words_; }
  std::uint64_t node_count() const { return header_.node_count; }
  // Bytes of the node buffer (the root lives in the header).
  std::uint64_t byte_size() const { return words_.size() * 4ull; }

  // Child `slot` of an inner node, or an empty Node when that child is empty.
  Node child(const Node& node, std::uint32_t slot) const;

  // Payload at finest voxel `v`, descending at most to tree level
  // `max_level` (0 = root; -1 or >= levels() = the finest level reached).
  // Outside the grid: k_empty.
  Payload payload_at(glm::ivec3 v, int max_level = -1) const;

  // True when some child block has several parents (a DAG).
  bool shares_blocks() const;

  // Per-level node/leaf counts and the solid volume in finest voxels.
  LevelCounts level_counts() const;
  std::uint64_t solid_voxels() const;

 private:
  SvoHeader header_;
  std::vector<std::uint32_t> words_;
};

// A box of finest voxels [lo, hi) (empty when lo >= hi on any axis).
struct CellBox {
  glm::ivec3 lo{0}, hi{0};
  bool empty() const { return lo.x >= hi.x || lo.y >= hi.y || lo.z >= hi.z; }
};
// A box holding every solid voxel of the tree: exact down to the levels the
// walk reaches within `node_budget` visited nodes, conservative below (an
// unvisited inner node counts whole). Cheap for culling.
CellBox occupied_cells(const Svo& svo, std::uint32_t node_budget = 4096);

// Nodes of the tree with every shared block expanded: a DAG's tree form
// (node_count() for a tree), saturating at UINT64_MAX. What expanding a DAG
// costs, known before the walk (a 1 KB DAG can stand for 2^60 voxels).
std::uint64_t expanded_node_count(const Svo& svo);
// Words of the child block starting at `offset` (header + nodes).
std::uint32_t block_word_count(std::span<const std::uint32_t> words, std::uint32_t offset, int bits);
// Rank of `slot` among the set bits of the block's mask (its packed index).
std::uint32_t block_rank(std::span<const std::uint32_t> words, std::uint32_t offset, int bits,
                         std::uint32_t slot);
// Nodes stored in a well-formed word array (every block's children).
std::uint64_t stored_node_count(std::span<const std::uint32_t> words, int bits);
// True when child `slot` of the block is present.
bool block_has(std::span<const std::uint32_t> words, std::uint32_t offset, int bits, std::uint32_t slot);

}  // namespace octaray
