#version 450 core
// octaray reprojection splat (shaders/reproject.glsl): one invocation per
// pixel of the previous frame. The renderer inserts after #version:
//   OCTARAY_REPROJECT_PASS  1: nearest depth per covered pixel; 2: the winning sample

#include "octaray/layout.h"

layout(local_size_x = 8, local_size_y = 8) in;

#include "reproject.glsl"

layout(std140, binding = OCTARAY_BINDING_REPROJECT_PARAMS) uniform Reproject { ReprojectParams rp; };
layout(std430, binding = OCTARAY_BINDING_HISTORY_IN) readonly buffer HistoryIn { HistoryRecord history_in[]; };
// [0, n): nearest depth bits per pixel (0xFFFFFFFF: none); [n, 2n): winning sample + 1 (0: none).
layout(std430, binding = OCTARAY_BINDING_REPROJECT) buffer Splat { uint splat[]; };

void main() {
  ivec2 src = ivec2(gl_GlobalInvocationID.xy);
  if (src.x >= rp.image.z || src.y >= rp.image.w) return;
  uint i = uint(src.y * rp.image.z + src.x);
  HistoryRecord h = history_in[i];
  bool miss = history_level(h) < 0;
  vec3 p = uintBitsToFloat(h.position.xyz);
  Projected pr = reproject_project(rp, miss ? p : p - rp.origin.xyz, miss);
  if (!pr.ok) return;
  float half_size = 0.5f * rp.origin.w;
  if (!miss) half_size *= dot(p - rp.prev_origin.xyz, rp.prev_depth.xyz) / pr.depth;
  if (!(half_size <= k_max_half)) return;
  // The pixels whose centres the footprint covers, and always the one the
  // sample lands in (a still camera must find every sample on its pixel).
  int x0 = max(min(int(ceil(pr.u - half_size - 0.5f)), int(floor(pr.u))), 0);
  int x1 = min(max(int(ceil(pr.u + half_size - 0.5f)) - 1, int(floor(pr.u))), rp.image.x - 1);
  int y0 = max(min(int(ceil(pr.v - half_size - 0.5f)), int(floor(pr.v))), 0);
  int y1 = min(max(int(ceil(pr.v + half_size - 0.5f)) - 1, int(floor(pr.v))), rp.image.y - 1);
  uint bits = floatBitsToUint(pr.depth);
  uint n = uint(rp.image.x * rp.image.y);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      uint q = uint(y * rp.image.x + x);
#if OCTARAY_REPROJECT_PASS == 1
      atomicMin(splat[q], bits);
#else
      if (splat[q] == bits) atomicMax(splat[n + q], i + 1u);
#endif
    }
  }
}
