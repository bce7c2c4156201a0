#version 450 core
// octaray GPU raycaster: one invocation per pixel, running exactly what the
// CPU reference (runtime/src/cpu_raycaster.cpp) runs per pixel, through the
// same shared sources, from where the beam pre-pass says its tile may start;
// with reprojection, pixels whose reprojected sample still holds are reused
// instead (shaders/reproject.glsl). The renderer inserts after #version:
//   OCTARAY_GPU_STATS   1: sum rays and iterations into the Stats buffer
//   OCTARAY_WRITE_HITS  1: write a HitRecord per pixel into the Hits buffer

#include "octaray/layout.h"

layout(local_size_x = OCTARAY_WORKGROUP_X, local_size_y = OCTARAY_WORKGROUP_Y) in;

#include "nodes.glsl"
#include "payload.glsl"
#include "traverse.glsl"
#include "frame.glsl"
#include "shade.glsl"
#include "beam.glsl"
#include "reproject.glsl"
#include "counters.glsl"

layout(std140, binding = OCTARAY_BINDING_FRAME) uniform Frame { FrameParams frame; };
layout(std140, binding = OCTARAY_BINDING_REPROJECT_PARAMS) uniform Reproject { ReprojectParams rp; };
layout(std430, binding = OCTARAY_BINDING_BEAM) readonly buffer Beam { BeamTile beam_tiles[]; };
layout(std430, binding = OCTARAY_BINDING_HISTORY_IN) readonly buffer HistoryIn { HistoryRecord history_in[]; };
layout(std430, binding = OCTARAY_BINDING_HISTORY_OUT) writeonly buffer HistoryOut { HistoryRecord history_out[]; };
layout(std430, binding = OCTARAY_BINDING_REPROJECT) readonly buffer Splat { uint splat[]; };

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
  int iterations;  // loop steps of the primary ray (0 when reused)
  int face;        // entry face axis + 1 (0: the ray started inside) + 4 x instance handle index (worlds)
};
layout(std430, binding = OCTARAY_BINDING_HITS) writeonly buffer Hits { HitRecord hits[]; };
#endif

#if OCTARAY_GPU_STATS
shared uint group_rays;
shared uint group_iterations;
shared uint group_primary;
shared uint group_verified;
#endif

// Rays cast (primary + shadow), primary rays and primary iterations of one pixel.
struct PixelCounts {
  uint rays;
  uint primary;
  uint iterations;
  uint verified;  // short rays that confirmed a reprojected node
};

// What a pixel shows, cast or reused.
struct PixelOut {
  vec3 color;
  TraceHit hit;
  vec3 point;  // grid-space hit point, or the ray direction for a miss
  int age;     // frames reused in a row
  float sun_visible;
  int sun_face;  // the face of o.hit's node that sun_visible holds for (this ray's side), or -2
};

// The hit a (non-miss) sample recorded, as found by its own ray.
TraceHit history_hit(HistoryRecord h, SvoInfo svo) {
  TraceHit e;
  e.hit = true;
  e.payload = h.position.w;
  e.t = 0.0f;
  e.cell = h.cell.xyz;
  e.level = history_level(h);
  e.node_log2 = svo_node_log2(svo, e.level);
  e.face = history_face(h);
  e.iterations = 0;
  e.lod_cut = (h.color.w & 2u) != 0u;
  return e;
}

