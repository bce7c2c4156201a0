// octaray beam pre-pass: how far every ray of a screen tile can travel before
// it may meet anything, so that its traversal can start there. Shared by the
// CPU reference and the GPU (beam.comp), in the same GLSL/C++ subset as
// traverse.glsl.
//
// The tile's rays lie in a pyramid from the camera (four planes through the
// tile's outer pixel edges). The pass walks the tree depth first, near
// children first, as an octree (a 64- or 512-wide node is walked as two or
// three octree levels of its child mask), and keeps `best`: the least view
// depth at which the pyramid may touch a *candidate*, a cube that is
//   - a solid leaf,
//   - an inner node whose LOD cutoff could fire for a ray inside it (edge <
//     lod_cone * its largest view depth), or
//   - non-empty and no wider than the tile's footprint at its depth
//     (refining it further would not pay).
// Cubes outside the pyramid, empty, or wholly beyond `best` or the far
// plane are skipped; others are refined. Every bound is widened by a
// rounding slack, so the result is conservative: before `best`, each ray of
// the tile is inside empty space whose ancestors cannot be LOD-cut, and a
// traversal started a little before `best` visits from there exactly what
// the full traversal visits (same hit, t, cell, face), in fewer steps. A
// walk that would exceed its step bound or its stack returns t_min (no skip).
#ifndef OCTARAY_BEAM_GLSL
#define OCTARAY_BEAM_GLSL

#define OCTARAY_BEAM_STACK 24

struct BeamFrustum {
  vec3 origin;       // the camera, grid space
  vec3 plane0;       // inward normals of the four side planes (through the origin)
  vec3 plane1;
  vec3 plane2;
  vec3 plane3;
  vec3 depth_axis;   // view depth of p = dot(p - origin, depth_axis)
  float t_min;       // near plane (view depth)
  float t_max;       // far plane
  float lod_cone;    // the rays' LOD cone (voxels per unit t)
  float footprint;   // the tile's width in voxels per unit t
  int first_child;   // near-first child order: index XOR this
  vec3 corner0;      // the rays through the pyramid's four edges (dot(corner, depth_axis) = 1)
  vec3 corner1;
  vec3 corner2;
  vec3 corner3;
};

struct BeamResult {
  float t_start;  // where the tile's rays may start (view depth)
  int steps;      // cubes visited
};

// What the GPU pre-pass stores per tile (beam.comp writes, raycast.comp
// reads; OCTARAY_BEAM_TILE_BYTES in std430).
struct BeamTile {
  vec4 start;   // x: t_start
  ivec4 node;   // xyz: the start node's lowest voxel (TraceStart.lo), w: its level
  uvec2 chain[OCTARAY_MAX_LEVELS + 1];
};

struct BeamVisit {
  int action;     // 0 skip, 1 candidate, 2 refine
  float t_near;   // the cube's least view depth (slack included)
};

// A ray through NDC (x, y): the same sum as frame_camera_ray.
OCTARAY_FN vec3 beam_ray(FrameParams f, float ndc_x, float ndc_y) {
  vec3 d = vec3(f.cam_forward.x, f.cam_forward.y, f.cam_forward.z);
  d = d + vec3(f.cam_right.x, f.cam_right.y, f.cam_right.z) * ndc_x;
  d = d + vec3(f.cam_up.x, f.cam_up.y, f.cam_up.z) * ndc_y;
  return d;
}

OCTARAY_FN vec3 beam_inward(vec3 n, vec3 centre) { return dot(n, centre) < 0.0f ? -n : n; }

// The pyramid of pixels [lo, hi) (y = 0 the top row), a hundredth of a
// pixel wider on each side than their outer edges.
OCTARAY_FN BeamFrustum beam_frustum(FrameParams f, ivec2 lo, ivec2 hi) {
  float x0 = (float(lo.x) - 0.01f) * f.pixel.x - 1.0f;
  float x1 = (float(hi.x) + 0.01f) * f.pixel.x - 1.0f;
  float y0 = 1.0f - (float(lo.y) - 0.01f) * f.pixel.y;
  float y1 = 1.0f - (float(hi.y) + 0.01f) * f.pixel.y;
  vec3 c0 = beam_ray(f, x0, y0);
  vec3 c1 = beam_ray(f, x1, y0);
  vec3 c2 = beam_ray(f, x1, y1);
  vec3 c3 = beam_ray(f, x0, y1);
  vec3 centre = beam_ray(f, 0.5f * (x0 + x1), 0.5f * (y0 + y1));
  BeamFrustum b;
  b.origin = vec3(f.cam_origin.x, f.cam_origin.y, f.cam_origin.z);
  b.plane0 = beam_inward(cross(c0, c1), centre);
  b.plane1 = beam_inward(cross(c1, c2), centre);
  b.plane2 = beam_inward(cross(c2, c3), centre);
  b.plane3 = beam_inward(cross(c3, c0), centre);
  vec3 right = vec3(f.cam_right.x, f.cam_right.y, f.cam_right.z);
  vec3 up = vec3(f.cam_up.x, f.cam_up.y, f.cam_up.z);
  vec3 forward = vec3(f.cam_forward.x, f.cam_forward.y, f.cam_forward.z);
  // Right and up drop out of dot(ray, m): every ray has dot(d, m) = dot(forward, m).
  vec3 m = cross(right, up);
  b.depth_axis = m / dot(forward, m);
  b.t_min = f.cam_origin.w;
  b.t_max = f.cam_forward.w;
  b.lod_cone = f.cam_right.w;
  b.footprint = max(length(right) * (x1 - x0), length(up) * (y0 - y1));
  b.first_child = (centre.x < 0.0f ? 1 : 0) | (centre.y < 0.0f ? 2 : 0) | (centre.z < 0.0f ? 4 : 0);
  b.corner0 = c0;
  b.corner1 = c1;
  b.corner2 = c2;
  b.corner3 = c3;
  return b;
}

