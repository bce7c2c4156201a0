// One GPU buffer holding the node words of every volume a World draws, so a
// frame binds one buffer for all instances. Volumes are uploaded nearest
// first within a per-frame byte budget (so a frame never stalls on a burst
// of new chunks); a volume replaced in the World (a new revision) is
// uploaded again and its old words freed; when the free space does not fit
// a volume the buffer grows (the live ranges are copied over, compacted), up
// to GL_MAX_SHADER_STORAGE_BLOCK_SIZE.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "gl/gl_object.hpp"
#include "world_draw.hpp"

namespace octaray::gl {

struct PoolFigures {
  std::uint32_t resident = 0;   // volumes in the pool
  std::uint32_t waiting = 0;    // draw-list entries whose volume waits for the upload budget
  std::uint32_t too_large = 0;  // draw-list entries whose volume can never fit the buffer
  std::uint64_t upload_bytes = 0;  // uploaded by the latest prepare()
  std::uint64_t live_bytes = 0;    // words of resident volumes
};

class NodePool {
 public:
  // Uploads what `draw` lacks (at most `budget` bytes, but at least one
  // volume; 0 = no limit), sets each entry's nodes.x to its first word, and
  // removes the entries whose volume is not resident yet from `draw`.
  // Words of volumes the World no longer holds (removed, or replaced by a
  // newer revision) are freed at once, so the pool holds no more than the
  // World does (plus volumes not drawn lately, freed after 120 frames).
  PoolFigures prepare(const World& world, WorldDraw& draw, std::uint64_t budget);
  // The pool's buffer never exceeds this (the renderer's storage block
  // limit), nor 2^31 words (offsets are 32-bit in the shaders).
  void set_max_bytes(std::uint64_t bytes) { max_words_ = std::min<std::uint64_t>(bytes / 4, std::uint64_t{1} << 31); }
  GLuint buffer() const { return buffer_.id(); }
  std::uint64_t bytes() const { return capacity_ * 4; }

 private:
  struct Slot {
    std::uint64_t revision = 0;  // 0: nothing resident
    std::uint64_t first = 0, words = 0;
    std::uint64_t refused = 0;   // the revision found too large (logged once)
    std::uint64_t used = 0;      // prepare() count when last drawn
  };
  struct Span {
    std::uint64_t first = 0, words = 0;
  };
  bool allocate(std::uint64_t words, std::uint64_t& first);
  void release(Slot& s);
  bool grow(std::uint64_t at_least);

  GlObject buffer_;
  std::uint64_t capacity_ = 0;  // words
  std::uint64_t max_words_ = 1;  // set_max_bytes()
  std::vector<Span> free_;      // sorted by first, coalesced
  std::vector<Slot> slots_;     // by volume handle index
  std::uint32_t world_ = 0;
  std::uint64_t frame_ = 0;
};

}  // namespace octaray::gl
