#include "gl/gpu_timeline.hpp"

namespace octaray::gl {

GpuTimeline::GpuTimeline(bool timers, bool counters) : timers_(timers), counters_(counters) {
  for (Slot& s : slots_) {
    if (timers_) {
      for (GlObject& q : s.queries) q = make_query(GL_TIMESTAMP);
    }
    if (counters_) {
      s.counters = make_buffer();
      glNamedBufferStorage(s.counters.id(), k_counter_bytes, nullptr, GL_DYNAMIC_STORAGE_BIT);
      label(GL_BUFFER, s.counters.id(), "octaray stats");
    }
  }
}

GpuTimeline::~GpuTimeline() {
  for (Slot& s : slots_) {
    if (s.fence) glDeleteSync(s.fence);
  }
}

void GpuTimeline::begin_frame(std::uint64_t pixels) {
  frame_ += 1;
  Slot& s = slots_[frame_ % k_slots];
  if (s.fence) glDeleteSync(s.fence);
  s.fence = nullptr;
  s.frame = frame_;
  s.pixels = pixels;
  s.stamped = {};
  if (counters_) {
    // Ordered before the dispatch that counts into it: no GPU hazard.
    const std::uint32_t zero[OCTARAY_STAT_WORDS] = {};
    glNamedBufferSubData(s.counters.id(), 0, k_counter_bytes, zero);
  }
}

GLuint GpuTimeline::counter_buffer() const { return slots_[frame_ % k_slots].counters.id(); }

void GpuTimeline::stamp(GpuPass pass, bool end) {
  if (!timers_ || frame_ == 0) return;
  Slot& s = slots_[frame_ % k_slots];
  int p = static_cast<int>(pass);
  glQueryCounter(s.queries[static_cast<std::size_t>(2 * p + (end ? 1 : 0))].id(), GL_TIMESTAMP);
  if (end) s.stamped[static_cast<std::size_t>(p)] = true;
}

void GpuTimeline::close_frame() {
  if (frame_ == 0) return;
  Slot& s = slots_[frame_ % k_slots];
  if (s.fence) glDeleteSync(s.fence);
  s.fence = glFenceSync(GL_SYNC_GPU_COMMANDS_COMPLETE, 0);
}

bool GpuTimeline::finished(const Slot& s) const {
  if (!s.fence) return false;
  // Timeout 0: a poll. The flush bit makes sure the fence reaches the GPU.
  GLenum r = glClientWaitSync(s.fence, GL_SYNC_FLUSH_COMMANDS_BIT, 0);
  if (r != GL_ALREADY_SIGNALED && r != GL_CONDITION_SATISFIED) return false;
  for (std::size_t i = 0; i < s.queries.size(); ++i) {
    if (!timers_ || !s.stamped[i / 2]) continue;
    GLuint available = GL_FALSE;
    glGetQueryObjectuiv(s.queries[i].id(), GL_QUERY_RESULT_AVAILABLE, &available);
    if (!available) return false;
  }
  return true;
}

GpuFrameFigures GpuTimeline::read(const Slot& s) const {
  GpuFrameFigures f;
  f.frame = s.frame;
  f.pixels = s.pixels;
  for (std::size_t p = 0; timers_ && p < static_cast<std::size_t>(k_gpu_passes); ++p) {
    if (!s.stamped[p]) continue;
    GLuint64 begin = 0, end = 0;
    glGetQueryObjectui64v(s.queries[2 * p].id(), GL_QUERY_RESULT, &begin);
    glGetQueryObjectui64v(s.queries[2 * p + 1].id(), GL_QUERY_RESULT, &end);
    f.ms[p] = end > begin ? static_cast<double>(end - begin) * 1e-6 : 0.0;
  }
  if (counters_) {
    std::uint32_t words[OCTARAY_STAT_WORDS] = {};
    glGetNamedBufferSubData(s.counters.id(), 0, k_counter_bytes, words);
    auto sum = [&](unsigned at) { return words[at] | static_cast<std::uint64_t>(words[at + 1]) << 32; };
    f.rays = sum(OCTARAY_STAT_RAYS);
    f.iterations = sum(OCTARAY_STAT_ITERATIONS);
    f.primary = sum(OCTARAY_STAT_PRIMARY);
    f.beam_steps = sum(OCTARAY_STAT_BEAM_STEPS);
    f.verified = sum(OCTARAY_STAT_VERIFIED);
  }
  return f;
}

std::optional<GpuFrameFigures> GpuTimeline::poll() const {
  const Slot* newest = nullptr;
  for (const Slot& s : slots_) {
    if ((!newest || s.frame > newest->frame) && finished(s)) newest = &s;
  }
  if (!newest) return std::nullopt;
  return read(*newest);
}

}  // namespace octaray::gl
