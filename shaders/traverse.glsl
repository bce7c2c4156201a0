// octaray SVO traversal: the one ray caster, shared by the CPU reference
// (runtime/src/cpu_shader.hpp includes it as C++) and the GPU compute
// shaders. It is written in the common subset of GLSL 4.50 and C++20 with
// GLM: no swizzles, float literals with an f suffix,
// OCTARAY_FN before each function (C++: inline), node words read through
// svo_word(buf, i), which the including side defines (bounds-checked on both).
//
// Rounding is part of the algorithm: every ray-plane parameter is
// (plane - origin) * inverse_direction, and ties between axes go to the
// lowest axis, exactly as a voxel DDA steps; positions are re-derived from
// the ray each step (never accumulated), and integer cells decide what is
// visited, so no ray leaks through a closed surface at any depth.
#ifndef OCTARAY_TRAVERSE_GLSL
#define OCTARAY_TRAVERSE_GLSL

// The tree as the traversal sees it (the header of the node buffer).
struct SvoInfo {
  uint root_payload;
  uint root_child;
  uint interior;  // payload of hidden children (layout.h)
  int levels;  // tree levels below the root
  int bits;    // bits per axis per level: 1, 2, 3 (branching 8, 64, 512)
  int depth;   // 2^depth finest voxels per axis
};

// A ray in grid space (units of finest voxels, the grid is [0, 2^depth)^3).
struct TraceRay {
  vec3 origin;
  vec3 dir;        // need not be unit length: t is in units of |dir|
  float t_min;     // the ray starts here (e.g. the camera's near distance)
  float t_max;
  float lod_cone;  // stop at nodes smaller than lod_cone * t voxels; 0 = off
  int max_iterations;
};

struct TraceHit {
  bool hit;
  uint payload;    // the hit node's payload (an average for inner nodes)
  float t;         // where the ray enters the hit node; t_max on a miss
  ivec3 cell;      // finest voxel where the ray enters the hit node
  int level;       // tree level of the hit node (0 = root)
  int node_log2;   // log2 of the hit node's edge in voxels
  int face;        // axis of the face entered through; -1: started inside
  int iterations;  // loop steps: one per level descended or node left
  bool lod_cut;    // the hit node is an inner node cut by the LOD cone (not a leaf)
};

// Log2 of the edge (in voxels) of a node at `level`.
OCTARAY_FN int svo_node_log2(SvoInfo svo, int level) { return (svo.levels - level) * svo.bits; }

// Slot of the child of a node containing `cell`; children have edge 2^child_log2.
OCTARAY_FN uint svo_child_slot(ivec3 cell, int child_log2, int bits) {
  uvec3 sub = (uvec3(cell) >> uint(child_log2)) & uvec3(uint((1 << bits) - 1));
  return sub.x | (sub.y << uint(bits)) | (sub.z << uint(2 * bits));
}

// Child `slot` of the node whose child value is `child` (layout.h): its
// (payload, child value); payload 0 when the child is empty.
OCTARAY_FN uvec2 svo_child_at(NodeBuf buf, SvoInfo svo, uint child, uint slot) {
  uint bit = slot & 31u;
  uint below = (1u << bit) - 1u;
  uint a;
  uint b;
  uint block;
  uint rank_b = 0u;      // b bits in the mask words before this one
  uint rank_inner = 0u;  // payload words, and a & b bits in the mask words before this one
  if (svo.bits == 1) {
    uint word = svo_word(buf, child);
    a = word & 0xFFu;
    b = (word >> 8u) & 0xFFu;
    uint link = word >> 16u;
    block = link <= OCTARAY_FAR_LINK ? child - link : svo_word(buf, child + (link - OCTARAY_FAR_LINK));
    rank_inner = uint(bitCount(b));
  } else if (svo.bits == 2) {
    uint w = slot >> 5u;
    block = child;
    uint a0 = svo_word(buf, block);
    uint b0 = svo_word(buf, block + 2u);
    uint b1 = svo_word(buf, block + 3u);
    a = w == 1u ? svo_word(buf, block + 1u) : a0;
    b = w == 1u ? b1 : b0;
    rank_b = w == 1u ? uint(bitCount(b0)) : 0u;
    rank_inner = uint(bitCount(b0) + bitCount(b1)) + (w == 1u ? uint(bitCount(a0 & b0)) : 0u);
  } else {
    uint w = slot >> 5u;
    block = child;
    a = svo_word(buf, block + w);
    b = svo_word(buf, block + 16u + w);
    uint shift = (w & 1u) * 16u;
    rank_b = (svo_word(buf, block + 32u + (w >> 1u)) >> shift) & 0xFFFFu;
    rank_inner = (svo_word(buf, block + 40u + (w >> 1u)) >> shift) & 0xFFFFu;
  }
  if ((((a | b) >> bit) & 1u) == 0u) return uvec2(0u, OCTARAY_LEAF);
  if (((b >> bit) & 1u) == 0u) return uvec2(svo.interior, OCTARAY_LEAF);
  uint first = block + OCTARAY_BLOCK_HEADER_WORDS(svo.bits);
  uint payload = svo_word(buf, first + rank_b + uint(bitCount(b & below)));
  if (((a >> bit) & 1u) == 0u) return uvec2(payload, OCTARAY_LEAF);
  uint at = first + rank_inner + uint(bitCount(a & b & below));
  if (svo.bits == 1) return uvec2(payload, at);
  return uvec2(payload, svo_word(buf, at));
}

