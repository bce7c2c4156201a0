#include "octaray/svo.hpp"

#include <glm/common.hpp>

#include <cassert>
#include <unordered_map>
#include <utility>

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

namespace {

std::uint32_t count_bits(const std::uint32_t* m, std::uint32_t words) {
  std::uint32_t n = 0;
  for (std::uint32_t w = 0; w < words; ++w) n += bit_count(m[w]);
  return n;
}

std::uint32_t mask_words(int bits) { return bits == 1 ? 1u : OCTARAY_MASK_WORDS(bits); }

// Every distinct block reachable from child value `root` once, depth first:
// f(block, level of its children); `shared` set when a block is reached
// again (a DAG). Blocks precede their parents, so the walk ends.
template <class F>
void for_each_block(std::span<const std::uint32_t> words, int bits, std::uint32_t root, F&& f, bool* shared = nullptr) {
  if (root == OCTARAY_LEAF) return;
  std::vector<bool> seen(words.size());
  std::vector<std::pair<std::uint32_t, int>> todo{{root, 1}};
  while (!todo.empty()) {
    auto [child, level] = todo.back();
    todo.pop_back();
    const ChildBlock block = child_block(words, child, bits);
    if (seen[block.offset]) {
      if (shared) *shared = true;
      continue;
    }
    seen[block.offset] = true;
    f(block, level);
    const std::uint32_t first = block.offset + block.header_words() + block.payload_count(), n = block.inner_count();
    for (std::uint32_t i = 0; i < n; ++i) todo.push_back({bits == 1 ? first + i : words[first + i], level + 1});
  }
}

template <class F>
void for_each_block(const Svo& svo, F&& f, bool* shared = nullptr) {
  for_each_block(svo.words(), svo.bits(), svo.root().child, std::forward<F>(f), shared);
}

}  // namespace

std::uint32_t ChildBlock::payload_count() const { return count_bits(b, mask_words(bits)); }

std::uint32_t ChildBlock::inner_count() const {
  std::uint32_t n = 0;
  for (std::uint32_t w = 0; w < mask_words(bits); ++w) n += bit_count(a[w] & b[w]);
  return n;
}

std::uint32_t ChildBlock::payload_word(std::uint32_t s) const {
  std::uint32_t w = s >> 5, below = (1u << (s & 31u)) - 1u;
  return offset + header_words() + count_bits(b, w) + bit_count(b[w] & below);
}

std::uint32_t ChildBlock::child_word(std::uint32_t s) const {
  std::uint32_t w = s >> 5, below = (1u << (s & 31u)) - 1u, rank = bit_count(a[w] & b[w] & below);
  for (std::uint32_t i = 0; i < w; ++i) rank += bit_count(a[i] & b[i]);
  return offset + header_words() + payload_count() + rank;
}

ChildBlock child_block(std::span<const std::uint32_t> words, std::uint32_t child, int bits) {
  ChildBlock block;
  block.bits = bits;
  if (bits == 1) {
    const std::uint32_t word = words[child], link = word >> 16;
    block.a[0] = word & 0xFFu;
    block.b[0] = (word >> 8) & 0xFFu;
    block.offset = link <= OCTARAY_FAR_LINK ? child - link : words[child + (link - OCTARAY_FAR_LINK)];
    return block;
  }
  block.offset = child;
  const std::uint32_t n = OCTARAY_MASK_WORDS(bits);
  for (std::uint32_t w = 0; w < n; ++w) block.a[w] = words[child + w], block.b[w] = words[child + n + w];
  return block;
}

std::uint32_t far_word_count(std::span<const std::uint32_t> words, const ChildBlock& block) {
  if (block.bits != 1) return 0;
  const std::uint32_t first = block.offset + block.payload_count(), n = block.inner_count();
  std::uint32_t far = 0;
  for (std::uint32_t i = 0; i < n; ++i) far += (words[first + i] >> 16) > OCTARAY_FAR_LINK;
  return far;
}

std::uint32_t block_word_count(std::span<const std::uint32_t> words, const ChildBlock& block) {
  return block.header_words() + block.payload_count() + block.inner_count() + far_word_count(words, block);
}

Node block_child(std::span<const std::uint32_t> words, const ChildBlock& block, std::uint32_t s, Payload interior) {
  if (!block.solid(s)) return {};
  if (!block.stored(s)) return {interior, OCTARAY_LEAF};
  Payload payload = words[block.payload_word(s)];
  if (!block.inner(s)) return {payload, OCTARAY_LEAF};
  std::uint32_t cw = block.child_word(s);
  return {payload, block.bits == 1 ? cw : words[cw]};
}

std::uint64_t stored_node_count(const SvoHeader& header, std::span<const std::uint32_t> words) {
  const int bits = bits_per_axis(header.branching);
  const std::uint32_t mw = mask_words(bits);
  std::uint64_t nodes = 0;
  for_each_block(words, bits, header.root.child, [&](const ChildBlock& block, int) {
    for (std::uint32_t w = 0; w < mw; ++w) nodes += bit_count(block.a[w] | block.b[w]);
  });
  return nodes;
}

void resolved_block(std::span<const std::uint32_t> words, const ChildBlock& block, std::vector<std::uint32_t>& into) {
  into.clear();
  const std::uint32_t first = block.offset + block.header_words(), payloads = block.payload_count();
  const std::uint32_t end = first + payloads + block.inner_count();
  if (block.bits > 1) {
    into.assign(words.begin() + block.offset, words.begin() + end);
    return;
  }
  into.push_back(block.a[0] | block.b[0] << 8);
  into.insert(into.end(), words.begin() + first, words.begin() + first + payloads);
  for (std::uint32_t at = first + payloads; at < end; ++at) {
    into.push_back(words[at] & 0xFFFFu);
    into.push_back(child_block(words, at, 1).offset);
  }
}