// False when the box [lo, hi] is wholly outside the plane (with slack).
OCTARAY_FN bool beam_inside_plane(vec3 n, vec3 origin, vec3 lo, vec3 hi) {
  vec3 p = vec3(n.x >= 0.0f ? hi.x : lo.x, n.y >= 0.0f ? hi.y : lo.y, n.z >= 0.0f ? hi.z : lo.z);
  vec3 d = p - origin;
  float slack = 1.0e-5f * (abs(n.x) + abs(n.y) + abs(n.z)) * (abs(d.x) + abs(d.y) + abs(d.z) + 1.0f);
  return dot(n, d) >= -slack;
}

// Does any child slot of `block` lie in the cube (lo, log2), which is
// `sub` octree levels below its node (0 < sub < bits)?
OCTARAY_FN bool beam_occupied(NodeBuf buf, uint block, int bits, ivec3 lo, int log2, int sub) {
  int child_log2 = log2 - (bits - sub);
  int n = 1 << (bits - sub);
  for (int z = 0; z < n; ++z) {
    for (int y = 0; y < n; ++y) {
      for (int x = 0; x < n; ++x) {
        ivec3 c = lo + ivec3(x, y, z) * (1 << child_log2);
        uint slot = svo_child_slot(c, child_log2, bits);
        if (((svo_solid_word(buf, block, bits, slot >> 5u) >> (slot & 31u)) & 1u) != 0u) return true;
      }
    }
  }
  return false;
}

// What to do with the cube (lo, log2): a real node (sub 0, with its payload
// and child block) or `sub` octree levels inside the node of `block`.
OCTARAY_FN BeamVisit beam_visit(NodeBuf buf, SvoInfo svo, BeamFrustum b, ivec3 lo, int log2, int level, int sub,
                                uint payload, uint block, float best) {
  BeamVisit v;
  v.action = 0;
  v.t_near = 0.0f;
  int grid = 1 << svo.depth;
  if (lo.x >= grid || lo.y >= grid || lo.z >= grid) return v;
  int edge = 1 << log2;
  vec3 blo = vec3(lo);
  vec3 bhi = vec3(min(lo + ivec3(edge), ivec3(grid)));
  if (!beam_inside_plane(b.plane0, b.origin, blo, bhi) || !beam_inside_plane(b.plane1, b.origin, blo, bhi) ||
      !beam_inside_plane(b.plane2, b.origin, blo, bhi) || !beam_inside_plane(b.plane3, b.origin, blo, bhi)) {
    return v;
  }
  vec3 a = b.depth_axis;
  vec3 near_corner = vec3(a.x >= 0.0f ? blo.x : bhi.x, a.y >= 0.0f ? blo.y : bhi.y, a.z >= 0.0f ? blo.z : bhi.z);
  vec3 far_corner = vec3(a.x >= 0.0f ? bhi.x : blo.x, a.y >= 0.0f ? bhi.y : blo.y, a.z >= 0.0f ? bhi.z : blo.z);
  float t_near = dot(near_corner - b.origin, a);
  float t_far = dot(far_corner - b.origin, a);
  float slack = 1.0e-5f * (abs(t_near) + abs(t_far)) + 1.0e-30f;
  t_near -= slack;
  t_far += slack;
  if (t_far < b.t_min || t_near > b.t_max || t_near >= best) return v;
  v.t_near = t_near;
  if (sub == 0) {
    if (block == OCTARAY_LEAF || level >= svo.levels) {
      v.action = payload != 0u ? 1 : 0;
      return v;
    }
    if (float(edge) < b.lod_cone * t_far) {
      v.action = 1;
      return v;
    }
  } else if (!beam_occupied(buf, block, svo.bits, lo, log2, sub)) {
    return v;
  }
  v.action = float(edge) <= b.footprint * max(t_near, b.t_min) ? 1 : 2;
  return v;
}

