// .svo files and the validator. Layout (little-endian):
//   0  char[8]  magic "OCTASVO\0"
//   8  u32      format version (OCTARAY_FORMAT_VERSION)
//   12 u32      branching (8, 64, 512)
//   16 u32      depth (2^depth voxels per axis)
//   20 u32      levels below the root
//   24 u32 u32  root payload, root child word
//   32 u32      node count (root included)
//   36 u32      word count of the node buffer
//   40 f32[6]   world bounds min xyz, max xyz
//   64 u32      interior payload (of hidden children; 0: none)
//   68 u32      0 (reserved)
//   72 u32[]    node buffer
//   .. u64      XXH3 64 of every byte before it
#include "octaray/svo_file.hpp"

#include "bit_count.hpp"
#include "huge_pages.hpp"
#include "octaray/atomic_file.hpp"
#include "svo_file_v1.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <cerrno>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#define XXH_INLINE_ALL
#include <xxhash.h>

namespace octaray {
namespace {

static_assert(std::endian::native == std::endian::little, "octaray files are little-endian");

constexpr char k_magic[8] = {'O', 'C', 'T', 'A', 'S', 'V', 'O', '\0'};
constexpr std::size_t k_header_bytes = 72;
constexpr std::size_t k_checksum_bytes = 8;

// XXH3 (64-bit) of the bytes given so far, fed in pieces: the checksum
// of a version 2 file (xxhash.h inlined: no library to link).
class Checksum {
 public:
  Checksum() { XXH3_64bits_reset(&state_); }
  void add(const std::uint8_t* data, std::size_t n) { XXH3_64bits_update(&state_, data, n); }
  std::uint64_t value() const { return XXH3_64bits_digest(&state_); }

 private:
  XXH3_state_t state_;
};

template <class T>
void put(std::vector<std::uint8_t>& out, std::size_t at, T value) {
  std::memcpy(out.data() + at, &value, sizeof(T));
}

template <class T>
T get(std::span<const std::uint8_t> in, std::size_t at) {
  T value;
  std::memcpy(&value, in.data() + at, sizeof(T));
  return value;
}

Error fault(const std::string& what, const std::string& message) { return Error{what + ": " + message}; }

std::string str(std::uint64_t v) { return std::to_string(v); }

// The tree walk of validate_svo(): each child value (a branching-8 child
// word, or a wider block's offset) is checked once, with the height of the
// tree below it; blocks must end before what links to them, so every path
// runs backwards through the buffer and ends.
class Checker {
 public:
  Checker(const SvoHeader& h, std::span<const std::uint32_t> words)
      : h_(h), words_(words), bits_(bits_per_axis(h.branching)), height_(words.size(), 0), claimed_(words.size()) {}

