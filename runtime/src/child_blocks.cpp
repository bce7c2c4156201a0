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

Node pack_children(std::vector<std::uint32_t>& out, const Node* kids, int bits) {
  const std::uint32_t width = 1u << (3 * bits);
  bool uniform = true;
  for (std::uint32_t s = 0; s < width && uniform; ++s) {
    uniform = kids[s].is_leaf() && kids[s].payload == kids[0].payload;
  }
  if (uniform) return {kids[0].payload, OCTARAY_LEAF};

  const std::uint32_t header = OCTARAY_BLOCK_HEADER_WORDS(bits);
  auto offset = static_cast<std::uint32_t>(out.size());
  out.resize(out.size() + header, 0u);
  Payload solid[512];
  int count = 0;
  for (std::uint32_t s = 0; s < width; ++s) {
    if (kids[s].payload == k_empty) continue;
    out[offset + (s >> 5)] |= 1u << (s & 31u);
    out.push_back(kids[s].payload);
    out.push_back(kids[s].child);
    solid[count++] = kids[s].payload;
  }
  if (bits == 3) {  // 16-bit running counts of set bits before each mask word
    std::uint32_t running = 0;
    for (std::uint32_t w = 0; w < 16; ++w) {
      out[offset + 16 + (w >> 1)] |= running << ((w & 1u) * 16u);
      running += bit_count(out[offset + w]);
    }
  }
  return {average_payloads(solid, count), offset};
}

void fill_children(Node* kids, int bits, int grid, glm::ivec3 node, glm::ivec3 origin, int log2, int child_log2, Node leaf) {
  const int n = 1 << (log2 - child_log2);
  const glm::ivec3 first = (origin - node) >> child_log2;
  for (int z = 0; z < n; ++z) {
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        glm::ivec3 at = origin + (glm::ivec3(x, y, z) << child_log2);
        bool in = at.x < grid && at.y < grid && at.z < grid;
        glm::ivec3 sub = first + glm::ivec3(x, y, z);
        kids[sub.x | sub.y << bits | sub.z << 2 * bits] = in ? leaf : Node{};
      }
    }
  }
}

void relocate(std::span<std::uint32_t> words, std::uint32_t delta, int bits) {
  for (std::uint32_t at = 0; at < words.size();) {
    std::uint32_t end = at + block_word_count(words, at, bits);
    for (std::uint32_t n = at + OCTARAY_BLOCK_HEADER_WORDS(bits); n < end; n += OCTARAY_NODE_WORDS) {
      if (words[n + 1] != OCTARAY_LEAF) words[n + 1] += delta;
    }
    at = end;
  }
}

std::string mebibytes(std::uint64_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return text;
}

Svo make_tree(SvoHeader header, std::vector<std::uint32_t> words, BuildStats* stats) {
  const std::uint64_t nodes = 1 + stored_node_count(words, bits_per_axis(header.branching));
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

std::uint32_t BlockTable::share(std::vector<std::uint32_t>& out, std::uint32_t offset) {
  const auto n = static_cast<std::uint32_t>(out.size()) - offset;
  const std::uint32_t* block = &out[offset];
  const std::uint64_t hash = hash_words(block, n);
  const std::uint32_t k = key(hash);
  if (!slots_.empty()) {
    for (std::size_t i = k & mask(); slots_[i].used(); i = (i + 1) & mask()) {
      const std::uint32_t stored = slots_[i].offset_plus_one - 1;
      if (slots_[i].key == k && stored + std::size_t{n} <= offset && std::equal(block, block + n, &out[stored])) {
        out.resize(offset);
        ++shared_;
        return stored;
      }
    }
  }
  if (2 * (size_ + 1) > slots_.size()) grow();
  place({k, offset + 1});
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
