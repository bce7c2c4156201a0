// Per-frame GPU figures without stalls: a ring of frame slots, each with
// timestamp queries per pass, a counter buffer and a fence. A slot is read
// only once its fence has signalled, so results always come from an earlier
// frame than the one being recorded (or from a finished one).
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "gl/gl_object.hpp"
#include "octaray/layout.h"

namespace octaray::gl {

enum class GpuPass { raycast = 0, present = 1, beam = 2, reproject = 3 };
inline constexpr int k_gpu_passes = 4;

struct GpuFrameFigures {
  std::uint64_t frame = 0;                // 1 = the first frame
  std::uint64_t pixels = 0;               // primary rays
  std::uint64_t rays = 0, iterations = 0;  // 0 without counters
  std::uint64_t primary = 0, beam_steps = 0, verified = 0;
  std::array<double, k_gpu_passes> ms{};   // 0 when not measured
};

class GpuTimeline {
 public:
  static constexpr int k_slots = 4;
  static constexpr std::uint64_t k_counter_bytes = 4 * OCTARAY_STAT_WORDS;  // 64-bit sums as (low, high) words

  GpuTimeline(bool timers, bool counters);
  ~GpuTimeline();
  GpuTimeline(const GpuTimeline&) = delete;
  GpuTimeline& operator=(const GpuTimeline&) = delete;

  // Starts the next frame in the oldest slot (its figures are dropped if the
  // GPU has not finished it yet) and zeroes its counters.
  void begin_frame(std::uint64_t pixels);
  // The current frame's counter buffer; 0 without counters.
  GLuint counter_buffer() const;
  // A timestamp at the start or end of `pass` of the current frame.
  void stamp(GpuPass pass, bool end);
  // Fences the current frame after the latest commands recorded for it.
  void close_frame();
  // The newest finished frame's figures; never waits.
  std::optional<GpuFrameFigures> poll() const;

 private:
  struct Slot {
    std::array<GlObject, 2 * k_gpu_passes> queries;
    std::array<bool, k_gpu_passes> stamped{};
    GlObject counters;
    GLsync fence = nullptr;
    std::uint64_t frame = 0, pixels = 0;
  };
  bool finished(const Slot& slot) const;
  GpuFrameFigures read(const Slot& slot) const;

  bool timers_, counters_;
  std::array<Slot, k_slots> slots_;
  std::uint64_t frame_ = 0;
};

}  // namespace octaray::gl