// A child is solid where either mask has its bit: mask word w read as a | b.
OCTARAY_FN uint svo_solid_word(NodeBuf buf, uint block, int bits, uint w) {
  uint n = OCTARAY_MASK_WORDS(bits);
  return svo_word(buf, block + w) | svo_word(buf, block + n + w);
}

// Log2 of the largest aligned cube inside a node of `block` that holds `cell`
// and none of its children, given that the child slot holding `cell` (edge
// 2^child_log2) is empty: a 64- or 512-wide node's masks are read as octree
// levels, so a ray leaves empty space inside a wide node in octree-sized
// steps rather than one child at a time.
OCTARAY_FN int svo_empty_log2(NodeBuf buf, uint block, int bits, ivec3 cell, int child_log2) {
  if (bits == 1) return child_log2;
  uint sx = uint(cell.x >> child_log2) & uint((1 << bits) - 1);
  uint sy = uint(cell.y >> child_log2) & uint((1 << bits) - 1);
  uint sz = uint(cell.z >> child_log2) & uint((1 << bits) - 1);
  if (bits == 2) {
    // slot = x | y << 2 | z << 4; word z >> 1 holds x, y and z & 1.
    uint group = 0x00330033u << ((sx & 2u) + 4u * (sy & 2u));
    if ((svo_solid_word(buf, block, bits, sz >> 1u) & group) != 0u) return child_log2;
    return child_log2 + 1;
  }
  // bits 3: slot = x | y << 3 | z << 6; word (y >> 2) | z << 1 holds x and y & 3.
  uint w = (sy >> 2u) | ((sz & 6u) << 1u);
  uint pair = 0x303u << ((sx & 6u) + 8u * (sy & 2u));
  if (((svo_solid_word(buf, block, bits, w) | svo_solid_word(buf, block, bits, w + 2u)) & pair) != 0u) return child_log2;
  uint quad = 0x0F0F0F0Fu << (sx & 4u);
  uint w4 = (sy >> 2u) | ((sz & 4u) << 1u);
  uint any = svo_solid_word(buf, block, bits, w4) | svo_solid_word(buf, block, bits, w4 + 2u) |
             svo_solid_word(buf, block, bits, w4 + 4u) | svo_solid_word(buf, block, bits, w4 + 6u);
  return (any & quad) != 0u ? child_log2 + 1 : child_log2 + 2;
}

// 1/d per axis without infinities: a zero component becomes 1e-20 (the ray
// then moves by less than a rounding step per voxel along that axis).
OCTARAY_FN vec3 svo_inverse_dir(vec3 d) {
  vec3 inv = vec3(0.0f);
  for (int a = 0; a < 3; ++a) {
    float m = max(abs(d[a]), 1e-20f);
    inv[a] = (d[a] < 0.0f ? -1.0f : 1.0f) / m;
  }
  return inv;
}

// Has the ray crossed a plane reached at t_plane by the time t_now? Ties
// count for axes below `first_axis` only: a DDA steps the lowest axis first.
OCTARAY_FN bool svo_crossed(float t_plane, float t_now, int axis, int first_axis) {
  return t_plane < t_now || (t_plane == t_now && axis < first_axis);
}

