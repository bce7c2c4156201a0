#include "octaray/svo.hpp"

#include <glm/common.hpp>

#include <cassert>
#include <unordered_map>

#include "bit_count.hpp"

namespace octaray {

int bits_per_axis(Branching b) {
  switch (b) {
    case Branching::b8: return 1;
    case Branching::b64: return 2;
    case Branching::b512: return 3;
  }
  return 1;
}

Result<Branching> branching_from_int(long value) {
  if (value == 8) return Branching::b8;
  if (value == 64) return Branching::b64;
  if (value == 512) return Branching::b512;
  return Error{"branching must be 8, 64 or 512 (got " + std::to_string(value) + ")"};
}

int levels_for(int depth, Branching b) {
  int bits = bits_per_axis(b);
  return (depth + bits - 1) / bits;
}

std::uint32_t block_rank(std::span<const std::uint32_t> words, std::uint32_t offset, int bits,
                         std::uint32_t slot) {
  std::uint32_t w = slot >> 5;
  std::uint32_t below = bit_count(words[offset + w] & ((1u << (slot & 31u)) - 1u));
  if (bits == 3) return below + ((words[offset + 16 + (w >> 1)] >> ((w & 1u) * 16u)) & 0xFFFFu);
  if (bits == 2 && w == 1) return below + bit_count(words[offset]);
  return below;
}

bool block_has(std::span<const std::uint32_t> words, std::uint32_t offset, int bits, std::uint32_t slot) {
  (void)bits;
  return (words[offset + (slot >> 5)] >> (slot & 31u) & 1u) != 0;
}

std::uint32_t block_word_count(std::span<const std::uint32_t> words, std::uint32_t offset, int bits) {
  std::uint32_t children = 0;
  for (std::uint32_t i = 0; i < OCTARAY_MASK_WORDS(bits); ++i) children += bit_count(words[offset + i]);
  return OCTARAY_BLOCK_HEADER_WORDS(bits) + children * OCTARAY_NODE_WORDS;
}

std::uint64_t stored_node_count(std::span<const std::uint32_t> words, int bits) {
  std::uint64_t nodes = 0;
  for (std::uint32_t at = 0; at < words.size(); at += block_word_count(words, at, bits)) {
    nodes += (block_word_count(words, at, bits) - OCTARAY_BLOCK_HEADER_WORDS(bits)) / OCTARAY_NODE_WORDS;
  }
  return nodes;
}

std::uint64_t expanded_node_count(const Svo& svo) {
  if (svo.root().is_leaf()) return 1;
  if (!svo.shares_blocks()) return svo.node_count();
  std::span<const std::uint32_t> words = svo.words();
  const int bits = svo.bits();
  auto add = [](std::uint64_t a, std::uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; };
  // Child blocks precede their parents (validate_svo() holds every tree to
  // it), so one pass in word order sees each block's children first.
  std::unordered_map<std::uint32_t, std::uint64_t> below;  // block offset -> its nodes and all beneath them
  for (std::uint32_t at = 0; at < words.size(); at += block_word_count(words, at, bits)) {
    std::uint64_t nodes = 0;
    std::uint32_t end = at + block_word_count(words, at, bits);
    for (std::uint32_t n = at + OCTARAY_BLOCK_HEADER_WORDS(bits); n < end; n += OCTARAY_NODE_WORDS) {
      nodes = add(nodes, 1);
      if (words[n + 1] == OCTARAY_LEAF) continue;
      auto it = below.find(words[n + 1]);
      if (it != below.end()) nodes = add(nodes, it->second);
    }
    below[at] = nodes;
  }
  auto it = below.find(svo.root().child);
  return add(1, it == below.end() ? 0 : it->second);
}

Svo::Svo(SvoHeader header, std::vector<std::uint32_t> words)
    : header_(header), words_(std::move(words)) {}

Node Svo::child(const Node& node, std::uint32_t slot) const {
  assert(!node.is_leaf());
  if (!block_has(words_, node.child, bits(), slot)) return {};
  std::uint32_t at = node.child + OCTARAY_BLOCK_HEADER_WORDS(bits()) +
                     block_rank(words_, node.child, bits(), slot) * OCTARAY_NODE_WORDS;
  return {words_[at], words_[at + 1]};
}

Payload Svo::payload_at(glm::ivec3 v, int max_level) const {
  int size = 1 << depth();
  if (v.x < 0 || v.y < 0 || v.z < 0 || v.x >= size || v.y >= size || v.z >= size) return k_empty;
  if (max_level < 0 || max_level > levels()) max_level = levels();
  int b = bits();
  std::uint32_t sub_mask = (1u << b) - 1u;
  Node node = root();
  for (int level = 0; level < max_level && !node.is_leaf(); ++level) {
    int shift = (levels() - level - 1) * b;
    glm::uvec3 sub = (glm::uvec3(v) >> static_cast<unsigned>(shift)) & sub_mask;
    node = child(node, sub.x | sub.y << b | sub.z << 2 * b);
    if (node.payload == k_empty) return k_empty;
  }
  return node.payload;
}

bool Svo::shares_blocks() const {
  std::vector<bool> seen(words_.size());
  for (std::uint32_t at = 0; at < words_.size();) {
    std::uint32_t end = at + block_word_count(words_, at, bits());
    for (std::uint32_t n = at + OCTARAY_BLOCK_HEADER_WORDS(bits()); n < end; n += OCTARAY_NODE_WORDS) {
      std::uint32_t child = words_[n + 1];
      if (child == OCTARAY_LEAF) continue;
      if (seen[child]) return true;
      seen[child] = true;
    }
    at = end;
  }
  return false;
}

LevelCounts Svo::level_counts() const {
  LevelCounts counts;
  counts.nodes.assign(levels() + 1, 0);
  counts.leaves.assign(levels() + 1, 0);
  counts.blocks.assign(levels() + 1, 0);
  counts.nodes[0] = 1;
  if (root().is_leaf()) {
    counts.leaves[0] = root().payload != k_empty;
    return counts;
  }
  // Stored nodes, each counted once: a block shared in DAG mode counts at
  // the first level it is reached from.
  std::vector<bool> seen(words_.size());
  std::vector<std::pair<std::uint32_t, int>> todo{{root().child, 1}};
  int b = bits();
  while (!todo.empty()) {
    auto [block, level] = todo.back();
    todo.pop_back();
    if (seen[block]) continue;
    seen[block] = true;
    ++counts.blocks[level];
    std::uint32_t first = block + OCTARAY_BLOCK_HEADER_WORDS(b);
    std::uint32_t end = block + block_word_count(words_, block, b);
    for (std::uint32_t at = first; at < end; at += OCTARAY_NODE_WORDS) {
      ++counts.nodes[level];
      if (words_[at + 1] == OCTARAY_LEAF) {
        ++counts.leaves[level];
      } else {
        todo.push_back({words_[at + 1], level + 1});
      }
    }
  }
  return counts;
}

std::uint64_t Svo::solid_voxels() const {
  const int b = bits();
  const std::uint64_t grid = std::uint64_t{1} << depth();
  if (root().is_leaf()) return root().payload == k_empty ? 0 : grid * grid * grid;
  // Below the root every stored node lies inside the grid (validate_svo()
  // refuses a root child outside it, and a child of a partial top level is
  // inside or outside whole), so a leaf at `level` is its whole cube.
  auto cube = [&](int level) {
    std::uint64_t edge = std::uint64_t{1} << ((levels() - level) * b);
    return edge * edge * edge;
  };
  if (!shares_blocks()) {  // every stored leaf once: the per-level counts say it all
    LevelCounts counts = level_counts();
    std::uint64_t sum = 0;
    for (int level = 1; level <= levels(); ++level) sum += counts.leaves[static_cast<std::size_t>(level)] * cube(level);
    return sum;
  }
  // A DAG: each block's volume once per level it is reached at.
  std::unordered_map<std::uint64_t, std::uint64_t> memo;
  auto volume = [&](auto&& self, std::uint32_t block, int level) -> std::uint64_t {
    const std::uint64_t key = std::uint64_t{block} << 5 | static_cast<std::uint64_t>(level);
    if (auto it = memo.find(key); it != memo.end()) return it->second;
    std::uint64_t sum = 0;
    std::uint32_t end = block + block_word_count(words_, block, b);
    for (std::uint32_t n = block + OCTARAY_BLOCK_HEADER_WORDS(b); n < end; n += OCTARAY_NODE_WORDS) {
      sum += words_[n + 1] == OCTARAY_LEAF ? cube(level) : self(self, words_[n + 1], level + 1);
    }
    memo.emplace(key, sum);
    return sum;
  };
  return volume(volume, root().child, 1);
}

CellBox occupied_cells(const Svo& svo, std::uint32_t node_budget) {
  const int bits = svo.bits(), grid = 1 << svo.depth();
  CellBox box{glm::ivec3(grid), glm::ivec3(0)};
  std::uint32_t visited = 0;
  auto add = [&](glm::ivec3 origin, int log2) {
    box.lo = glm::min(box.lo, origin);
    box.hi = glm::max(box.hi, glm::min(origin + (1 << log2), glm::ivec3(grid)));
  };
  // Depth first, so the budget refines one region fully before the next.
  auto walk = [&](auto&& self, const Node& node, glm::ivec3 origin, int level) -> void {
    if (node.payload == k_empty && node.is_leaf()) return;
    int log2 = (svo.levels() - level) * bits;
    if (node.is_leaf() || ++visited > node_budget) return add(origin, log2);
    int child_log2 = log2 - bits, side = 1 << bits;
    for (int slot = 0; slot < side * side * side; ++slot) {
      glm::ivec3 sub{slot & (side - 1), (slot >> bits) & (side - 1), slot >> (2 * bits)};
      glm::ivec3 o = origin + (sub << child_log2);
      if (o.x >= grid || o.y >= grid || o.z >= grid) continue;
      Node c = svo.child(node, static_cast<std::uint32_t>(slot));
      if (c.payload != k_empty || !c.is_leaf()) self(self, c, o, level + 1);
    }
  };
  walk(walk, svo.root(), glm::ivec3(0), 0);
  return box;
}

}  // namespace octaray
