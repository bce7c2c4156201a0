#version 450 core
// octaray beam pre-pass: one invocation per screen tile writes where the
// tile's rays may start (shaders/beam.glsl, shared with the CPU reference).
// The renderer inserts OCTARAY_GPU_STATS after #version.

#include "octaray/layout.h"

layout(local_size_x = 8, local_size_y = 8) in;

#include "nodes.glsl"
#include "traverse.glsl"
#include "frame.glsl"
#include "beam.glsl"
#include "counters.glsl"

layout(std140, binding = OCTARAY_BINDING_FRAME) uniform Frame { FrameParams frame; };
layout(std430, binding = OCTARAY_BINDING_BEAM) writeonly buffer Beam { BeamTile beam_tiles[]; };

void main() {
  int tile = frame.svo_grid.z;
  ivec2 tiles = (frame.image.xy + ivec2(tile - 1)) / tile;
  ivec2 t = ivec2(gl_GlobalInvocationID.xy);
  if (tile <= 0 || t.x >= tiles.x || t.y >= tiles.y) return;
  ivec2 lo = t * tile;
  ivec2 hi = min(lo + ivec2(tile), frame.image.xy);
  BeamFrustum b = beam_frustum(frame, lo, hi);
  BeamResult r = beam_trace(all_nodes(), frame_svo(frame), b, frame.svo_grid.w);
  TraceStart s = beam_start_node(all_nodes(), frame_svo(frame), b, r.t_start);
  uint k = uint(t.y * tiles.x + t.x);
  beam_tiles[k].start = vec4(r.t_start, 0.0f, 0.0f, 0.0f);
  beam_tiles[k].node = ivec4(s.lo, s.level);
  for (int i = 0; i <= s.level; ++i) beam_tiles[k].chain[i] = s.chain[i];
#if OCTARAY_GPU_STATS
  stats_add(OCTARAY_STAT_BEAM_STEPS, uint(r.steps));
#endif
}