// The ray's cell on one axis at t_now, within [lo, hi): floor() of the
// position, corrected by one where rounding put it across a plane.
OCTARAY_FN int svo_settle_axis(float o, float d, float inv, float t_now, int axis, int first_axis, int lo, int hi) {
  OCTARAY_PRECISE float p = o + d * t_now;
  // Clamped first: from a distant origin p may lie far outside the int
  // range (int() of it is undefined in C++); the cell is clamped anyway.
  p = clamp(p, float(lo), float(hi));
  int c = int(p);  // floor() without a library call: p >= lo >= 0
  if (float(c) > p) c -= 1;
  c = clamp(c, lo, hi - 1);
  if (inv > 0.0f) {
    if (c > lo && !svo_crossed((float(c) - o) * inv, t_now, axis, first_axis)) {
      c -= 1;
    } else if (c < hi - 1 && svo_crossed((float(c + 1) - o) * inv, t_now, axis, first_axis)) {
      c += 1;
    }
  } else {
    if (c < hi - 1 && !svo_crossed((float(c + 1) - o) * inv, t_now, axis, first_axis)) {
      c += 1;
    } else if (c > lo && svo_crossed((float(c) - o) * inv, t_now, axis, first_axis)) {
      c -= 1;
    }
  }
  return c;
}

// A node below the root where rays may start (the beam pre-pass finds one
// per screen tile), with the stack the traversal would hold there: the
// (payload, child) words of it and each of its ancestors.
struct TraceStart {
  int level;  // 0: start at the root
  ivec3 lo;   // the node's lowest finest voxel
  uvec2 chain[OCTARAY_MAX_LEVELS + 1];  // chain[k]: the ancestor at level k (chain[level]: the node)
};

// The record of a ray that meets nothing before t_max.
OCTARAY_FN TraceHit svo_miss(float t_max) {
  TraceHit h;
  h.hit = false;
  h.payload = 0u;
  h.t = t_max;
  h.cell = ivec3(0);
  h.level = 0;
  h.node_log2 = 0;
  h.face = -1;
  h.iterations = 0;
  h.lod_cut = false;
  return h;
}

