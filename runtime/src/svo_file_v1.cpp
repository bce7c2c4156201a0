// Format version 1 (layout.h before version 2), little-endian:
//   0  char[8] magic, 8 u32 version 1, 12 u32 branching, 16 u32 depth,
//   20 u32 levels, 24 u32 u32 root payload and child word, 32 u32 node
//   count, 36 u32 word count, 40 f32[6] bounds, 64 u32[] node words,
//   then the u64 FNV-1a 64 of every byte before it.
// A node was two words (payload, child word: OCTARAY_LEAF or the offset of
// its child block); a block was its mask words (1, 2, 16), at 512 also 8
// words of 16-bit prefix counts, then its non-empty children in slot order.
#include "svo_file_v1.hpp"

#include <algorithm>
#include <cstring>
#include <unordered_map>
#include <vector>

#include "bit_count.hpp"
#include "child_blocks.hpp"
#include "octaray/morton.hpp"

namespace octaray {
namespace {

constexpr std::size_t k_header_bytes = 64;
constexpr std::uint32_t k_node_words = 2;

std::uint32_t mask_words(int bits) { return bits == 3 ? 16u : bits == 2 ? 2u : 1u; }
std::uint32_t header_words(int bits) { return bits == 3 ? 24u : mask_words(bits); }
std::string str(std::uint64_t v) { return std::to_string(v); }

template <class T>
T get(std::span<const std::uint8_t> in, std::size_t at) {
  T value;
  std::memcpy(&value, in.data() + at, sizeof(T));
  return value;
}

class Version1 {
 public:
  Version1(std::span<const std::uint32_t> words, int bits) : words_(words), bits_(bits), height_(words.size(), 0) {}

  // Checks every block front to back (children before parents, each child
  // offset a block's start) and records each block's height.
  Status check() {
    const std::uint32_t header = header_words(bits_);
    std::size_t at = 0;
    while (at < words_.size()) {
      const std::string where = "block at word " + str(at);
      if (words_.size() - at < header) return Error{where + " is cut off (header)"};
      std::uint32_t children = 0;
      for (std::uint32_t w = 0; w < mask_words(bits_); ++w) {
        if (bits_ == 3 && ((words_[at + 16 + (w >> 1)] >> ((w & 1u) * 16u)) & 0xFFFFu) != children) {
          return Error{where + ": prefix count " + str(w) + " does not match its mask"};
        }
        children += bit_count(words_[at + w]);
      }
      if (bits_ == 1 && (words_[at] & ~0xFFu) != 0) return Error{where + ": mask has bits beyond 8 children"};
      if (children == 0) return Error{where + ": empty mask"};
      const std::size_t end = at + header + std::size_t{children} * k_node_words;
      if (end > words_.size()) return Error{where + ": " + str(children) + " children run past the end"};
      std::uint8_t height = 1;
      for (std::size_t n = at + header; n < end; n += k_node_words) {
        if (words_[n] == k_empty) return Error{where + ": stored child with empty payload at word " + str(n)};
        const std::uint32_t child = words_[n + 1];
        if (child == OCTARAY_LEAF) continue;
        if (child >= at) return Error{where + ": child offset " + str(child) + " is not before its parent"};
        if (height_[child] == 0) return Error{where + ": child offset " + str(child) + " is not a block"};
        height = std::max<std::uint8_t>(height, static_cast<std::uint8_t>(height_[child] + 1));
        if (height > OCTARAY_MAX_LEVELS) return Error{where + ": deeper than " + str(OCTARAY_MAX_LEVELS) + " levels"};
      }
      height_[at] = height;
      at = end;
    }
    return {};
  }
  bool is_block(std::uint32_t at) const { return at < height_.size() && height_[at] != 0; }
  int height(std::uint32_t at) const { return height_[at]; }

  // The node below block `block` in the current format, children first;
  // each block once (a DAG stays one).
  PackedNode convert(std::uint32_t block, const BlockFormat& format, std::vector<std::uint32_t>& out) {
    if (auto it = done_.find(block); it != done_.end()) return it->second;
    // Children in Morton order of their cubes, as the builder walks them,
    // so the blocks come out in its order.
    const std::uint32_t width = 1u << (3 * bits_);
    std::vector<PackedNode> kids(width);
    for (std::uint32_t i = 0; i < width; ++i) {
      const glm::uvec3 c = morton_decode(i);
      const std::uint32_t s = c.x | c.y << bits_ | c.z << 2 * bits_, w = s >> 5;
      if (((words_[block + w] >> (s & 31u)) & 1u) == 0) continue;
      std::uint32_t rank = bit_count(words_[block + w] & ((1u << (s & 31u)) - 1u));
      for (std::uint32_t k = 0; k < w; ++k) rank += bit_count(words_[block + k]);
      const std::uint32_t n = block + header_words(bits_) + rank * k_node_words;
      const Payload payload = words_[n];
      const std::uint32_t child = words_[n + 1];
      kids[s] = child == OCTARAY_LEAF ? PackedNode{payload, OCTARAY_LEAF, 0} : convert(child, format, out);
      kids[s].payload = payload;
    }
    PackedNode node = pack_children(out, kids.data(), format);
    done_.emplace(block, node);
    return node;
  }