  // The height of the tree below child value `c` (1: its children are all
  // leaves); `limit`: the block must end at or before this word.
  Result<int> check(std::uint32_t c, std::uint32_t limit, int level) {
    if (level > static_cast<int>(h_.levels)) {
      return Error{"tree is deeper than the " + str(h_.levels) + " levels the header says"};
    }
    if (c >= words_.size()) return Error{"child value " + str(c) + " lies past the node buffer"};
    if (height_[c] != 0) {
      if (level + height_[c] - 1 > static_cast<int>(h_.levels)) {
        return Error{"tree is deeper than the " + str(h_.levels) + " levels the header says"};
      }
      return static_cast<int>(height_[c]);
    }
    ChildBlock block;
    block.bits = bits_;
    // Named only when a check fails (most blocks pass every one).
    struct Where {
      int bits;
      std::uint32_t c;
      operator std::string() const { return bits == 1 ? "child word " + str(c) : "block at word " + str(c); }
      std::string operator+(const std::string& rest) const { return std::string(*this) + rest; }
    } const where{bits_, c};
    if (bits_ == 1) {
      const std::uint32_t word = words_[c], link = word >> 16;
      block.a[0] = word & 0xFFu, block.b[0] = (word >> 8) & 0xFFu;
      if (link == 0) return Error{where + ": link 0"};
      if (link <= OCTARAY_FAR_LINK) {
        block.offset = c - link;
        if (link > c) return Error{where + ": links before the buffer"};
      } else {
        const std::uint64_t far = std::uint64_t{c} + (link - OCTARAY_FAR_LINK);
        if (far >= words_.size()) return Error{where + ": far word past the end"};
        block.offset = words_[far];
      }
      limit = std::min(limit, c);
    } else {
      block.offset = c;
      const std::uint32_t n = OCTARAY_MASK_WORDS(bits_);
      if (std::uint64_t{c} + block.header_words() > limit) return Error{where + " is cut off (header)"};
      for (std::uint32_t w = 0; w < n; ++w) block.a[w] = words_[c + w], block.b[w] = words_[c + n + w];
      if (bits_ == 3) {
        std::uint32_t running_b = 0, running_inner = block.payload_count();
        for (std::uint32_t w = 0; w < 16; ++w) {
          const std::uint32_t shift = (w & 1u) * 16u;
          if (((words_[c + 32 + (w >> 1)] >> shift) & 0xFFFFu) != running_b ||
              ((words_[c + 40 + (w >> 1)] >> shift) & 0xFFFFu) != running_inner) {
            return Error{where + ": prefix count " + str(w) + " does not match its masks"};
          }
          running_b += bit_count(block.b[w]);
          running_inner += bit_count(block.a[w] & block.b[w]);
        }
      }
    }
    const std::uint32_t payloads = block.payload_count(), inners = block.inner_count();
    std::uint32_t solid = 0, hidden = 0;
    for (std::uint32_t w = 0; w < (bits_ == 1 ? 1u : OCTARAY_MASK_WORDS(bits_)); ++w) {
      solid += bit_count(block.a[w] | block.b[w]);
      hidden += bit_count(block.a[w] & ~block.b[w]);
    }
    if (solid == 0) return Error{where + ": no children"};
    if (hidden > 0 && h_.interior == k_empty) return Error{where + ": hidden children but no interior payload"};
    const std::uint64_t body = std::uint64_t{block.offset} + block.header_words() + payloads + inners;
    if (body > limit) return Error{where + ": its block runs past what links to it"};
    std::uint32_t far = 0;
    if (bits_ == 1) {
      for (std::uint32_t i = 0; i < inners; ++i) {
        const std::uint32_t link = words_[block.offset + payloads + i] >> 16;
        if (link <= OCTARAY_FAR_LINK) continue;
        if (link - OCTARAY_FAR_LINK != inners - i + far) return Error{where + ": far links out of order"};
        ++far;
      }
    }
    const std::uint64_t end = body + far;
    if (end > limit) return Error{where + ": its block runs past what links to it"};
    for (std::uint64_t at = std::uint64_t{block.offset} + block.header_words(); at < block.offset + block.header_words() + payloads; ++at) {
      if (words_[at] == k_empty) return Error{where + ": stored child with empty payload at word " + str(at)};
    }
    if (!claimed_[block.offset]) {
      nodes_ += solid;
      for (std::uint64_t at = block.offset; at < end; ++at) {
        if (claimed_[at]) return Error{where + ": its block overlaps another at word " + str(at)};
        claimed_[at] = true;
      }
      claimed_words_ += end - block.offset;
    }
    int height = 1;
    const std::uint32_t first = block.offset + block.header_words() + payloads;
    for (std::uint32_t i = 0; i < inners; ++i) {
      const std::uint32_t child = bits_ == 1 ? first + i : words_[first + i];
      if (bits_ > 1 && child >= block.offset) return Error{where + ": child offset " + str(child) + " is not before its parent"};
      auto below = check(child, bits_ == 1 ? child : block.offset, level + 1);
      if (!below) return below.error();
      height = std::max(height, *below + 1);
    }
    if (level + height - 1 > static_cast<int>(h_.levels)) {
      return Error{"tree is deeper than the " + str(h_.levels) + " levels the header says"};
    }
    height_[c] = static_cast<std::uint8_t>(height);
    return height;
  }

  std::uint64_t claimed_words() const { return claimed_words_; }
  // Nodes of the distinct blocks checked (stored_node_count()).
  std::uint64_t nodes() const { return nodes_; }

