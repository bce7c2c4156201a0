// The shared traversal and shading sources (shaders/*.glsl), compiled as
// C++ for the CPU reference. The GLSL built-ins they use come from GLM.
#pragma once

#include <bit>
#include <cstdint>
#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <glm/geometric.hpp>
#include <glm/integer.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "bit_count.hpp"
#include "octaray/layout.h"

namespace octaray::shader {

using namespace glm;
using uint = std::uint32_t;

// The node buffer: reads past the end give 0 (as robust GPU access does).
struct NodeBuf {
  const std::uint32_t* words = nullptr;
  std::uint32_t size = 0;
};
inline uint svo_word(NodeBuf buf, uint i) { return i < buf.size ? buf.words[i] : 0u; }

// GLSL's bit built-ins inline (GLM's generic ones loop); declared here,
// they hide GLM's for the shared sources.
inline int bitCount(uint v) { return bit_count(v); }
inline int findMSB(int v) { return v == 0 ? -1 : 31 - std::countl_zero(static_cast<uint>(v)); }

#define OCTARAY_PRECISE
#define OCTARAY_FN inline
#define OCTARAY_ZERO_INIT {}
#include "payload.glsl"
#include "traverse.glsl"
#include "frame.glsl"
#include "shade.glsl"
#include "beam.glsl"
#include "instance.glsl"
// A world's draw list as world.glsl reads it.
struct WorldBuf {
  const InstanceParams* instances = nullptr;
  const NodeBuf* nodes = nullptr;  // per draw-list entry
  const std::uint32_t* tiles = nullptr;
  const InstanceCull* culls = nullptr;
};
inline const InstanceParams& world_instance(WorldBuf w, int i) { return w.instances[i]; }
inline const FrameParams& world_frame(WorldBuf w, int i) { return w.instances[i].f; }
inline const InstanceCull& world_cull(WorldBuf w, int i) { return w.culls[i]; }
inline vec4 world_box_lo(WorldBuf w, int i) { return w.instances[i].box_lo; }
inline vec4 world_box_hi(WorldBuf w, int i) { return w.instances[i].box_hi; }
inline NodeBuf world_nodes(WorldBuf w, int i) { return w.nodes[i]; }
inline uint world_tiles(WorldBuf w, uint k) { return w.tiles[k]; }
#include "world.glsl"
#undef OCTARAY_PRECISE
#undef OCTARAY_FN

}  // namespace octaray::shader
