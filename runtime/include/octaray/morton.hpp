// octaray: 3D Morton codes (21 bits per axis, 63-bit codes).
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

namespace octaray {

// Interleaves x, y, z (each < 2^21) as ...z1y1x1z0y0x0. Pure, thread-safe.
std::uint64_t morton_encode(std::uint32_t x, std::uint32_t y, std::uint32_t z);
// Inverse of morton_encode.
glm::uvec3 morton_decode(std::uint64_t code);

}  // namespace octaray
