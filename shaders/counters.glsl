// octaray GPU counters: 64-bit sums in the Stats buffer as (low, high) word
// pairs at the OCTARAY_STAT_* offsets (GLSL only; the includer declares
// OCTARAY_GPU_STATS).
#ifndef OCTARAY_COUNTERS_GLSL
#define OCTARAY_COUNTERS_GLSL

#if OCTARAY_GPU_STATS
layout(std430, binding = OCTARAY_BINDING_STATS) buffer Stats { uint stats_words[OCTARAY_STAT_WORDS]; };

void stats_add(uint at, uint value) {
  uint before = atomicAdd(stats_words[at], value);
  if (before + value < before) atomicAdd(stats_words[at + 1u], 1u);  // carry
}
#endif

#endif  // OCTARAY_COUNTERS_GLSL
