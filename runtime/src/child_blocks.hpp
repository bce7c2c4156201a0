// octaray (private): writing child blocks, shared by the builder and
// rebranch() so that both give the same bytes for the same tree.
#pragma once

#include <cstdint>
#include <span>
#include <vector>
#include <glm/vec3.hpp>

#include "octaray/builder.hpp"
#include "octaray/svo.hpp"

namespace octaray {

// The most words a node buffer may hold: child offsets are 32-bit, and
// OCTARAY_LEAF and a little headroom stay above every offset.
inline constexpr std::uint32_t k_max_words = 0xFFFFFFF0u;

// The W = 2^(3 bits) children of a node in slot order (x | y << b | z << 2b):
// one leaf when all are childless with the same payload; otherwise their
// packed block, appended to `out`, and a parent whose payload averages the
// solid children's.
Node pack_children(std::vector<std::uint32_t>& out, const Node* kids, int bits);

// Sets every child of the node at `node` (children of edge 2^child_log2)
// inside its sub-cube at `origin` of edge 2^log2 to `leaf`, and those
// outside the grid of edge `grid` (a partial top level) to Node{}.
void fill_children(Node* kids, int bits, int grid, glm::ivec3 node, glm::ivec3 origin, int log2, int child_log2, Node leaf);

// Rewrites the child offsets of every block in `words` by `delta`.
void relocate(std::span<std::uint32_t> words, std::uint32_t delta, int bits);

// The level at which a parallel walk splits into independent subtrees:
// enough of them to balance uneven surfaces over the workers; -1 for a
// tree too shallow to split.
inline int split_level_for(int bits, int levels) {
  int k = bits == 1 ? 3 : bits == 2 ? 2 : 1;
  return k < levels ? k : -1;
}

// The tree of `words` under `header`, its node_count set here; with
// `stats`, also its nodes, bytes, per-level counts and the process's peak
// resident set (the rest of BuildStats is the caller's).
Svo make_tree(SvoHeader header, std::vector<std::uint32_t> words, BuildStats* stats);

// The distinct blocks of a word buffer by content, for DAG sharing: open
// addressing over (key, offset) slots, the key a 32-bit fold of the block's
// FNV-1a hash that both picks the first slot and skips most word
// comparisons; linear probing, at most half full. A block's header fixes
// its length, so blocks of equal headers have equal lengths.
class BlockTable {
 public:
  // The block just appended to `out` at `offset` (it ends at out's end):
  // the offset of an equal block stored before, the new copy dropped again;
  // else `offset`, stored from now on.
  std::uint32_t share(std::vector<std::uint32_t>& out, std::uint32_t offset);
  // Blocks that share() dropped.
  std::uint64_t shared() const { return shared_; }
  std::uint64_t bytes() const { return slots_.capacity() * sizeof(Slot); }

 private:
  struct Slot {
    std::uint32_t key = 0;
    std::uint32_t offset_plus_one = 0;  // 0: a free slot
    bool used() const { return offset_plus_one != 0; }
  };

  static std::uint32_t key(std::uint64_t hash) { return static_cast<std::uint32_t>(hash ^ hash >> 32); }
  std::size_t mask() const { return slots_.size() - 1; }
  void place(Slot slot);
  void grow();

  std::vector<Slot> slots_;
  std::size_t size_ = 0;
  std::uint64_t shared_ = 0;
};

}  // namespace octaray