// Where `ray` enters the node of sample `h` (a box of 2^log2 voxels), as
// the traversal would: the entry face is the slab entered last (ties to the
// lower axis), the entry cell settled there.
TraceHit enter_node(TraceRay ray, SvoInfo svo, HistoryRecord h, out bool enters) {
  TraceHit e = history_hit(h, svo);
  ivec3 lo = h.cell.xyz & ivec3(~((1 << e.node_log2) - 1));
  int grid = 1 << svo.depth;
  ivec3 hi = min(lo + ivec3(1 << e.node_log2), ivec3(grid));
  vec3 inv = svo_inverse_dir(ray.dir);
  float t_in = -3.0e38f;
  float t_out = 3.0e38f;
  int axis = -1;
  for (int a = 0; a < 3; ++a) {
    precise float t0 = (float(lo[a]) - ray.origin[a]) * inv[a];
    precise float t1 = (float(hi[a]) - ray.origin[a]) * inv[a];
    float t_lo = min(t0, t1);
    if (t_lo > t_in) {
      t_in = t_lo;
      axis = a;
    }
    t_out = min(t_out, max(t0, t1));
  }
  enters = t_in < t_out && t_in >= ray.t_min && t_in <= ray.t_max;
  e.t = t_in;
  e.face = axis;
  for (int a = 0; a < 3; ++a) {
    e.cell[a] = a == axis ? (inv[a] > 0.0f ? lo[a] : hi[a] - 1)
                          : svo_settle_axis(ray.origin[a], ray.dir[a], inv[a], t_in, a, axis, lo[a], hi[a]);
  }
  return e;
}

// Does the ray miss the volume's box [0, 2^depth)^3 within [t_min, t_max]?
bool misses_volume(TraceRay ray, SvoInfo svo) {
  vec3 inv = svo_inverse_dir(ray.dir);
  float grid = float(1 << svo.depth);
  float t_in = ray.t_min;
  float t_out = ray.t_max;
  for (int a = 0; a < 3; ++a) {
    float t0 = (0.0f - ray.origin[a]) * inv[a];
    float t1 = (grid - ray.origin[a]) * inv[a];
    t_in = max(t_in, min(t0, t1));
    t_out = min(t_out, max(t0, t1));
  }
  return t_in > t_out;
}

// Does `ray` enter the sample's node through the face the sample's own ray
// entered (axis and side)? That face was open where the sample was seen.
bool enters_same_face(TraceRay ray, TraceHit e, HistoryRecord h, vec3 p) {
  int axis = history_face(h);
  if (axis < 0 || axis != e.face) return false;
  int lo = h.cell[axis] & ~((1 << e.node_log2) - 1);
  bool sample_low = p[axis] - float(lo) < 0.5f * float(1 << e.node_log2);
  return sample_low == (ray.dir[axis] > 0.0f);
}

// How a pixel's reprojected sample is used.
const int k_cast = 0;     // nothing holds: cast the pixel's ray
const int k_reuse = 1;    // the sample is on this very ray, or a miss that stays a miss: as it is
const int k_verify = 2;   // surfaces seen around this ray: find its hit by a short traversal
const int k_trust = 3;    // the nearest sample node this ray enters, in a neighbourhood with no
                          // hole or miss: taken as the hit without a ray

// Would the traversal stop at `e`'s node at its entry depth? A leaf or
// LOD-cut node whose parent is still too large for the LOD cutoff there,
// and, if it was cut, that is still small enough to be cut.
bool lod_holds(TraceHit e, TraceRay ray, SvoInfo svo) {
  float reach = ray.lod_cone * e.t;
  bool parent_kept = e.level == 0 || !(float(1 << svo_node_log2(svo, e.level - 1)) < reach);
  return parent_kept && (!e.lod_cut || float(1 << e.node_log2) < reach);
}

// The rolling refresh: while the view changes, each 8x8 tile of pixels is
// cast again once every `period` frames, in the frame of its phase (a hash
// of the tile), so about 1/period of the image is refreshed per frame and
// warps stay coherent. Samples reached from other pixels also expire at
// age `period` (find_sample); a still view reuses exactly and is never
// refreshed.
const int k_refresh_tile = 8;

bool refresh_due(ivec2 px) {
  int period = rp.flags.w;
  if (period <= 0 || rp.flags.y == 0) return false;
  uvec2 tile = uvec2(px / k_refresh_tile);
  uint h = (tile.x * 0x8DA6B343u) ^ (tile.y * 0xD8163841u);
  h ^= h >> 15u;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12u;
  return int(h % uint(period)) == rp.refresh.x;
}