 private:
  const SvoHeader& h_;
  std::span<const std::uint32_t> words_;
  int bits_;
  std::vector<std::uint8_t> height_;
  std::vector<bool> claimed_;
  std::uint64_t claimed_words_ = 0, nodes_ = 0;
};

}  // namespace

Status validate_svo(const SvoHeader& h, std::span<const std::uint32_t> words) {
  auto b = branching_from_int(static_cast<long>(h.branching));
  if (!b) return b.error();
  if (h.depth < 1 || h.depth > OCTARAY_MAX_DEPTH) {
    return Error{"depth " + str(h.depth) + " is outside 1.." + str(OCTARAY_MAX_DEPTH)};
  }
  int bits = bits_per_axis(h.branching);
  if (static_cast<int>(h.levels) != levels_for(static_cast<int>(h.depth), h.branching)) {
    return Error{"levels " + str(h.levels) + " do not match depth " + str(h.depth) + " at branching " +
                 str(static_cast<std::uint32_t>(h.branching))};
  }
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(h.bounds_min[a]) || !std::isfinite(h.bounds_max[a]) || !(h.bounds_min[a] < h.bounds_max[a])) {
      return Error{"bounds are not a finite box with min < max"};
    }
    // A box a renderer can invert in floats: not past 1e12 world units, and
    // a voxel at least 1e-9 wide (else its transform is singular).
    double lo = h.bounds_min[a], hi = h.bounds_max[a];
    if (std::abs(lo) > 1e12 || std::abs(hi) > 1e12) return Error{"bounds reach past 1e12 world units"};
    if ((hi - lo) / std::ldexp(1.0, static_cast<int>(h.depth)) < 1e-9) {
      return Error{"bounds give voxels narrower than 1e-9 world units"};
    }
  }
  if (words.size() >= 0xFFFFFFF0u) return Error{"node buffer too large"};
  if (h.root.is_leaf()) {
    if (!words.empty()) return Error{"root is a leaf but the node buffer is not empty"};
    if (h.node_count != 1) return Error{"node count " + str(h.node_count) + " does not match the 1 node stored"};
    return {};
  }
  if (h.root.payload == k_empty) return Error{"root has children but an empty payload"};
  // At branching 8 the root's child word (and its far word) ends the buffer.
  std::uint64_t root_words = 0;
  if (bits == 1) {
    root_words = h.root.child < words.size() ? words.size() - h.root.child : 0;
    if (root_words == 0 || root_words > 2 || (root_words == 2) != ((words[h.root.child] >> 16) > OCTARAY_FAR_LINK)) {
      return Error{"root child word " + str(h.root.child) + " is not the last word (with its far word)"};
    }
  }
  Checker checker(h, words);
  auto height = checker.check(h.root.child, static_cast<std::uint32_t>(words.size()), 1);
  if (!height) return height.error();
  // Every word is a block's, or the root's child word and its far word.
  if (checker.claimed_words() + root_words != words.size()) {
    return Error{str(words.size() - checker.claimed_words() - root_words) + " node words belong to no block"};
  }
  const std::uint64_t stored = checker.nodes();
  if (h.node_count != stored + 1) {
    return Error{"node count " + str(h.node_count) + " does not match the " + str(stored + 1) + " nodes stored"};
  }
  // A 64- or 512-wide root may be larger than the grid (a partial top
  // level); the builder leaves its children outside the grid empty. Below
  // the root every node is either inside the grid or outside it whole.
  const int child_log2 = (static_cast<int>(h.levels) - 1) * bits;
  const std::uint32_t side = 1u << bits, grid = 1u << h.depth;
  const ChildBlock root = child_block(words, h.root.child, bits);
  for (std::uint32_t slot = 0; slot < side * side * side; ++slot) {
    if (!root.solid(slot)) continue;
    std::uint32_t x = slot % side, y = (slot / side) % side, z = slot / (side * side);
    if ((std::max({x, y, z}) << child_log2) >= grid) {
      return Error{"root child " + str(slot) + " lies outside the " + str(grid) + "^3 grid"};
    }
  }
  return {};
}

namespace {

// The header bytes of a tree's file.
std::vector<std::uint8_t> header_bytes(const Svo& svo) {
  const SvoHeader& h = svo.header();
  std::vector<std::uint8_t> out(k_header_bytes, 0);
  std::memcpy(out.data(), k_magic, sizeof(k_magic));
  put(out, 8, OCTARAY_FORMAT_VERSION);
  put(out, 12, static_cast<std::uint32_t>(h.branching));
  put(out, 16, h.depth);
  put(out, 20, h.levels);
  put(out, 24, h.root.payload);
  put(out, 28, h.root.child);
  put(out, 32, h.node_count);
  put(out, 36, static_cast<std::uint32_t>(svo.words().size()));
  for (int a = 0; a < 3; ++a) put(out, 40 + 4 * a, h.bounds_min[a]), put(out, 52 + 4 * a, h.bounds_max[a]);
  put(out, 64, h.interior);
  return out;
}

}  // namespace

