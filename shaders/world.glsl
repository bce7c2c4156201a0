// octaray: one pixel of a world of instances, shared by the CPU reference
// (runtime/src/world_raycaster.cpp) and world_raycast.comp. Each instance
// carries the frame as its own volume's grid sees it, so its primary ray is
// exactly the one a single-volume render of it with that transform casts;
// the nearest hit over instances wins (t is view depth for all of them).
//
// The including side includes instance.glsl, then defines WorldBuf and
//   InstanceParams world_instance(WorldBuf w, int i)   draw-list entry i
//   FrameParams world_frame(WorldBuf w, int i)          its frame
//   ivec4 world_rect(WorldBuf w, int i)                 its screen rectangle
//   float world_bound(WorldBuf w, int i)                its view-depth bound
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

// `world_f`: the frame in world space (for the sky); `count`: draw-list size.
OCTARAY_FN WorldPixel world_render_pixel(WorldBuf w, int count, FrameParams world_f, ivec2 px) {
  WorldPixel o;
  o.ray = frame_camera_ray(world_f, px);
  o.hit = svo_miss(o.ray.t_max);
  o.draw = -1;
  o.rays = 0;
  o.iterations = 0;
  float best = o.ray.t_max;
  int tiles_x = (world_f.image.x + OCTARAY_WORLD_TILE - 1) / OCTARAY_WORLD_TILE;
  uint tile = uint((px.y / OCTARAY_WORLD_TILE) * tiles_x + px.x / OCTARAY_WORLD_TILE);
  uint end = world_tiles(w, tile + 1u);
  for (uint k = world_tiles(w, tile); k < end; ++k) {
    int i = int(world_tiles(w, k));
    if (!(world_bound(w, i) < best)) break;
    ivec4 rect = world_rect(w, i);
    if (px.x < rect.x || px.x >= rect.z || px.y < rect.y || px.y >= rect.w) continue;
    FrameParams f = world_frame(w, i);
    TraceRay r = frame_camera_ray(f, px);
    r.t_max = min(r.t_max, best);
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
  if (winner.f.svo_grid.y != 0 && winner.f.image.z == OCTARAY_MODE_SHADED && dot(shade_normal(o.hit, o.ray), sun) > 0.0f) {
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
