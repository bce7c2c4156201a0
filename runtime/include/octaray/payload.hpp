// octaray: the 32-bit voxel payload (colour + normal), see layout.h.
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

#include "octaray/layout.h"

namespace octaray {

// 32 bits: RGB565 colour (high half) and an 8+8 octahedral normal (low half).
// 0 is empty space. A normal code of 0 marks a hidden interior voxel.
using Payload = std::uint32_t;

inline constexpr Payload k_empty = OCTARAY_EMPTY;

// Packs a colour (linear 0..1 per channel, clamped) and a unit normal into a
// solid payload (never 0). `has_normal = false` gives an interior payload.
Payload make_payload(glm::vec3 color, glm::vec3 normal, bool has_normal = true);
// An interior payload: the colour only, no normal.
Payload make_interior_payload(glm::vec3 color);

// Colour of a payload, 0..1 per channel.
glm::vec3 payload_color(Payload p);
// Unit normal of a payload; (0,0,0) when it has none.
glm::vec3 payload_normal(Payload p);
// True when the payload carries a normal.
inline bool payload_has_normal(Payload p) { return (p & OCTARAY_NORMAL_MASK) != 0; }
// The same payload without its normal (what hidden voxels carry).
Payload payload_without_normal(Payload p);

// Octahedral normal code (16 bits, never 0) of a unit vector, and back.
std::uint32_t encode_normal(glm::vec3 n);
glm::vec3 decode_normal(std::uint32_t code);

// Average of `count` solid payloads, as the builder stores in inner nodes:
// colour channels averaged (rounded), normals of those that have one summed
// and renormalised; no normal if none has one. Deterministic. A count of
// 0 (or less) gives 0, empty space.
Payload average_payloads(const Payload* payloads, int count);

}  // namespace octaray