std::vector<std::uint8_t> serialize_svo(const Svo& svo) {
  std::span<const std::uint32_t> words = svo.words();
  std::vector<std::uint8_t> out = header_bytes(svo);
  out.resize(k_header_bytes + words.size() * 4 + k_checksum_bytes);
  if (!words.empty()) std::memcpy(out.data() + k_header_bytes, words.data(), words.size() * 4);
  std::size_t body = out.size() - k_checksum_bytes;
  Checksum sum;
  sum.add(out.data(), body);
  put(out, body, sum.value());
  return out;
}

namespace {

// What the header bytes say, checked against the file's size; a version 1
// file is only recognised (read_version1() reads it whole).
struct Head {
  SvoHeader header;
  std::uint32_t word_count = 0;
  bool version1 = false;
};

Result<Head> read_head(std::span<const std::uint8_t> in, std::uint64_t file_size, const std::string& what) {
  auto too_short = [&] { return fault(what, "too short for an .svo file (" + str(file_size) + " bytes)"); };
  if (in.size() < 12) return too_short();
  if (std::memcmp(in.data(), k_magic, sizeof(k_magic)) != 0) return fault(what, "not an .svo file (bad magic)");
  auto version = get<std::uint32_t>(in, 8);
  if (version == 1) {
    Head head;
    head.version1 = true;
    return head;
  }
  if (file_size < k_header_bytes + k_checksum_bytes) return too_short();
  if (version != OCTARAY_FORMAT_VERSION) {
    return fault(what, "format version " + str(version) + " is not supported (expected " +
                           str(OCTARAY_FORMAT_VERSION) + ")");
  }
  if (get<std::uint32_t>(in, 68) != 0) return fault(what, "reserved header word is not 0");
  Head head;
  head.word_count = get<std::uint32_t>(in, 36);
  std::uint64_t expected = k_header_bytes + std::uint64_t{head.word_count} * 4 + k_checksum_bytes;
  if (file_size != expected) {
    return fault(what, "size " + str(file_size) + " bytes does not match the " + str(head.word_count) +
                           " node words the header declares (" + str(expected) + " bytes)");
  }
  SvoHeader& h = head.header;
  h.branching = static_cast<Branching>(get<std::uint32_t>(in, 12));
  h.depth = get<std::uint32_t>(in, 16);
  h.levels = get<std::uint32_t>(in, 20);
  h.root = {get<std::uint32_t>(in, 24), get<std::uint32_t>(in, 28)};
  h.node_count = get<std::uint32_t>(in, 32);
  for (int a = 0; a < 3; ++a) h.bounds_min[a] = get<float>(in, 40 + 4 * a), h.bounds_max[a] = get<float>(in, 52 + 4 * a);
  h.interior = get<std::uint32_t>(in, 64);
  return head;
}

Result<Svo> finish(const SvoHeader& h, std::vector<std::uint32_t> words, const std::string& what) {
  if (Status s = validate_svo(h, words); !s) return fault(what, s.error().message);
  return Svo(h, std::move(words));
}

// A version 1 file's tree, converted and validated as any other.
Result<Svo> converted(std::span<const std::uint8_t> in, const std::string& what) {
  auto svo = read_version1(in, what);
  if (!svo) return svo.error();
  if (Status s = validate_svo(svo->header(), svo->words()); !s) return fault(what, "converted from version 1: " + s.error().message);
  return svo;
}

}  // namespace

Result<Svo> deserialize_svo(std::span<const std::uint8_t> in, const std::string& what) {
  auto head = read_head(in, in.size(), what);
  if (!head) return head.error();
  if (head->version1) return converted(in, what);
  std::size_t body = in.size() - k_checksum_bytes;
  Checksum sum;
  sum.add(in.data(), body);
  if (sum.value() != get<std::uint64_t>(in, body)) return fault(what, "checksum mismatch (file is corrupt)");
  std::vector<std::uint32_t> words(head->word_count);
  if (!words.empty()) std::memcpy(words.data(), in.data() + k_header_bytes, words.size() * 4);
  return finish(head->header, std::move(words), what);
}

