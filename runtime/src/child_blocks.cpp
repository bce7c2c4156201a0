#include "child_blocks.hpp"

#include <algorithm>
#include <cstdio>

#include <sys/resource.h>

#include "bit_count.hpp"

namespace octaray {
namespace {

std::uint64_t hash_words(const std::uint32_t* w, std::uint32_t n) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::uint32_t i = 0; i < n; ++i) h = (h ^ w[i]) * 0x100000001b3ull;
  return h;
}

}  // namespace

PackedNode pack_children(std::vector<std::uint32_t>& out, const PackedNode* kids, const BlockFormat& format) {
  const int bits = format.bits;
  const std::uint32_t width = 1u << (3 * bits);
  bool uniform = true;
  for (std::uint32_t s = 0; s < width && uniform; ++s) {
    uniform = kids[s].is_leaf() && kids[s].payload == kids[0].payload;
  }
  if (uniform) return {kids[0].payload, OCTARAY_LEAF, 0};

  // The masks: a for hidden and inner children, b for those with a payload word.
  std::uint32_t a[16] = {}, b[16] = {};
  Payload solid[512];
  int count = 0;
  std::uint32_t payloads = 0, inners = 0;
  for (std::uint32_t s = 0; s < width; ++s) {
    const PackedNode& kid = kids[s];
    if (kid.payload == k_empty) continue;
    solid[count++] = kid.payload;
    const std::uint32_t bit = 1u << (s & 31u);
    if (!kid.is_leaf()) {
      a[s >> 5] |= bit, b[s >> 5] |= bit, ++payloads, ++inners;
    } else if (format.interior != k_empty && kid.payload == format.interior) {
      a[s >> 5] |= bit;
    } else {
      b[s >> 5] |= bit, ++payloads;
    }
  }
  const auto offset = static_cast<std::uint32_t>(out.size());
  if (bits > 1) {
    const std::uint32_t n = OCTARAY_MASK_WORDS(bits);
    out.insert(out.end(), a, a + n);
    out.insert(out.end(), b, b + n);
    if (bits == 3) {  // 16-bit running counts: of b bits, then of a & b bits after all b bits
      std::uint32_t running_b = 0, running_inner = payloads;
      std::uint32_t counts_b[8] = {}, counts_inner[8] = {};
      for (std::uint32_t w = 0; w < 16; ++w) {
        counts_b[w >> 1] |= running_b << ((w & 1u) * 16u);
        counts_inner[w >> 1] |= running_inner << ((w & 1u) * 16u);
        running_b += bit_count(b[w]);
        running_inner += bit_count(a[w] & b[w]);
      }
      out.insert(out.end(), counts_b, counts_b + 8);
      out.insert(out.end(), counts_inner, counts_inner + 8);
    }
  }
  for (std::uint32_t s = 0; s < width; ++s) {
    if ((b[s >> 5] >> (s & 31u)) & 1u) out.push_back(kids[s].payload);
  }
  if (bits > 1) {
    for (std::uint32_t s = 0; s < width; ++s) {
      if (!kids[s].is_leaf()) out.push_back(kids[s].block);
    }
  } else {  // child words: masks and a link back, or a link to a far word
    const auto first = static_cast<std::uint32_t>(out.size());
    std::uint32_t r = 0, far = 0;
    for (std::uint32_t s = 0; s < width; ++s) {
      const PackedNode& kid = kids[s];
      if (kid.is_leaf()) continue;
      const std::uint32_t at = first + r, back = at - kid.block;
      std::uint32_t link = back;
      if (back > OCTARAY_FAR_LINK) link = OCTARAY_FAR_LINK + (inners - r) + far++;
      out.push_back(kid.masks | link << 16);
      ++r;
    }
    // Far words in the order their links were handed out.
    r = 0;
    for (std::uint32_t s = 0; s < width; ++s) {
      const PackedNode& kid = kids[s];
      if (kid.is_leaf()) continue;
      if ((out[first + r] >> 16) > OCTARAY_FAR_LINK) out.push_back(kid.block);
      ++r;
    }
  }
  return {average_payloads(solid, count), offset, bits == 1 ? a[0] | b[0] << 8 : 0u};
}

void fill_children(PackedNode* kids, int bits, int grid, glm::ivec3 node, glm::ivec3 origin, int log2, int child_log2,
                   PackedNode leaf) {
  const int n = 1 << (log2 - child_log2);
  const glm::ivec3 first = (origin - node) >> child_log2;
  for (int z = 0; z < n; ++z) {
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        glm::ivec3 at = origin + (glm::ivec3(x, y, z) << child_log2);
        bool in = at.x < grid && at.y < grid && at.z < grid;
        glm::ivec3 sub = first + glm::ivec3(x, y, z);
        kids[sub.x | sub.y << bits | sub.z << 2 * bits] = in ? leaf : PackedNode{};
      }
    }
  }
}