// The traversal from `start` where the ray's first cell lies in that node
// and the node's parent is not LOD-cut there (so the traversal from the root
// would pass through it), else from the root: the same hit either way (t,
// cell, face, payload), in fewer iterations.
OCTARAY_FN TraceHit svo_trace_from(NodeBuf buf, SvoInfo svo, TraceRay ray, TraceStart start) {
  TraceHit h = svo_miss(ray.t_max);

  int grid = 1 << svo.depth;
  vec3 o = ray.origin;
  vec3 inv = svo_inverse_dir(ray.dir);

  // Clip to the grid box; remember the axis of the entry face.
  float t_enter = -3.0e38f;
  float t_exit = 3.0e38f;
  int entry_axis = -1;
  for (int a = 0; a < 3; ++a) {
    OCTARAY_PRECISE float t0 = (0.0f - o[a]) * inv[a];
    OCTARAY_PRECISE float t1 = (float(grid) - o[a]) * inv[a];
    float t_lo = min(t0, t1);
    if (t_lo > t_enter) {
      t_enter = t_lo;
      entry_axis = a;
    }
    t_exit = min(t_exit, max(t0, t1));
  }
  if (t_enter < ray.t_min) {
    t_enter = ray.t_min;
    entry_axis = -1;
  }
  float t_end = min(t_exit, ray.t_max);
  if (t_enter > t_end) return h;

  ivec3 cell = ivec3(0);
  for (int a = 0; a < 3; ++a) {
    if (a == entry_axis) {
      cell[a] = inv[a] > 0.0f ? 0 : grid - 1;
    } else {
      cell[a] = svo_settle_axis(o[a], ray.dir[a], inv[a], t_enter, a, entry_axis < 0 ? 3 : entry_axis, 0, grid);
    }
  }

  // The ancestors of the current node: stack[level] is the node at level.
  uint stack_payload[OCTARAY_MAX_LEVELS + 1];
  uint stack_child[OCTARAY_MAX_LEVELS + 1];
  stack_payload[0] = svo.root_payload;
  stack_child[0] = svo.root_child;
  int level = 0;
  float t = t_enter;
  int face = entry_axis;
  if (start.level > 0 && start.level <= svo.levels) {
    int edge = 1 << svo_node_log2(svo, start.level);
    bool inside = true;
    for (int a = 0; a < 3; ++a) inside = inside && cell[a] >= start.lo[a] && cell[a] < start.lo[a] + edge;
    bool parent_kept = !(float(1 << svo_node_log2(svo, start.level - 1)) < ray.lod_cone * t);
    if (inside && parent_kept) {
      for (int k = 1; k <= start.level; ++k) {
        stack_payload[k] = start.chain[k].x;
        stack_child[k] = start.chain[k].y;
      }
      level = start.level;
    }
  }

  while (h.iterations < ray.max_iterations) {
    h.iterations += 1;
    int node_log2 = svo_node_log2(svo, level);
    uint payload = stack_payload[level];
    uint child = stack_child[level];
    int exit_log2 = node_log2;
    bool is_leaf = child == OCTARAY_LEAF || level >= svo.levels;
    if ((is_leaf && payload != 0u) || (!is_leaf && float(1 << node_log2) < ray.lod_cone * t)) {
      h.hit = true;
      h.payload = payload;
      h.t = t;
      h.cell = cell;
      h.level = level;
      h.node_log2 = node_log2;
      h.face = face;
      h.lod_cut = !is_leaf;
      return h;
    }
    if (!is_leaf) {
      int child_log2 = node_log2 - svo.bits;
      uvec2 next_node = svo_child_at(buf, svo, child, svo_child_slot(cell, child_log2, svo.bits));
      if (next_node.x != 0u) {
        level += 1;
        stack_payload[level] = next_node.x;
        stack_child[level] = next_node.y;
        continue;
      }
      // An empty child: skip its cube, or the larger empty cube around it.
      exit_log2 = svo_empty_log2(buf, child, svo.bits, cell, child_log2);
    }

    // Leave the empty cube [lo, hi) that holds `cell` (axes written out:
    // this is the hot path of every ray).
    ivec3 lo = cell & ivec3(~((1 << exit_log2) - 1));
    ivec3 hi = lo + ivec3(1 << exit_log2);
    OCTARAY_PRECISE float tx = ((inv.x > 0.0f ? float(hi.x) : float(lo.x)) - o.x) * inv.x;
    OCTARAY_PRECISE float ty = ((inv.y > 0.0f ? float(hi.y) : float(lo.y)) - o.y) * inv.y;
    OCTARAY_PRECISE float tz = ((inv.z > 0.0f ? float(hi.z) : float(lo.z)) - o.z) * inv.z;
    int axis = 0;
    float t_next = tx;
    if (ty < t_next) {
      t_next = ty;
      axis = 1;
    }
    if (tz < t_next) {
      t_next = tz;
      axis = 2;
    }
    if (t_next > t_end) return h;
    ivec3 next;
    next.x = axis == 0 ? (inv.x > 0.0f ? hi.x : lo.x - 1)
                       : svo_settle_axis(o.x, ray.dir.x, inv.x, t_next, 0, axis, lo.x, hi.x);
    next.y = axis == 1 ? (inv.y > 0.0f ? hi.y : lo.y - 1)
                       : svo_settle_axis(o.y, ray.dir.y, inv.y, t_next, 1, axis, lo.y, hi.y);
    next.z = axis == 2 ? (inv.z > 0.0f ? hi.z : lo.z - 1)
                       : svo_settle_axis(o.z, ray.dir.z, inv.z, t_next, 2, axis, lo.z, hi.z);
    if (next[axis] < 0 || next[axis] >= grid) return h;

    // Re-enter from the deepest common ancestor of the old and new cells:
    // the highest differing bit says how large a node holds them both.
    // ceil((top + 1) / bits) by a multiply: exact for top < 120.
    int top = findMSB((next.x ^ cell.x) | (next.y ^ cell.y) | (next.z ^ cell.z));
    int per_bits = svo.bits == 1 ? 256 : (svo.bits == 2 ? 128 : 86);
    level = min(level, svo.levels - (((top + svo.bits) * per_bits) >> 8));
    cell = next;
    t = max(t, t_next);
    face = axis;
  }
  return h;  // iteration bound reached: reported as a miss
}

OCTARAY_FN TraceHit svo_trace(NodeBuf buf, SvoInfo svo, TraceRay ray) {
  TraceStart root OCTARAY_ZERO_INIT;  // level 0: the chain is not read (C++ copies it: initialised)
  root.level = 0;
  root.lo = ivec3(0);
  return svo_trace_from(buf, svo, ray, root);
}

#endif  // OCTARAY_TRAVERSE_GLSL
