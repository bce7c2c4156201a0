// octaray reprojection (GLSL only): the previous frame's samples, moved into
// the new view. Mirrored in C++ by runtime/src/gl/reproject_params.hpp (a GL
// test compares the offsets).
//
// A sample is one pixel of the previous frame: the grid-space point its ray
// hit (or, for a miss, its direction), its colour and hit record, and how
// many frames in a row it has been reused (its age). Each frame:
//   1. reproject.comp pass 1 splats every sample's depth over the pixels its
//      footprint covers in the new view (the previous pixel's square, scaled
//      by the change of distance; at most k_max_half pixels from its centre),
//      keeping the nearest (atomicMin on the depth bits);
//   2. pass 2 records, per pixel, which sample won (the highest index among
//      equal depths, so the result does not depend on thread order);
//   3. raycast.comp (find_sample) looks at the winners of the pixel and its
//      eight neighbours younger than the refresh period: its own sample is
//      reused as it is when it lies on the pixel's ray (within 1/1000 pixel:
//      a still camera; such a reuse is exact, so it does not age the
//      sample); a miss only where the ray misses the whole volume.
//      While the view changes, the tiles of one refresh phase in `period`
//      are cast again each frame (a rolling refresh: no frame re-casts the
//      whole image at once); a still view is never refreshed.
//      Otherwise the pixel's ray is traced from a margin (two node edges, or
//      the depth tolerance) before the nearest surface those samples saw,
//      or, with reprojection_verify off, the nearest sample node the ray
//      enters through its sample's entry face is taken without a ray where
//      no neighbour is a hole or a miss. Pixels with no usable sample (holes,
//      disocclusions, expired samples) are cast in full.
#ifndef OCTARAY_REPROJECT_GLSL
#define OCTARAY_REPROJECT_GLSL

struct ReprojectParams {
  vec4 view_t;        // rows of the inverse of [forward right up] (grid space):
  vec4 view_a;        //   (t, t * ndc_x, t * ndc_y) = M * (p - origin)
  vec4 view_b;
  vec4 origin;        // xyz: the camera, grid space; w: previous / current pixel angle
  vec4 prev_origin;   // xyz: the previous frame's camera; w: depth tolerance
  vec4 prev_depth;    // xyz: the previous frame's depth axis (view depth = dot(p - prev_origin, this));
                      // w: 1 = confirm reused surfaces by a short ray, 0 = trust them (see raycast.comp)
  ivec4 image;        // xy: this frame's size; zw: the previous frame's
  ivec4 flags;        // x: the history is valid; y: the view changed; z: write history; w: refresh period (0 = none)
  ivec4 refresh;      // x: the refresh phase of this frame, 0..period-1 (see refresh_due in raycast.comp);
                      // y: 1 = the camera's origin, near and far planes are the previous frame's
};

struct HistoryRecord {
  uvec4 position;  // xyz: float bits of the hit point (grid space) or, for a miss, the ray direction; w: payload
  uvec4 color;     // xyz: float bits of the linear colour; w: 1 = sun visible, 2 = a LOD-cut node
  ivec4 cell;      // xyz: TraceHit.cell; w: (level + 1) | (face + 1) << 8 | age << 16 (level + 1 = 0: a miss)
};

const float k_max_half = 2.0f;  // footprints wider than 4 pixels are not splatted (their holes are cast)

struct Projected {
  bool ok;
  float u, v;   // continuous pixel coordinates (pixel centres at k + 0.5; v = 0 at the top)
  float depth;  // view depth (+inf for a direction)
};

Projected reproject_project(ReprojectParams rp, vec3 rel, bool direction) {
  Projected p;
  float t = dot(rp.view_t.xyz, rel);
  float a = dot(rp.view_a.xyz, rel);
  float b = dot(rp.view_b.xyz, rel);
  p.ok = t > 0.0f;
  p.u = (a / t + 1.0f) * 0.5f * float(rp.image.x);
  p.v = (1.0f - b / t) * 0.5f * float(rp.image.y);
  p.depth = direction ? uintBitsToFloat(0x7F800000u) : t;
  p.ok = p.ok && abs(p.u) < 1.0e6f && abs(p.v) < 1.0e6f;
  return p;
}

int history_level(HistoryRecord h) { return (h.cell.w & 255) - 1; }
int history_face(HistoryRecord h) { return ((h.cell.w >> 8) & 255) - 1; }
int history_age(HistoryRecord h) { return (h.cell.w >> 16) & 65535; }
int history_pack(int level, int face, int age) { return (level + 1) | ((face + 1) << 8) | (min(age, 65535) << 16); }

#endif  // OCTARAY_REPROJECT_GLSL
