// octaray (private): writing child blocks, shared by the builder and
// rebranch() so that both give the same bytes for the same tree.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <span>
#include <vector>
#include <glm/vec3.hpp>

#include "octaray/builder.hpp"
#include "physical_memory.hpp"
#include "octaray/svo.hpp"

namespace octaray {

// The most words a node buffer may hold: child offsets are 32-bit, and
// OCTARAY_LEAF and a little headroom stay above every offset.
inline constexpr std::uint32_t k_max_words = 0xFFFFFFF0u;

// A node as the writers hold it until its parent's block is written:
// where its child block starts and, at branching 8, its children's masks
// (they go into the child word the parent stores for it, layout.h).
struct PackedNode {
  Payload payload = k_empty;
  std::uint32_t block = OCTARAY_LEAF;  // OCTARAY_LEAF: no children
  std::uint32_t masks = 0;             // branching 8: a mask | b mask << 8
  bool is_leaf() const { return block == OCTARAY_LEAF; }
};

// How blocks are written: the branching, and the tree's interior payload
// (hidden children equal to it store no word).
struct BlockFormat {
  int bits = 1;
  Payload interior = k_empty;
};

// The W = 2^(3 bits) children of a node in slot order (x | y << b | z << 2b):
// one leaf when all are childless with the same payload; otherwise their
// block, appended to `out`, and a parent whose payload averages the solid
// children's.
PackedNode pack_children(std::vector<std::uint32_t>& out, const PackedNode* kids, const BlockFormat& format);

// Sets every child of the node at `node` (children of edge 2^child_log2)
// inside its sub-cube at `origin` of edge 2^log2 to `leaf`, and those
// outside the grid of edge `grid` (a partial top level) to empty.
void fill_children(PackedNode* kids, int bits, int grid, glm::ivec3 node, glm::ivec3 origin, int log2, int child_log2,
                   PackedNode leaf);

// Moves the tree below `root` (a tree, not a DAG) by `delta` words: every
// absolute offset in it (branching 8: far words; 64, 512: child words).
void relocate(std::span<std::uint32_t> words, const PackedNode& root, std::uint32_t delta, int bits);

// The finished tree: at branching 8 the root's child word (and its far
// word) appended to `words`; the header's root set.
void finish_root(SvoHeader& header, std::vector<std::uint32_t>& words, const PackedNode& root);

// The W children of the block below `node` (written with `format`) as
// pack_children() takes them.
void unpack_children(std::span<const std::uint32_t> words, const PackedNode& node, const BlockFormat& format, PackedNode* kids);

// The level at which a parallel walk splits into independent subtrees:
// enough of them to balance uneven surfaces over the workers; -1 for a
// tree too shallow to split.
inline int split_level_for(int bits, int levels) {
  int k = bits == 1 ? 3 : bits == 2 ? 2 : 1;
  return k < levels ? k : -1;
}

// A walk's memory against a limit (BuildDesc::max_bytes,
// RebranchDesc::max_bytes): each walker reports the capacity of its word
// buffer and DAG table as they change, and the walks stop once the sum
// passes the limit.
class MemoryGauge {
 public:
  explicit MemoryGauge(std::uint64_t limit) : limit_(limit) {}

  // Moves a share of the total from `share` to `now` bytes.
  void update(std::uint64_t& share, std::uint64_t now) {
    if (now == share) return;
    std::uint64_t total = now > share ? bytes_.fetch_add(now - share) + (now - share) : bytes_.fetch_sub(share - now) - (share - now);
    share = now;
    note(total);
  }
  // A share handed from one walker to another (a finished task's buffer)
  // leaves the total here when its buffer is freed.
  void release(std::uint64_t bytes) {
    std::uint64_t share = bytes;
    update(share, 0);
  }
  // A coming allocation of `bytes`: false (and over from now on) where it would pass the limit.
  bool admits(std::uint64_t bytes) {
    note(bytes_.load() + bytes);
    return !over();
  }
  bool over() const { return over_.load(std::memory_order_relaxed); }
  std::uint64_t limit() const { return limit_; }
  // The largest total seen (what BuildStats::peak_builder_bytes reports, so
  // a limit of a walk's reported peak lets it through).
  std::uint64_t peak() const { return peak_.load(); }

 private:
  void note(std::uint64_t total) {
    std::uint64_t seen = peak_.load(std::memory_order_relaxed);
    while (total > seen && !peak_.compare_exchange_weak(seen, total, std::memory_order_relaxed)) {
    }
    if (total > limit_) over_.store(true, std::memory_order_relaxed);
  }

  std::uint64_t limit_;
  std::atomic<std::uint64_t> bytes_{0}, peak_{0};
  std::atomic<bool> over_{false};
};

// A max_bytes setting, 0 read as three quarters of physical memory.
inline std::uint64_t memory_limit(std::uint64_t max_bytes) {
  if (max_bytes > 0) return max_bytes;
  std::uint64_t physical = physical_memory_bytes();
  return physical > 0 ? physical / 4 * 3 : UINT64_MAX;
}

// "12.5 MiB".
std::string mebibytes(std::uint64_t bytes);

// Words the blocks above a split level can take: at most W^l blocks at level l.
inline std::size_t words_above_split(int bits, int split) {
  std::size_t above = 0;
  for (int l = 0; l < split; ++l) {
    above += (std::size_t{1} << (3 * bits * l)) * (OCTARAY_BLOCK_HEADER_WORDS(bits) + (3u << (3 * bits)) + 1u);
  }
  return above;
}

// The tree of `words` under `header`, its node_count set here; with
// `stats`, also its nodes, bytes, per-level counts and the process's peak
// resident set (the rest of BuildStats is the caller's).
Svo make_tree(SvoHeader header, std::vector<std::uint32_t> words, BuildStats* stats);

// The distinct blocks of a word buffer by content, for DAG sharing: open
// addressing over (key, masks, offset) slots, the key a 32-bit fold of the
// FNV-1a hash of the block's resolved_block() content that both picks the
// first slot and skips most comparisons; linear probing, at most half full.
class BlockTable {
 public:
  // The block just appended to `out` (it ends at out's end), `node` as
  // pack_children() gave it: the offset of a block of equal masks and equal
  // resolved_block() content stored before, the new copy dropped again;
  // else node.block, stored from now on.
  std::uint32_t share(std::vector<std::uint32_t>& out, const PackedNode& node, int bits);
  // Blocks that share() dropped.
  std::uint64_t shared() const { return shared_; }
  std::uint64_t bytes() const { return slots_.capacity() * sizeof(Slot); }

 private:
  struct Slot {
    std::uint32_t key = 0;
    std::uint32_t masks = 0;
    std::uint32_t offset_plus_one = 0;  // 0: a free slot
    bool used() const { return offset_plus_one != 0; }
  };

  static std::uint32_t key(std::uint64_t hash) { return static_cast<std::uint32_t>(hash ^ hash >> 32); }
  std::size_t mask() const { return slots_.size() - 1; }
  void place(Slot slot);
  void grow();

  std::vector<Slot> slots_;
  std::vector<std::uint32_t> content_, stored_content_;  // scratch of share()
  std::size_t size_ = 0;
  std::uint64_t shared_ = 0;
};

}  // namespace octaray
