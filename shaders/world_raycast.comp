#version 450 core
// octaray GPU raycaster for a World: one invocation per pixel, running the
// shared world pixel (shaders/world.glsl) over the draw list in the
// Instances buffer, exactly as the CPU reference (runtime/src/
// world_raycaster.cpp) runs it. Every volume's words sit in one node pool.
// The renderer inserts after #version:
//   OCTARAY_GPU_STATS   1: sum rays and iterations into the Stats buffer
//   OCTARAY_WRITE_HITS  1: write a HitRecord per pixel into the Hits buffer

#include "octaray/layout.h"

layout(local_size_x = OCTARAY_WORKGROUP_X, local_size_y = OCTARAY_WORKGROUP_Y) in;

#include "nodes.glsl"
#include "payload.glsl"
#include "traverse.glsl"
#include "frame.glsl"
#include "shade.glsl"
#include "instance.glsl"
#include "counters.glsl"

// The frame in world space; svo_root.x: the draw-list size; svo_root.y: 1
// when the previous frame (same camera, settings and target) may be kept
// outside the changed rectangles, svo_root.z of them.
layout(std140, binding = OCTARAY_BINDING_FRAME) uniform Frame { FrameParams frame; };
// Screen rectangles [x, z) x [y, w) of instances that changed since the
// previous frame (old and new places): only their pixels are cast again.
layout(std430, binding = OCTARAY_BINDING_CHANGED) readonly buffer Changed { ivec4 changed[]; };

bool must_cast(ivec2 px) {
  if (frame.svo_root.y == 0) return true;
  for (int i = 0; i < frame.svo_root.z; ++i) {
    ivec4 r = changed[i];
    if (px.x >= r.x && px.x < r.z && px.y >= r.y && px.y < r.w) return true;
  }
  return false;
}
layout(std430, binding = OCTARAY_BINDING_INSTANCES) readonly buffer Instances { InstanceParams instances[]; };
layout(std430, binding = OCTARAY_BINDING_TILES) readonly buffer Tiles { uint tiles[]; };
layout(std430, binding = OCTARAY_BINDING_CULL) readonly buffer Culls { InstanceCull culls[]; };

#define WorldBuf int
InstanceParams world_instance(WorldBuf w, int i) { return instances[i]; }
FrameParams world_frame(WorldBuf w, int i) { return instances[i].f; }
InstanceCull world_cull(WorldBuf w, int i) { return culls[i]; }
vec4 world_box_lo(WorldBuf w, int i) { return instances[i].box_lo; }
vec4 world_box_hi(WorldBuf w, int i) { return instances[i].box_hi; }
NodeBuf world_nodes(WorldBuf w, int i) { return NodeBuf(instances[i].nodes.x, instances[i].nodes.y); }
uint world_tiles(WorldBuf w, uint k) { return tiles[k]; }

#include "world.glsl"

layout(binding = OCTARAY_IMAGE_COLOR) writeonly uniform image2D color_image;

#if OCTARAY_WRITE_HITS
// As in raycast.comp (runtime/src/gl/hit_record.hpp).
struct HitRecord {
  ivec3 cell;
  int level;
  float t;
  uint payload;
  int iterations;
  int face;  // entry face axis + 1, + 4 x the instance handle index
};
layout(std430, binding = OCTARAY_BINDING_HITS) writeonly buffer Hits { HitRecord hits[]; };
#endif

#if OCTARAY_GPU_STATS
shared uint group_rays;
shared uint group_iterations;
shared uint group_primary;
#endif

void main() {
#if OCTARAY_GPU_STATS
  if (gl_LocalInvocationIndex == 0u) {
    group_rays = 0u;
    group_iterations = 0u;
    group_primary = 0u;
  }
  memoryBarrierShared();
  barrier();
#endif
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  // A kept pixel writes nothing: the target and hit records hold it already.
  if (px.x < frame.image.x && px.y < frame.image.y && must_cast(px)) {
    WorldPixel o = world_render_pixel(0, frame.svo_root.x, frame, px);
    imageStore(color_image, ivec2(px.x, frame.image.y - 1 - px.y), vec4(o.color, 1.0f));
#if OCTARAY_WRITE_HITS
    int instance = o.draw >= 0 ? int(instances[o.draw].nodes.z) : 0;
    uint q = uint(px.y * frame.image.x + px.x);
    if (q < uint(hits.length())) {  // the bound range stops at the storage block limit
      hits[q] = HitRecord(o.hit.cell, o.draw >= 0 ? o.hit.level : -1, o.hit.t, o.hit.payload, o.hit.iterations,
                          o.hit.face + 1 + 4 * instance);
    }
#endif
#if OCTARAY_GPU_STATS
    atomicAdd(group_rays, uint(o.rays));
    atomicAdd(group_iterations, uint(o.iterations));
    atomicAdd(group_primary, o.rays > 0 ? 1u : 0u);
#endif
  }
#if OCTARAY_GPU_STATS
  memoryBarrierShared();
  barrier();
  if (gl_LocalInvocationIndex == 0u) {
    stats_add(OCTARAY_STAT_RAYS, group_rays);
    stats_add(OCTARAY_STAT_ITERATIONS, group_iterations);
    stats_add(OCTARAY_STAT_PRIMARY, group_primary);
  }
#endif
}
