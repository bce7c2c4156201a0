#version 450 core
// octaray GPU raycaster: one invocation per pixel, running exactly what the
// CPU reference (runtime/src/cpu_raycaster.cpp) runs per pixel, through the
// same shared sources. The renderer inserts these defines after #version:
//   OCTARAY_GPU_STATS   1: sum rays and iterations into the Stats buffer
//   OCTARAY_WRITE_HITS  1: write a HitRecord per pixel into the Hits buffer

#include "octaray/layout.h"

layout(local_size_x = OCTARAY_WORKGROUP_X, local_size_y = OCTARAY_WORKGROUP_Y) in;

// The node buffer as the shared traversal reads it: out-of-range reads give
// 0, as on the CPU, so a corrupt buffer can only end rays early.
layout(std430, binding = OCTARAY_BINDING_NODES) readonly buffer Nodes { uint nodes[]; };
#define NodeBuf int
uint svo_word(NodeBuf buf, uint i) { return i < uint(nodes.length()) ? nodes[i] : 0u; }
// No multiply-add fusion where rounding decides which cell a ray is in.
#define OCTARAY_PRECISE precise
// Function prefix of the shared sources (C++: inline).
#define OCTARAY_FN

#include "payload.glsl"
#include "traverse.glsl"
#include "frame.glsl"
#include "shade.glsl"

layout(std140, binding = OCTARAY_BINDING_FRAME) uniform Frame { FrameParams frame; };

// Colour target, texel row 0 = the image's bottom row (GL convention). The
// format comes from glBindImageTexture (rgba8, rgba16f or rgba32f).
layout(binding = OCTARAY_IMAGE_COLOR) writeonly uniform image2D color_image;

#if OCTARAY_WRITE_HITS
// One per pixel, row 0 = the top row; mirrored by runtime/src/gl/hit_record.hpp.
struct HitRecord {
  ivec3 cell;      // finest voxel where the ray entered the hit node
  int level;       // the hit node's level, -1 on a miss
  float t;         // TraceHit.t: view depth of the entry point, grid rays
  uint payload;
  int iterations;  // loop steps of the primary ray
  int face;        // entry face axis, -1 when the ray started inside
};
layout(std430, binding = OCTARAY_BINDING_HITS) writeonly buffer Hits { HitRecord hits[]; };
#endif

#if OCTARAY_GPU_STATS
// 64-bit sums as (low, high) word pairs: rays at 0, iterations at 2.
layout(std430, binding = OCTARAY_BINDING_STATS) buffer Stats { uint stats_words[4]; };
shared uint group_rays;
shared uint group_iterations;

void stats_add(uint at, uint value) {
  uint before = atomicAdd(stats_words[at], value);
  if (before + value < before) atomicAdd(stats_words[at + 1u], 1u);  // carry
}
#endif

// Rays cast (primary + shadow) and primary iterations of one pixel.
struct PixelCounts {
  uint rays;
  uint iterations;
};

PixelCounts raycast_pixel(ivec2 px) {
  PixelResult r = shade_render_pixel(0, frame, px);
  imageStore(color_image, ivec2(px.x, frame.image.y - 1 - px.y), vec4(r.color, 1.0f));
#if OCTARAY_WRITE_HITS
  hits[px.y * frame.image.x + px.x] =
      HitRecord(r.hit.cell, r.hit.hit ? r.hit.level : -1, r.hit.t, r.hit.payload, r.hit.iterations, r.hit.face);
#endif
  return PixelCounts(uint(r.rays), uint(r.hit.iterations));
}

void main() {
#if OCTARAY_GPU_STATS
  if (gl_LocalInvocationIndex == 0u) {
    group_rays = 0u;
    group_iterations = 0u;
  }
  memoryBarrierShared();
  barrier();
#endif
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  PixelCounts counts = PixelCounts(0u, 0u);
  if (px.x < frame.image.x && px.y < frame.image.y) counts = raycast_pixel(px);
#if OCTARAY_GPU_STATS
  // One global atomic per workgroup: sum in shared memory first. Every
  // invocation reaches the barriers (none returns early).
  atomicAdd(group_rays, counts.rays);
  atomicAdd(group_iterations, counts.iterations);
  memoryBarrierShared();
  barrier();
  if (gl_LocalInvocationIndex == 0u) {
    stats_add(0u, group_rays);
    stats_add(2u, group_iterations);
  }
#endif
}
