// octaray: what the builder consumes. A generator describes a voxel grid of
// 2^depth voxels per axis over the unit cube [0,1]^3 (volume space).
#pragma once

#include <cstdint>
#include <glm/vec3.hpp>

#include "octaray/payload.hpp"

namespace octaray {

// An axis-aligned cube of the finest grid: voxels [origin, origin + 2^log2_size).
struct VoxelBox {
  glm::ivec3 origin{0};
  int log2_size = 0;
};

enum class Coverage : std::uint8_t {
  empty,    // every voxel of the box samples to k_empty
  uniform,  // every voxel samples to `payload` (non-empty)
  mixed,    // unknown or not uniform: the builder looks closer
};

struct Classification {
  Coverage coverage = Coverage::mixed;
  Payload payload = k_empty;  // meaningful for Coverage::uniform
};

// A procedural (or imported) voxel source. Implementations must be pure and
// thread-safe: the builder calls them from several threads at once.
//
// Hidden voxels: a generator should return an interior payload (no normal,
// see make_interior_payload) for voxels it knows cannot be seen, so the
// inside of a solid merges into a few large nodes (SDFs do it for every voxel
// deeper than one voxel below the surface).
// Slot i (0..7) of a 2x2x2 cube: the voxel's offset from the cube's
// origin, x in bit 0, y in bit 1, z in bit 2 (Generator::sample_octet).
inline glm::ivec3 octet_offset(int i) { return {i & 1, i >> 1 & 1, i >> 2 & 1}; }

class Generator {
 public:
  virtual ~Generator() = default;

  // Payload of voxel `v` (0 <= v < 2^depth per axis) of a 2^depth grid.
  virtual Payload sample(glm::ivec3 v, int depth) const = 0;

  // The payloads of the 2x2x2 voxels at `origin` (even coordinates, inside
  // the grid), slot i at origin + octet_offset(i): exactly
  // what sample() gives for each. The builder asks for the finest voxels
  // this way, so a generator can share work between neighbours (one lookup,
  // one filtered candidate list). The default calls sample() eight times.
  virtual void sample_octet(glm::ivec3 origin, int depth, Payload out[8]) const {
    for (int i = 0; i < 8; ++i) out[i] = sample(origin + octet_offset(i), depth);
  }

  // A conservative answer for a whole box: only empty/uniform when it holds
  // for every voxel in it. The default says mixed (the builder then samples).
  virtual Classification classify(VoxelBox box, int depth) const {
    (void)box;
    (void)depth;
    return {};
  }

  // The interior payload most hidden voxels carry: the tree stores it once
  // (its header) instead of a word for each. k_empty (the default): none.
  virtual Payload interior_payload() const { return k_empty; }
};

// Edge length of one voxel of a 2^depth grid in volume space (exactly 2^-depth).
inline float voxel_size(int depth) { return 1.0f / static_cast<float>(1u << depth); }
// Centre of voxel `v` of a 2^depth grid in volume space.
inline glm::vec3 voxel_center(glm::ivec3 v, int depth) { return (glm::vec3(v) + 0.5f) * voxel_size(depth); }

}  // namespace octaray