Status save_svo(const Svo& svo, const std::filesystem::path& path, const std::atomic<bool>* cancel) {
  // Only what load_svo() takes back (an empty Svo{} has depth 0).
  if (Status s = validate_svo(svo.header(), svo.words()); !s) return Error{path.string() + ": not saved: " + s.error().message};
  // Streamed: each piece of the node words is summed while in cache and
  // written from the tree itself (no copy of the file in memory).
  auto file = AtomicFileWriter::open(path, cancel);
  if (!file) return file.error();
  auto text = [](const std::uint8_t* p, std::size_t n) { return std::string_view(reinterpret_cast<const char*>(p), n); };
  std::vector<std::uint8_t> head = header_bytes(svo);
  Checksum sum;
  sum.add(head.data(), head.size());
  if (Status s = file->write(text(head.data(), head.size())); !s) return s;
  const auto* words = reinterpret_cast<const std::uint8_t*>(svo.words().data());
  const std::size_t bytes = svo.words().size() * 4;
  constexpr std::size_t k_piece = std::size_t{1} << 20;
  for (std::size_t at = 0; at < bytes; at += k_piece) {
    std::size_t n = std::min(k_piece, bytes - at);
    sum.add(words + at, n);
    if (Status s = file->write(text(words + at, n)); !s) return s;
  }
  const std::uint64_t total = sum.value();
  if (Status s = file->write(text(reinterpret_cast<const std::uint8_t*>(&total), sizeof total)); !s) return s;
  return file->commit();
}

Result<std::uint32_t> svo_file_version(const std::filesystem::path& path) {
  std::vector<std::uint8_t> head(12);
  int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Error{path.string() + ": cannot open (missing or unreadable)"};
  ssize_t got = ::read(fd, head.data(), head.size());
  ::close(fd);
  if (got != static_cast<ssize_t>(head.size()) || std::memcmp(head.data(), k_magic, sizeof(k_magic)) != 0) {
    return Error{path.string() + ": not an .svo file"};
  }
  return get<std::uint32_t>(head, 8);
}

// Reads the node words straight into the tree's buffer (no copy of the file
// in memory), checksumming the bytes as deserialize_svo() does.
Result<Svo> load_svo(const std::filesystem::path& path) {
  if (Status s = check_regular_file(path); !s) return s.error();
  const std::string what = path.string();
  // Opened without blocking and checked again: a file swapped for a pipe
  // after the check above is refused, not waited on.
  int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return Error{what + ": cannot open (missing or unreadable)"};
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) return Error{what + ": is not a regular file"};
  const auto size = static_cast<std::uint64_t>(st.st_size);
  std::array<std::uint8_t, k_header_bytes> header{};
  auto read = [&](void* to, std::size_t n) {
    for (std::size_t done = 0; done < n;) {
      ssize_t got = ::read(fd, static_cast<char*>(to) + done, n - done);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return false;
      done += static_cast<std::size_t>(got);
    }
    return true;
  };
  std::size_t head_bytes = static_cast<std::size_t>(std::min<std::uint64_t>(header.size(), size));
  if (!read(header.data(), head_bytes)) return Error{what + ": read failed"};
  auto head = read_head(std::span(header.data(), head_bytes), size, what);
  if (!head) return head.error();
  if (head->version1) {  // read whole and converted
    std::vector<std::uint8_t> bytes(header.begin(), header.begin() + static_cast<std::ptrdiff_t>(head_bytes));
    bytes.resize(static_cast<std::size_t>(size));
    if (!read(bytes.data() + head_bytes, bytes.size() - head_bytes)) return Error{what + ": read failed"};
    return converted(bytes, what);
  }
  // In chunks that stay in cache while they are summed and appended (the
  // buffer is never zero-filled first).
  std::vector<std::uint32_t> words;
  words.reserve(head->word_count);
  advise_huge_pages(words.data(), words.capacity() * 4);
  Checksum sum;
  sum.add(header.data(), header.size());
  std::vector<std::uint32_t> chunk(std::min<std::size_t>(head->word_count, std::size_t{1} << 16));
  for (std::size_t left = head->word_count; left > 0;) {
    std::size_t n = std::min(left, chunk.size());
    if (!read(chunk.data(), n * 4)) return Error{what + ": read failed"};
    sum.add(reinterpret_cast<const std::uint8_t*>(chunk.data()), n * 4);
    words.insert(words.end(), chunk.begin(), chunk.begin() + static_cast<std::ptrdiff_t>(n));
    left -= n;
  }
  std::uint64_t stored = 0;
  if (!read(&stored, sizeof stored)) return Error{what + ": read failed"};
  if (sum.value() != stored) return fault(what, "checksum mismatch (file is corrupt)");
  return finish(head->header, std::move(words), what);
}

}  // namespace octaray
