// octaray: the sparse voxel octree, a pointer-free buffer (see layout.h).
// Only the builder makes one; load_svo() validates any buffer from a file.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>
#include <glm/vec3.hpp>

#include "octaray/layout.h"
#include "octaray/payload.hpp"
#include "octaray/result.hpp"

namespace octaray {

// surface_voxels() counts up to this many 32^3 tiles (the depth-12 sphere
// takes some 300,000).
inline constexpr std::uint64_t k_max_surface_tiles = std::uint64_t{1} << 22;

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

// One node: a payload and its child value (layout.h): OCTARAY_LEAF, or
// where its children are (the child block's offset; at branching 8 the
// offset of the child word that holds their masks and the block's link).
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
  Payload interior = k_empty;      // payload of every hidden child (layout.h); 0: none
  std::uint32_t node_count = 0;  // nodes in the tree, root included
  glm::vec3 bounds_min{0.0f};    // world box of the volume (unit cube default)
  glm::vec3 bounds_max{1.0f};
};

// Per-level figures of a tree (level 0 = root).
struct LevelCounts {
  std::vector<std::uint64_t> nodes;   // nodes at each level
  std::vector<std::uint64_t> leaves;  // solid childless nodes at each level
  std::vector<std::uint64_t> blocks;  // child blocks holding that level's nodes
  std::vector<std::uint64_t> words;   // node words of those blocks (level 0: the root's child word)
  bool shared = false;                // some block is reached from several parents (a DAG)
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
  // The same from counts level_counts() gave (no walk of a tree again).
  std::uint64_t solid_voxels(const LevelCounts& counts) const;

 private:
  SvoHeader header_;
  std::vector<std::uint32_t> words_;
};

// Solid voxels with a face neighbour that is empty or outside the grid:
// what rays from outside can meet (the figure bytes per surface voxel
// divide by). Counted in 32^3 tiles where the tree is neither empty nor
// solid through, on all cores (0.8 s for the depth-12 sphere on 2). Empty
// (not counted) past `max_tiles` tiles: a small DAG can stand for 2^60
// voxels and 2^40 on its surface.
std::optional<std::uint64_t> surface_voxels(const Svo& svo, std::uint64_t max_tiles = k_max_surface_tiles);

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
// The child block a node's child value names (layout.h): where its words
// start and the two masks of its children, W bits each (at branching 8 the
// low byte of a[0] and b[0]). Reads only in-range words of a validated
// buffer; the validator checks each before it asks.
struct ChildBlock {
  int bits = 1;
  std::uint32_t offset = 0;  // first word of the block
  std::uint32_t a[16], b[16];  // only the mask words of `bits` are set and read

  bool solid(std::uint32_t s) const { return (((a[s >> 5] | b[s >> 5]) >> (s & 31u)) & 1u) != 0; }
  bool stored(std::uint32_t s) const { return ((b[s >> 5] >> (s & 31u)) & 1u) != 0; }
  bool inner(std::uint32_t s) const { return (((a[s >> 5] & b[s >> 5]) >> (s & 31u)) & 1u) != 0; }
  std::uint32_t header_words() const { return OCTARAY_BLOCK_HEADER_WORDS(bits); }
  std::uint32_t payload_count() const;
  std::uint32_t inner_count() const;
  // Word of child s's payload (stored(s)) and of its child word (inner(s)).
  std::uint32_t payload_word(std::uint32_t s) const;
  std::uint32_t child_word(std::uint32_t s) const;
};
ChildBlock child_block(std::span<const std::uint32_t> words, std::uint32_t child, int bits);
// Far words of a branching-8 block: those its child words link to (0 at 64, 512).
std::uint32_t far_word_count(std::span<const std::uint32_t> words, const ChildBlock& block);
// Words of the block: header, payloads, child words, far words.
std::uint32_t block_word_count(std::span<const std::uint32_t> words, const ChildBlock& block);
// Child s of the block as a Node (empty when s is empty).
Node block_child(std::span<const std::uint32_t> words, const ChildBlock& block, std::uint32_t s, Payload interior);
// A block's content wherever it lies: at branching 8 its masks (a | b << 8,
// kept in the child word that links to it), its payload words, and for each
// child word the child's masks and the offset of the block it links to;
// wider blocks are their words (their child words are offsets already).
// Equal content below equal children means equal subtrees.
void resolved_block(std::span<const std::uint32_t> words, const ChildBlock& block, std::vector<std::uint32_t>& into);
// Every distinct block reachable from the root, once: the block, the tree
// level of its children, and its resolved_block() content.
struct StoredBlock {
  ChildBlock block;
  int level = 0;
  std::vector<std::uint32_t> words;
};
std::vector<StoredBlock> stored_blocks(const Svo& svo);
// Nodes stored below the root (every distinct block's children once).
std::uint64_t stored_node_count(const SvoHeader& header, std::span<const std::uint32_t> words);

}  // namespace octaray