// Finds what the previous frame offers this pixel (see reproject.glsl), from
// the winning samples of this pixel and its eight neighbours younger than
// the refresh period: its own sample when it lies on this very ray from the
// same origin (a still camera, or one that only turned); a miss whose ray
// still misses the volume; else where the short
// ray should start (o.hit.t: the nearest depth those samples were seen at,
// minus the margin) and, for the sun's visibility, the nearest of their
// nodes that this ray enters (o.point, o.sun_visible; o.hit.level = -1 if
// none).
int find_sample(ivec2 px, TraceRay ray, SvoInfo svo, out PixelOut o) {
  o.age = 0;
  o.sun_visible = 1.0f;
  o.sun_face = -2;
  o.hit.level = -1;
  if (rp.flags.x == 0 || refresh_due(px)) return k_cast;
  uint n = uint(rp.image.x * rp.image.y);
  bool seen_any = false;
  // The age of what is reused: the sample the start depth comes from and the
  // nearest sample node entered (its node, or its sun visibility).
  int start_age = 0;
  int nearest_age = 0;
  float start = 3.0e38f;
  float best = 3.0e38f;
  // Reuse without a short ray (rp.prev_depth.w == 0): the nearest of the
  // 3x3 neighbourhood's sample nodes that this ray enters, if it enters it
  // through the face its sample's own ray entered, and no sample of the
  // neighbourhood is missing or a miss.
  bool trusted = rp.prev_depth.w == 0.0f;
  TraceHit nearest = svo_miss(ray.t_max);  // the nearest sample node this ray enters
  bool nearest_open = false;                // entered through the face its sample's ray entered
  for (int k = 0; k < 9; ++k) {
    int j = k == 0 ? 4 : (k <= 4 ? k - 1 : k);  // 3x3 index, the centre (4) first: it keeps ties
    ivec2 at = px + ivec2(j % 3 - 1, j / 3 - 1);
    if (at.x < 0 || at.y < 0 || at.x >= rp.image.x || at.y >= rp.image.y) continue;
    uint s = splat[n + uint(at.y * rp.image.x + at.x)];
    if (s == 0u) {
      trusted = false;
      continue;
    }
    HistoryRecord h = history_in[s - 1u];
    int age = history_age(h);
    if (rp.flags.w > 0 && age >= rp.flags.w) {
      trusted = false;
      continue;
    }
    vec3 p = uintBitsToFloat(h.position.xyz);
    // On its own ray: the same direction (a miss) or its point on this
    // pixel's centre (a hit), from the same origin between the same planes.
    // A moved camera's ray has a new stretch (a strafe keeps directions).
    bool same_segment = rp.refresh.y != 0;
    if (history_level(h) < 0) {
      trusted = false;
      // A miss: kept on its own ray or where this ray misses the whole
      // volume. Either is exact: the sample does not age.
      bool own = same_segment && p == ray.dir;
      if (k != 0 || (!own && !misses_volume(ray, svo))) continue;
      o.hit = svo_miss(ray.t_max);
      o.point = ray.dir;
      o.age = age;
      o.color = own ? uintBitsToFloat(h.color.xyz) : shade_pixel(frame, o.hit, ray, 1.0f);
      return k_reuse;
    }
    if (k == 0 && same_segment) {
      Projected pr = reproject_project(rp, p - rp.origin.xyz, false);
      if (pr.ok && abs(pr.u - (float(px.x) + 0.5f)) < 1.0e-3f && abs(pr.v - (float(px.y) + 0.5f)) < 1.0e-3f) {
        o.hit = history_hit(h, svo);
        o.hit.t = pr.depth;
        o.point = p;
        o.age = age;  // on its own ray: as exact as a new cast
        o.sun_visible = (h.color.w & 1u) != 0u ? 1.0f : 0.0f;
        o.color = uintBitsToFloat(h.color.xyz);
        return k_reuse;
      }
    }
    // The margin: two edges of the sample's node, or the depth tolerance.
    float seen = dot(rp.view_t.xyz, p - rp.origin.xyz);
    float edge = float(1 << svo_node_log2(svo, history_level(h)));
    float from = seen - max(2.0f * edge / length(ray.dir), rp.prev_origin.w * seen);
    if (from < start) {
      start = from;
      start_age = age;
    }
    seen_any = true;
    bool enters = false;
    TraceHit e = enter_node(ray, svo, h, enters);
    if (!enters || !(e.t < best)) continue;
    best = e.t;
    nearest_age = age;
    nearest = e;
    nearest_open = enters_same_face(ray, e, h, p);
    o.sun_face = nearest_open ? e.face : -2;
    o.hit.level = e.level;
    o.hit.cell = e.cell;
    o.point = p;
    o.sun_visible = (h.color.w & 1u) != 0u ? 1.0f : 0.0f;
  }
  o.age = max(start_age, nearest_age) + 1;
  if (trusted && nearest_open && lod_holds(nearest, ray, svo)) {
    o.hit = nearest;
    return k_trust;
  }
  o.hit.t = start;
  return seen_any ? k_verify : k_cast;
}