namespace {

// The block below a packed node, read as the traversal reads it.
ChildBlock block_of(std::span<const std::uint32_t> words, const PackedNode& node, int bits) {
  ChildBlock block;
  block.bits = bits;
  block.offset = node.block;
  if (bits == 1) {
    block.a[0] = node.masks & 0xFFu, block.b[0] = node.masks >> 8;
  } else {
    const std::uint32_t n = OCTARAY_MASK_WORDS(bits);
    for (std::uint32_t w = 0; w < n; ++w) block.a[w] = words[node.block + w], block.b[w] = words[node.block + n + w];
  }
  return block;
}

}  // namespace

void unpack_children(std::span<const std::uint32_t> words, const PackedNode& node, const BlockFormat& format, PackedNode* kids) {
  const ChildBlock block = block_of(words, node, format.bits);
  const std::uint32_t width = 1u << (3 * format.bits);
  for (std::uint32_t s = 0; s < width; ++s) {
    const Node child = block_child(words, block, s, format.interior);
    kids[s] = {child.payload, OCTARAY_LEAF, 0};
    if (child.is_leaf()) continue;
    const ChildBlock below = child_block(words, child.child, format.bits);
    kids[s].block = below.offset;
    if (format.bits == 1) kids[s].masks = below.a[0] | below.b[0] << 8;
  }
}

void relocate(std::span<std::uint32_t> words, const PackedNode& root, std::uint32_t delta, int bits) {
  if (root.is_leaf()) return;
  const std::uint32_t width = 1u << (3 * bits);
  std::vector<PackedNode> todo{root};
  while (!todo.empty()) {
    const ChildBlock block = block_of(words, todo.back(), bits);
    todo.pop_back();
    for (std::uint32_t s = 0; s < width; ++s) {
      if (!block.inner(s)) continue;
      const std::uint32_t cw = block.child_word(s);
      std::uint32_t at = cw;  // the word holding the child's offset, if any
      PackedNode child{words[block.payload_word(s)], 0, 0};
      if (bits == 1) {
        const std::uint32_t link = words[cw] >> 16;
        child.masks = words[cw] & 0xFFFFu;
        at = link <= OCTARAY_FAR_LINK ? OCTARAY_LEAF : cw + (link - OCTARAY_FAR_LINK);
        child.block = link <= OCTARAY_FAR_LINK ? cw - link : words[at];
      } else {
        child.block = words[cw];
      }
      todo.push_back(child);  // its offset as it is in `words`, before the move
      if (at != OCTARAY_LEAF) words[at] += delta;
    }
  }
}

void finish_root(SvoHeader& header, std::vector<std::uint32_t>& words, const PackedNode& root) {
  header.root.payload = root.payload;
  if (root.is_leaf() || bits_per_axis(header.branching) > 1) {
    header.root.child = root.block;
    return;
  }
  const auto at = static_cast<std::uint32_t>(words.size());
  const std::uint32_t back = at - root.block;
  if (back <= OCTARAY_FAR_LINK) {
    words.push_back(root.masks | back << 16);
  } else {
    words.push_back(root.masks | (OCTARAY_FAR_LINK + 1u) << 16);
    words.push_back(root.block);
  }
  header.root.child = at;
}

std::string mebibytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return text;
}

Svo make_tree(SvoHeader header, std::vector<std::uint32_t> words, BuildStats* stats) {
  const std::uint64_t nodes = 1 + stored_node_count(header, words);
  header.node_count = static_cast<std::uint32_t>(nodes);
  Svo svo(header, std::move(words));
  if (stats) {
    LevelCounts counts = svo.level_counts();
    stats->nodes = nodes;
    stats->bytes = svo.byte_size();
    stats->nodes_per_level = counts.nodes;
    stats->leaves_per_level = counts.leaves;
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    stats->peak_rss_bytes = static_cast<std::uint64_t>(usage.ru_maxrss) * 1024ull;
  }
  return svo;
}

std::uint32_t BlockTable::share(std::vector<std::uint32_t>& out, const PackedNode& node, int bits) {
  const std::uint32_t offset = node.block, masks = bits == 1 ? node.masks : 0u;
  resolved_block(out, block_of(out, node, bits), content_);
  const std::uint64_t hash = hash_words(content_.data(), static_cast<std::uint32_t>(content_.size()));
  const std::uint32_t k = key(hash);
  if (!slots_.empty()) {
    for (std::size_t i = k & mask(); slots_[i].used(); i = (i + 1) & mask()) {
      if (slots_[i].key != k || slots_[i].masks != masks) continue;
      resolved_block(out, block_of(out, {0, slots_[i].offset_plus_one - 1, masks}, bits), stored_content_);
      if (stored_content_ == content_) {
        out.resize(offset);
        ++shared_;
        return slots_[i].offset_plus_one - 1;
      }
    }
  }
  if (2 * (size_ + 1) > slots_.size()) grow();
  place({k, masks, offset + 1});
  ++size_;
  return offset;
}

void BlockTable::place(Slot slot) {
  std::size_t i = slot.key & mask();
  while (slots_[i].used()) i = (i + 1) & mask();
  slots_[i] = slot;
}

void BlockTable::grow() {
  std::vector<Slot> old(std::max<std::size_t>(1024, 2 * slots_.size()));
  old.swap(slots_);
  for (const Slot& s : old) {
    if (s.used()) place(s);
  }
}

}  // namespace octaray
