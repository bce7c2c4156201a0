// octaray: population count of a 32-bit word, inline. Where the target has
// no popcount instruction (x86-64's baseline lacks POPCNT), std::popcount is
// a call into libgcc (__popcountdi2), and the CPU traversal counts bits at
// every child lookup; the SWAR count here is a dozen inline instructions.
#pragma once

#include <bit>
#include <cstdint>

namespace octaray {

inline int bit_count(std::uint32_t v) {
#if defined(__POPCNT__) || defined(__aarch64__)
  return std::popcount(v);
#else
  v = v - ((v >> 1) & 0x55555555u);
  v = (v & 0x33333333u) + ((v >> 2) & 0x33333333u);
  return static_cast<int>((((v + (v >> 4)) & 0x0F0F0F0Fu) * 0x01010101u) >> 24);
#endif
}

}  // namespace octaray
