// octaray: one pixel of a world of instances, shared by the CPU reference
// (runtime/src/world_raycaster.cpp) and world_raycast.comp. Each instance
// carries the frame as its own volume's grid sees it, so its primary ray is
// exactly the one a single-volume render of it with that transform casts;
// the nearest hit over instances wins (t is view depth for all of them).
//
// The including side includes instance.glsl, then defines WorldBuf and
//   InstanceParams world_instance(WorldBuf w, int i)   draw-list entry i
//   FrameParams world_frame(WorldBuf w, int i)          its frame
//   InstanceCull world_cull(WorldBuf w, int i)          its screen and world bounds
//   vec4 world_box_lo(WorldBuf w, int i), world_box_hi  its occupied cells
//   NodeBuf world_nodes(WorldBuf w, int i)             its volume's words
//   uint world_tiles(WorldBuf w, uint k)               the tile lists (below)
// The tile lists: per OCTARAY_WORLD_TILE-pixel square (row major), the
// draw-list entries whose rectangle meets it, in draw-list order: words
// [world_tiles(t), world_tiles(t + 1)) of the same array. Entries come
// sorted by bound, so a pixel stops at the first that cannot be nearer than
// what it has found.
#ifndef OCTARAY_WORLD_GLSL
#define OCTARAY_WORLD_GLSL

struct WorldPixel {
  TraceRay ray;    // the winning instance's ray (grid space)
  TraceHit hit;
  vec3 color;
  int draw;        // draw-list index of the instance hit, -1 on a miss
  int rays;        // rays cast: 1 primary (if any instance was traced) + 1 shadow
  int iterations;  // loop steps over every instance traced
};

// The shadow ray of a hit in instance `winner`, carried into instance `i`.
OCTARAY_FN TraceRay world_shadow_ray(InstanceParams winner, InstanceParams p, TraceRay s) {
  vec4 o = winner.world_from_grid * vec4(s.origin.x, s.origin.y, s.origin.z, 1.0f);
  vec4 g = p.grid_from_world * o;
  TraceRay r = s;
  r.origin = vec3(g.x, g.y, g.z);
  r.dir = vec3(p.f.sun_dir.x, p.f.sun_dir.y, p.f.sun_dir.z);
  r.lod_cone = p.f.cam_right.w;
  return r;
}

// Narrows a primary ray to the occupied cells [lo, hi) of its volume
// (t_min > t_max when it misses them). It starts 1/1024 of the entry depth before
// them (outside every solid node, so the traversal finds the same first
// hit, as after the beam pre-pass) and ends as far past their exit.
OCTARAY_FN TraceRay world_clip_occupied(TraceRay r, vec4 lo, vec4 hi) {
  vec3 inv = svo_inverse_dir(r.dir);
  float t_in = -3.0e38f;
  float t_out = 3.0e38f;
  for (int a = 0; a < 3; ++a) {
    float t0 = (lo[a] - r.origin[a]) * inv[a];
    float t1 = (hi[a] - r.origin[a]) * inv[a];
    t_in = max(t_in, min(t0, t1));
    t_out = min(t_out, max(t0, t1));
  }
  t_out = t_out + abs(t_out) * (1.0f / 1024.0f);
  if (!(t_in <= t_out)) {
    r.t_min = 1.0f;
    r.t_max = 0.0f;
    return r;
  }
  r.t_min = max(r.t_min, t_in - abs(t_in) * (1.0f / 1024.0f));
  r.t_max = min(r.t_max, t_out);
  return r;
}

// `world_f`: the frame in world space (for the sky); `count`: draw-list size.
OCTARAY_FN WorldPixel world_render_pixel(WorldBuf w, int count, FrameParams world_f, ivec2 px) {
  WorldPixel o;
  o.ray = frame_camera_ray(world_f, px);
  o.hit = svo_miss(o.ray.t_max);
  o.draw = -1;
  o.rays = 0;
  o.iterations = 0;
  float best = o.ray.t_max;
  TraceRay camera_ray = o.ray;  // world space (o.ray becomes the winner's grid ray)
  vec3 inv = svo_inverse_dir(camera_ray.dir);
  int tiles_x = (world_f.image.x + OCTARAY_WORLD_TILE - 1) / OCTARAY_WORLD_TILE;
  uint tile = uint((px.y / OCTARAY_WORLD_TILE) * tiles_x + px.x / OCTARAY_WORLD_TILE);
  uint end = world_tiles(w, tile + 1u);
  for (uint k = world_tiles(w, tile); k < end; ++k) {
    int i = int(world_tiles(w, k));
    InstanceCull c = world_cull(w, i);
    if (!(c.lo.w < best)) break;
    if (px.x < c.rect.x || px.x >= c.rect.z || px.y < c.rect.y || px.y >= c.rect.w) continue;
    // The camera ray (t is view depth in world space too) against the box.
    float t_in = camera_ray.t_min;
    float t_out = best;
    for (int a = 0; a < 3; ++a) {
      float t0 = (c.lo[a] - camera_ray.origin[a]) * inv[a];
      float t1 = (c.hi[a] - camera_ray.origin[a]) * inv[a];
      t_in = max(t_in, min(t0, t1));
      t_out = min(t_out, max(t0, t1));
    }
    if (!(t_in <= t_out)) continue;
    FrameParams f = world_frame(w, i);
    TraceRay r = frame_camera_ray(f, px);
    r.t_max = min(r.t_max, best);
    r = world_clip_occupied(r, world_box_lo(w, i), world_box_hi(w, i));
    if (!(r.t_min <= r.t_max)) continue;
    TraceHit h = svo_trace(world_nodes(w, i), frame_svo(f), r);
    o.rays = 1;
    o.iterations += h.iterations;
    if (h.hit && h.t < best) {
      best = h.t;
      o.hit = h;
      o.ray = r;
      o.draw = i;
    }
  }
  o.hit.iterations = o.iterations;
  if (o.draw < 0) {
    o.color = shade_pixel(world_f, o.hit, o.ray, 1.0f);
    return o;
  }
  InstanceParams winner = world_instance(w, o.draw);
  float sun_visible = 1.0f;
  vec3 sun = vec3(winner.f.sun_dir.x, winner.f.sun_dir.y, winner.f.sun_dir.z);
  if (winner.f.svo_grid.y != 0 && winner.f.image.z == OCTARAY_MODE_SHADED && shade_faces_sun(o.hit, o.ray, sun)) {
    TraceRay s = shade_shadow_ray(o.hit, o.ray, sun);
    o.rays += 1;
    for (int i = 0; i < count && sun_visible > 0.0f; ++i) {
      TraceRay si = i == o.draw ? s : world_shadow_ray(winner, world_instance(w, i), s);
      if (svo_trace(world_nodes(w, i), frame_svo(world_instance(w, i).f), si).hit) sun_visible = 0.0f;
    }
  }
  o.color = shade_pixel(winner.f, o.hit, o.ray, sun_visible);
  return o;
}

#endif  // OCTARAY_WORLD_GLSL