// The sun's visibility from a hit, as shade_render_pixel finds it.
float sun_visibility(SvoInfo svo, TraceHit hit, TraceRay ray, inout uint rays) {
  vec3 sun = frame.sun_dir.xyz;
  if (frame.svo_grid.y == 0 || frame.image.z != OCTARAY_MODE_SHADED || !hit.hit || !shade_faces_sun(hit, ray, sun)) {
    return 1.0f;
  }
  rays += 1u;
  return svo_trace(all_nodes(), svo, shade_shadow_ray(hit, ray, sun)).hit ? 0.0f : 1.0f;
}

PixelCounts raycast_pixel(ivec2 px) {
  uint q = uint(px.y * frame.image.x + px.x);
  TraceRay ray = frame_camera_ray(frame, px);
  SvoInfo svo = frame_svo(frame);
  PixelOut o;
  PixelCounts counts = PixelCounts(0u, 0u, 0u, 0u);
  float t_start = frame.cam_origin.w;
  TraceStart start;
  start.level = 0;
  start.lo = ivec3(0);
  int tile = frame.svo_grid.z;
  if (tile > 0) {
    int tiles_x = (frame.image.x + tile - 1) / tile;
    uint k = uint((px.y / tile) * tiles_x + px.x / tile);
    t_start = beam_tiles[k].start.x;
    start.level = beam_tiles[k].node.w;
    start.lo = beam_tiles[k].node.xyz;
    for (int i = 1; i <= start.level; ++i) start.chain[i] = beam_tiles[k].chain[i];
  }
  // A miss the beam proved costs no ray: cast, without looking for a sample.
  int use = t_start >= ray.t_max ? k_cast : find_sample(px, ray, svo, o);
  if (use == k_trust) {
    // The ray enters the sample's node through the sample's face: the sun's
    // visibility is the sample's (shade_shadow_ray leaves from that face).
    TraceHit v = o.hit;
    o.point = ray.origin + ray.dir * v.t;
    o.color = shade_pixel(frame, v, ray, o.sun_visible);
  }
  if (use == k_verify) {
    // From a little before the surfaces seen around this pixel, the
    // traversal is the full one's (the beam argument), unless it starts
    // inside something (face -1), which sends the pixel to a full cast. Only
    // a surface none of the nine samples saw, more than the margin in front
    // of them, can escape it.
    TraceRay short_ray = ray;
    short_ray.t_min = max(ray.t_min, o.hit.t);
    TraceHit v = svo_trace_from(all_nodes(), svo, short_ray, start);  // the tile's start node where it holds the ray
    counts.rays += 1u;
    counts.verified += 1u;
    counts.iterations += uint(v.iterations);
    if (v.hit && v.face >= 0 && short_ray.t_min < short_ray.t_max) {
      int log2 = v.node_log2;
      bool same = v.level == o.hit.level && (v.cell & ivec3(~((1 << log2) - 1))) == (o.hit.cell & ivec3(~((1 << log2) - 1)));
      // The sample's sun visibility holds for the same node entered through
      // the same face (shade_shadow_ray leaves from it); elsewhere a shadow
      // ray decides.
      same = same && v.face == o.sun_face;
      float sun = same ? o.sun_visible : sun_visibility(svo, v, ray, counts.rays);
      o.hit = v;
      o.sun_visible = sun;
      o.point = ray.origin + ray.dir * v.t;
      o.color = shade_pixel(frame, v, ray, sun);
    } else {
      use = k_cast;
    }
  }
  if (use == k_cast) {
    PixelResult r = shade_render_pixel(all_nodes(), frame, px, t_start, start);
    o.color = r.color;
    o.hit = r.hit;
    o.point = r.hit.hit ? r.ray.origin + r.ray.dir * r.hit.t : r.ray.dir;
    o.age = 0;
    o.sun_visible = r.sun_visible;
    counts.rays += uint(r.rays);
    counts.primary += r.rays > 0 ? 1u : 0u;  // 0: a miss the beam proved
    counts.iterations += uint(r.hit.iterations);
  }
  imageStore(color_image, ivec2(px.x, frame.image.y - 1 - px.y), vec4(o.color, 1.0f));
#if OCTARAY_WRITE_HITS
  // The bound range stops at the storage block limit (read_hits() then refuses the frame).
  if (q < uint(hits.length())) {
    hits[q] = HitRecord(o.hit.cell, o.hit.hit ? o.hit.level : -1, o.hit.t, o.hit.payload, o.hit.iterations, o.hit.face + 1);
  }
#endif
  if (rp.flags.z != 0) {
    history_out[q] = HistoryRecord(uvec4(floatBitsToUint(o.point), o.hit.hit ? o.hit.payload : 0u),
                                   uvec4(floatBitsToUint(o.color),
                                         (o.sun_visible > 0.0f ? 1u : 0u) | (o.hit.lod_cut ? 2u : 0u)),
                                   ivec4(o.hit.cell, history_pack(o.hit.hit ? o.hit.level : -1, o.hit.face, o.age)));
  }
  return counts;
}