 private:
  std::span<const std::uint32_t> words_;
  int bits_;
  std::vector<std::uint8_t> height_;  // of the block starting at each word; 0: none starts there
  std::unordered_map<std::uint32_t, PackedNode> done_;
};

// The most common payload of the hidden (normal-less) leaves; ties to the
// smaller value, so the conversion is deterministic. k_empty: none.
Payload most_common_hidden(std::span<const std::uint32_t> words, int bits) {
  std::unordered_map<Payload, std::uint64_t> seen;
  for (std::size_t at = 0; at < words.size();) {
    std::uint32_t children = 0;
    for (std::uint32_t w = 0; w < mask_words(bits); ++w) children += bit_count(words[at + w]);
    const std::size_t end = at + header_words(bits) + std::size_t{children} * k_node_words;
    for (std::size_t n = at + header_words(bits); n < end; n += k_node_words) {
      if (words[n + 1] == OCTARAY_LEAF && !payload_has_normal(words[n])) ++seen[words[n]];
    }
    at = end;
  }
  Payload best = k_empty;
  std::uint64_t most = 0;
  for (const auto& [payload, count] : seen) {
    if (count > most || (count == most && payload < best)) best = payload, most = count;
  }
  return best;
}

}  // namespace

Result<Svo> read_version1(std::span<const std::uint8_t> in, const std::string& what) {
  auto fault = [&](const std::string& message) { return Error{what + ": format version 1: " + message}; };
  if (in.size() < k_header_bytes + 8) return fault("too short (" + str(in.size()) + " bytes)");
  const auto word_count = get<std::uint32_t>(in, 36);
  const std::uint64_t expected = k_header_bytes + std::uint64_t{word_count} * 4 + 8;
  if (in.size() != expected) {
    return fault("size " + str(in.size()) + " bytes does not match the " + str(word_count) + " node words the header declares (" +
                 str(expected) + " bytes)");
  }
  const std::size_t body = in.size() - 8;
  if (fnv1a(in.data(), body) != get<std::uint64_t>(in, body)) return fault("checksum mismatch (file is corrupt)");
  SvoHeader h;
  const std::uint32_t branching = get<std::uint32_t>(in, 12);
  auto b = branching_from_int(static_cast<long>(branching));
  if (!b) return fault(b.error().message);
  h.branching = *b;
  h.depth = get<std::uint32_t>(in, 16);
  h.levels = get<std::uint32_t>(in, 20);
  const Node root{get<std::uint32_t>(in, 24), get<std::uint32_t>(in, 28)};
  const std::uint32_t node_count = get<std::uint32_t>(in, 32);
  for (int a = 0; a < 3; ++a) h.bounds_min[a] = get<float>(in, 40 + 4 * a), h.bounds_max[a] = get<float>(in, 52 + 4 * a);
  if (h.depth < 1 || h.depth > OCTARAY_MAX_DEPTH) return fault("depth " + str(h.depth) + " is outside 1.." + str(OCTARAY_MAX_DEPTH));
  if (static_cast<int>(h.levels) != levels_for(static_cast<int>(h.depth), h.branching)) {
    return fault("levels " + str(h.levels) + " do not match depth " + str(h.depth));
  }
  std::vector<std::uint32_t> v1(word_count);
  if (word_count > 0) std::memcpy(v1.data(), in.data() + k_header_bytes, std::size_t{word_count} * 4);
  const int bits = bits_per_axis(h.branching);
  Version1 reader(v1, bits);
  if (Status s = reader.check(); !s) return fault(s.error().message);
  std::uint64_t stored = 0;
  for (std::size_t at = 0; at < v1.size();) {
    std::uint32_t children = 0;
    for (std::uint32_t w = 0; w < mask_words(bits); ++w) children += bit_count(v1[at + w]);
    stored += children;
    at += header_words(bits) + std::size_t{children} * k_node_words;
  }
  if (node_count != stored + 1) return fault("node count " + str(node_count) + " does not match the " + str(stored + 1) + " nodes stored");
  std::vector<std::uint32_t> words;
  PackedNode top{root.payload, OCTARAY_LEAF, 0};
  if (root.child == OCTARAY_LEAF) {
    if (!v1.empty()) return fault("root is a leaf but the node buffer is not empty");
  } else {
    if (!reader.is_block(root.child)) return fault("root child offset " + str(root.child) + " is not a block");
    if (reader.height(root.child) > static_cast<int>(h.levels)) {
      return fault("tree is " + str(reader.height(root.child)) + " levels deep but the header says " + str(h.levels));
    }
    h.interior = most_common_hidden(v1, bits);
    words.reserve(v1.size() / 2);
    top = reader.convert(root.child, {bits, h.interior}, words);
    top.payload = root.payload;
  }
  finish_root(h, words, top);
  return make_tree(h, std::move(words), nullptr);
}

}  // namespace octaray