OCTARAY_FN BeamResult beam_trace(NodeBuf buf, SvoInfo svo, BeamFrustum b, int max_steps) {
  BeamResult r;
  r.t_start = b.t_min;
  r.steps = 1;
  float best = 3.0e38f;
  ivec3 s_lo[OCTARAY_BEAM_STACK];
  int s_log2[OCTARAY_BEAM_STACK];
  int s_level[OCTARAY_BEAM_STACK];
  int s_sub[OCTARAY_BEAM_STACK];
  uint s_block[OCTARAY_BEAM_STACK];
  int s_next[OCTARAY_BEAM_STACK];
  int sp = -1;
  int root_log2 = svo.levels * svo.bits;
  BeamVisit v = beam_visit(buf, svo, b, ivec3(0), root_log2, 0, 0, svo.root_payload, svo.root_child, best);
  if (v.action == 1) best = v.t_near;
  if (v.action == 2) {
    sp = 0;
    s_lo[0] = ivec3(0);
    s_log2[0] = root_log2;
    s_level[0] = 0;
    s_sub[0] = 0;
    s_block[0] = svo.root_child;
    s_next[0] = 0;
  }
  while (sp >= 0) {
    if (s_next[sp] == 8) {
      sp -= 1;
      continue;
    }
    if (r.steps >= max_steps) return r;  // gave up: t_start stays t_min
    int i = s_next[sp] ^ b.first_child;
    s_next[sp] += 1;
    int log2 = s_log2[sp] - 1;
    ivec3 lo = s_lo[sp] + ivec3(i & 1, (i >> 1) & 1, (i >> 2) & 1) * (1 << log2);
    int level = s_level[sp];
    int sub = s_sub[sp] + 1;
    uint block = s_block[sp];
    uint payload = 0u;
    if (sub == svo.bits) {  // a real child of the node
      uvec2 node = svo_child_at(buf, svo, block, svo_child_slot(lo, log2, svo.bits));
      if (node.x == 0u) continue;
      level += 1;
      sub = 0;
      payload = node.x;
      block = node.y;
    }
    r.steps += 1;
    v = beam_visit(buf, svo, b, lo, log2, level, sub, payload, block, best);
    if (v.action == 1) {
      best = min(best, v.t_near);
    } else if (v.action == 2) {
      if (sp + 1 >= OCTARAY_BEAM_STACK) return r;
      sp += 1;
      s_lo[sp] = lo;
      s_log2[sp] = log2;
      s_level[sp] = level;
      s_sub[sp] = sub;
      s_block[sp] = block;
      s_next[sp] = 0;
    }
  }
  // Start a little before the nearest candidate (a ray entering it at
  // exactly `best` must still enter it through its face); nothing in the
  // pyramid at all: the rays miss, start at the far plane.
  if (best >= 3.0e38f) {
    r.t_start = b.t_max;
  } else {
    r.t_start = max(b.t_min, best - abs(best) * (1.0f / 1024.0f) - 1.0e-30f);
  }
  return r;
}

// Where the tile's rays may start below the root (svo_trace_from): the
// deepest node that holds the pyramid's whole cross-section at view depth
// t (a box around its four corners, widened by a rounding slack), with the
// chain of words down to it. Not below a node too small for the LOD cone at
// t (no ray could start in its child); the root where the section leaves
// the grid or t is past the far plane. Each ray still checks that its first
// cell lies in the node, so the choice affects only how many iterations a
// ray takes, never what it hits.
OCTARAY_FN TraceStart beam_start_node(NodeBuf buf, SvoInfo svo, BeamFrustum b, float t) {
  TraceStart s;
  s.level = 0;
  s.lo = ivec3(0);
  s.chain[0] = uvec2(svo.root_payload, svo.root_child);
  if (!(t < b.t_max)) return s;
  vec3 p0 = b.origin + b.corner0 * t;
  vec3 p1 = b.origin + b.corner1 * t;
  vec3 p2 = b.origin + b.corner2 * t;
  vec3 p3 = b.origin + b.corner3 * t;
  vec3 lo = min(min(p0, p1), min(p2, p3));
  vec3 hi = max(max(p0, p1), max(p2, p3));
  float grid = float(1 << svo.depth);
  ivec3 cell_lo = ivec3(0);
  ivec3 cell_hi = ivec3(0);
  for (int a = 0; a < 3; ++a) {
    float slack = 1.0e-4f * (abs(lo[a]) + abs(hi[a])) + 1.0e-3f;
    float l = lo[a] - slack;
    float h = hi[a] + slack;
    if (!(l >= 0.0f && h < grid)) return s;
    cell_lo[a] = int(l);
    cell_hi[a] = int(h);
  }
  while (s.level < svo.levels) {
    uint block = s.chain[s.level].y;
    if (block == OCTARAY_LEAF) break;
    int node_log2 = svo_node_log2(svo, s.level);
    if (float(1 << node_log2) < b.lod_cone * t) break;
    int child_log2 = node_log2 - svo.bits;
    bool one_child = true;
    for (int a = 0; a < 3; ++a) one_child = one_child && (cell_lo[a] >> child_log2) == (cell_hi[a] >> child_log2);
    if (!one_child) break;
    uvec2 node = svo_child_at(buf, svo, block, svo_child_slot(cell_lo, child_log2, svo.bits));
    if (node.x == 0u) break;
    s.level += 1;
    s.chain[s.level] = node;
    s.lo = cell_lo & ivec3(~((1 << child_log2) - 1));
  }
  return s;
}

#endif  // OCTARAY_BEAM_GLSL