void main() {
#if OCTARAY_GPU_STATS
  if (gl_LocalInvocationIndex == 0u) {
    group_rays = 0u;
    group_iterations = 0u;
    group_primary = 0u;
    group_verified = 0u;
  }
  memoryBarrierShared();
  barrier();
#endif
  ivec2 px = ivec2(gl_GlobalInvocationID.xy);
  PixelCounts counts = PixelCounts(0u, 0u, 0u, 0u);
  if (px.x < frame.image.x && px.y < frame.image.y) counts = raycast_pixel(px);
#if OCTARAY_GPU_STATS
  // One global atomic per workgroup and counter: sum in shared memory first.
  // Every invocation reaches the barriers (none returns early).
  atomicAdd(group_rays, counts.rays);
  atomicAdd(group_iterations, counts.iterations);
  atomicAdd(group_primary, counts.primary);
  atomicAdd(group_verified, counts.verified);
  memoryBarrierShared();
  barrier();
  if (gl_LocalInvocationIndex == 0u) {
    stats_add(OCTARAY_STAT_RAYS, group_rays);
    stats_add(OCTARAY_STAT_ITERATIONS, group_iterations);
    stats_add(OCTARAY_STAT_PRIMARY, group_primary);
    stats_add(OCTARAY_STAT_VERIFIED, group_verified);
  }
#endif
}
