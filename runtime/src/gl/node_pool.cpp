#include "gl/node_pool.hpp"

#include <epoxy/gl.h>

#include <algorithm>
#include <string>

#include "octaray/log.hpp"

namespace octaray::gl {
bool NodePool::allocate(std::uint64_t words, std::uint64_t& first) {
  for (std::size_t i = 0; i < free_.size(); ++i) {
    if (free_[i].words < words) continue;
    first = free_[i].first;
    free_[i].first += words, free_[i].words -= words;
    if (free_[i].words == 0) free_.erase(free_.begin() + static_cast<std::ptrdiff_t>(i));
    return true;
  }
  return false;
}

void NodePool::release(Slot& s) {
  if (s.revision == 0) return;
  if (s.words == 0) {  // a root-only tree holds no words
    s.revision = 0, s.first = 0;
    return;
  }
  Span span{s.first, s.words};
  auto at = std::lower_bound(free_.begin(), free_.end(), span.first, [](const Span& a, std::uint64_t f) { return a.first < f; });
  at = free_.insert(at, span);
  // Coalesce with the neighbours.
  if (at + 1 != free_.end() && at->first + at->words == (at + 1)->first) {
    at->words += (at + 1)->words;
    free_.erase(at + 1);
  }
  if (at != free_.begin() && (at - 1)->first + (at - 1)->words == at->first) {
    (at - 1)->words += at->words;
    free_.erase(at);
  }
  s.revision = 0, s.first = s.words = 0;
}

// A new buffer of at least `at_least` more free words, the live ranges
// copied to its start in order.
bool NodePool::grow(std::uint64_t at_least) {
  std::uint64_t live = 0;
  for (const Slot& s : slots_) live += s.revision ? s.words : 0;
  std::uint64_t limit = max_words_;
  std::uint64_t wanted = std::max<std::uint64_t>({capacity_ * 2, (live + at_least) + (live + at_least) / 2, 1u << 16});
  wanted = std::min(wanted, limit);
  if (wanted < live + at_least) return false;
  GlObject next = make_buffer();
  glNamedBufferStorage(next.id(), static_cast<GLsizeiptr>(wanted * 4), nullptr, GL_DYNAMIC_STORAGE_BIT);
  label(GL_BUFFER, next.id(), "octaray world nodes");
  std::uint64_t at = 0;
  for (Slot& s : slots_) {
    if (!s.revision) continue;
    if (s.words) {
      glCopyNamedBufferSubData(buffer_.id(), next.id(), static_cast<GLintptr>(s.first * 4), static_cast<GLintptr>(at * 4),
                               static_cast<GLsizeiptr>(s.words * 4));
    }
    s.first = at;
    at += s.words;
  }
  buffer_ = std::move(next);
  capacity_ = wanted;
  free_.assign(1, Span{at, wanted - at});
  return true;
}

PoolFigures NodePool::prepare(const World& world, WorldDraw& draw, std::uint64_t budget) {
  PoolFigures fig;
  frame_ += 1;
  if (world.id() != world_) {  // another world: nothing of the old one is reused
    slots_.clear();
    free_.assign(capacity_ ? 1 : 0, Span{0, capacity_});
    world_ = world.id();
  }
  std::span<const World::VolumeSlot> volumes = world.volume_slots();
  for (std::size_t v = 0; v < slots_.size(); ++v) {
    if (slots_[v].revision && (v >= volumes.size() || !volumes[v].alive || volumes[v].revision != slots_[v].revision)) {
      release(slots_[v]);
    }
  }
  std::size_t kept = 0;
  for (std::size_t i = 0; i < draw.entries.size(); ++i) {
    const WorldDraw::Entry& e = draw.entries[i];
    if (e.volume_index >= slots_.size()) slots_.resize(e.volume_index + 1);
    Slot& s = slots_[e.volume_index];
    s.used = frame_;
    std::span<const std::uint32_t> words = e.volume->svo.words();
    std::uint64_t n = words.size();  // 0 for a root-only tree: nothing to store, nothing read
    if (s.revision != e.volume->revision && s.refused != e.volume->revision) {
      bool within = budget == 0 || fig.upload_bytes == 0 || fig.upload_bytes + n * 4 <= budget;
      if (within) {
        release(s);
        std::uint64_t first = 0;
        if (n > 0 && !allocate(n, first) && !(grow(n) && allocate(n, first))) {
          s.refused = e.volume->revision;
          log(LogLevel::error, "world render: volume " + std::to_string(e.volume_index) + " (" +
                                   std::to_string(n * 4) + " bytes) does not fit the GPU node buffer (limit " +
                                   std::to_string(max_words_ * 4) + " bytes); it is not drawn");
        } else {
          if (n > 0) {
            glNamedBufferSubData(buffer_.id(), static_cast<GLintptr>(first * 4), static_cast<GLsizeiptr>(n * 4), words.data());
          }
          s.revision = e.volume->revision, s.first = first, s.words = n;
          fig.upload_bytes += n * 4;
        }
      }
    }
    if (s.revision != e.volume->revision) {
      (s.refused == e.volume->revision ? fig.too_large : fig.waiting) += 1;
      continue;
    }
    draw.params[kept] = draw.params[i];
    draw.params[kept].nodes.x = static_cast<std::uint32_t>(s.first);
    draw.entries[kept] = draw.entries[i];
    draw.culls[kept] = draw.culls[i];
    kept += 1;
  }
  if (kept != draw.params.size()) {
    draw.params.resize(kept);
    draw.entries.resize(kept);
    draw.culls.resize(kept);
    (void)bin_world_draw(draw, draw.world.params.image.x, draw.world.params.image.y);  // fewer entries than binned before
  }
  // Volumes not drawn for 120 frames (removed, hidden) give their words back.
  for (Slot& s : slots_) {
    if (s.revision && s.used + 120 < frame_) release(s);
    fig.resident += s.revision ? 1 : 0;
    fig.live_bytes += s.revision ? s.words * 4 : 0;
  }
  return fig;
}

}  // namespace octaray::gl