std::vector<StoredBlock> stored_blocks(const Svo& svo) {
  std::vector<StoredBlock> out;
  std::span<const std::uint32_t> words = svo.words();
  for_each_block(svo, [&](const ChildBlock& block, int level) {
    StoredBlock b{block, level, {}};
    resolved_block(words, block, b.words);
    out.push_back(std::move(b));
  });
  return out;
}

std::uint64_t expanded_node_count(const Svo& svo) {
  if (svo.root().is_leaf()) return 1;
  if (!svo.shares_blocks()) return svo.node_count();
  std::span<const std::uint32_t> words = svo.words();
  const int bits = svo.bits();
  const std::uint32_t width = 1u << (3 * bits);
  auto add = [](std::uint64_t a, std::uint64_t b) { return a > UINT64_MAX - b ? UINT64_MAX : a + b; };
  // Nodes of each block's subtree, by block offset, memoised: a DAG's
  // blocks are far fewer than its tree form's.
  std::unordered_map<std::uint32_t, std::uint64_t> below;
  auto count = [&](auto&& self, std::uint32_t child) -> std::uint64_t {
    ChildBlock block = child_block(words, child, bits);
    if (auto it = below.find(block.offset); it != below.end()) return it->second;
    std::uint64_t nodes = 0;
    for (std::uint32_t s = 0; s < width; ++s) {
      if (!block.solid(s)) continue;
      nodes = add(nodes, 1);
      if (block.inner(s)) {
        std::uint32_t cw = block.child_word(s);
        nodes = add(nodes, self(self, bits == 1 ? cw : words[cw]));
      }
    }
    below.emplace(block.offset, nodes);
    return nodes;
  };
  return add(1, count(count, svo.root().child));
}

Svo::Svo(SvoHeader header, std::vector<std::uint32_t> words)
    : header_(header), words_(std::move(words)) {}

Node Svo::child(const Node& node, std::uint32_t slot) const {
  assert(!node.is_leaf());
  if (bits() == 1) {  // the hot case (rebranch, payload_at): one mask word
    const std::uint32_t word = words_[node.child], link = word >> 16, bit = 1u << slot;
    const std::uint32_t a = word & 0xFFu, b = (word >> 8) & 0xFFu;
    if (((a | b) & bit) == 0) return {};
    if ((b & bit) == 0) return {header_.interior, OCTARAY_LEAF};
    const std::uint32_t block = link <= OCTARAY_FAR_LINK ? node.child - link : words_[node.child + (link - OCTARAY_FAR_LINK)];
    const Payload payload = words_[block + bit_count(b & (bit - 1u))];
    if ((a & bit) == 0) return {payload, OCTARAY_LEAF};
    return {payload, block + bit_count(b) + bit_count(a & b & (bit - 1u))};
  }
  return block_child(words_, child_block(words_, node.child, bits()), slot, header_.interior);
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
  bool shared = false;
  for_each_block(*this, [](const ChildBlock&, int) {}, &shared);
  return shared;
}

LevelCounts Svo::level_counts() const {
  LevelCounts counts;
  counts.nodes.assign(levels() + 1, 0);
  counts.leaves.assign(levels() + 1, 0);
  counts.blocks.assign(levels() + 1, 0);
  counts.words.assign(levels() + 1, 0);
  counts.nodes[0] = 1;
  if (root().is_leaf()) {
    counts.leaves[0] = root().payload != k_empty;
    return counts;
  }
  // Stored nodes, each counted once: a block shared in DAG mode counts at
  // the first level it is reached from.
  const std::uint32_t mw = mask_words(bits());
  if (bits() == 1) counts.words[0] = words_.size() - root().child;
  for_each_block(
      *this,
      [&](const ChildBlock& block, int level) {
    auto l = static_cast<std::size_t>(level);
    ++counts.blocks[l];
    counts.words[l] += block_word_count(words_, block);
    for (std::uint32_t w = 0; w < mw; ++w) {
      counts.nodes[l] += bit_count(block.a[w] | block.b[w]);
      counts.leaves[l] += bit_count((block.a[w] | block.b[w]) & ~(block.a[w] & block.b[w]));
    }
      },
      &counts.shared);
  return counts;
}

std::uint64_t Svo::solid_voxels() const { return solid_voxels(level_counts()); }

std::uint64_t Svo::solid_voxels(const LevelCounts& counts) const {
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
  if (!counts.shared) {  // every stored leaf once: the per-level counts say it all
    std::uint64_t sum = 0;
    for (int level = 1; level <= levels(); ++level) sum += counts.leaves[static_cast<std::size_t>(level)] * cube(level);
    return sum;
  }
  // A DAG: each block's volume once per level it is reached at.
  const std::uint32_t width = 1u << (3 * b);
  std::unordered_map<std::uint64_t, std::uint64_t> memo;
  auto volume = [&](auto&& self, std::uint32_t child, int level) -> std::uint64_t {
    ChildBlock block = child_block(words_, child, b);
    const std::uint64_t key = std::uint64_t{block.offset} << 5 | static_cast<std::uint64_t>(level);
    if (auto it = memo.find(key); it != memo.end()) return it->second;
    std::uint64_t sum = 0;
    for (std::uint32_t s = 0; s < width; ++s) {
      if (!block.solid(s)) continue;
      if (!block.inner(s)) {
        sum += cube(level);
        continue;
      }
      std::uint32_t cw = block.child_word(s);
      sum += self(self, b == 1 ? cw : words_[cw], level + 1);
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
