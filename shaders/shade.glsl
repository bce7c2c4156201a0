// octaray shading of a traversal result (all render modes), shared by C++
// and GLSL. Colours are linear; the caller encodes for display.
#ifndef OCTARAY_SHADE_GLSL
#define OCTARAY_SHADE_GLSL

const float k_pi = 3.14159265358979f;

// Normal the hit shades with: the payload's, else the entered face's, else
// facing the ray (a ray that started inside a solid).
OCTARAY_FN vec3 shade_normal(TraceHit h, TraceRay r) {
  vec3 n = octahedral_normal(h.payload & OCTARAY_NORMAL_MASK);
  if (n.x != 0.0f || n.y != 0.0f || n.z != 0.0f) return n;
  if (h.face >= 0) {
    vec3 f = vec3(0.0f);
    f[h.face] = r.dir[h.face] > 0.0f ? -1.0f : 1.0f;
    return f;
  }
  return -normalize(r.dir);
}

// Does the shading normal face the sun (so that a shadow ray can matter)?
// The sign of its dot product with the sun, from the normal's direction
// before normalize() (which scales it by a positive factor) and written out
// unfused: the CPU and the GPU decide every pixel alike.
OCTARAY_FN bool shade_faces_sun(TraceHit h, TraceRay r, vec3 sun) {
  vec3 n = octahedral_direction(h.payload & OCTARAY_NORMAL_MASK);
  if (n.x == 0.0f && n.y == 0.0f && n.z == 0.0f) {
    if (h.face >= 0) {
      n[h.face] = r.dir[h.face] > 0.0f ? -1.0f : 1.0f;
    } else {
      n = -r.dir;
    }
  }
  OCTARAY_PRECISE float d = n.x * sun.x + n.y * sun.y + n.z * sun.z;
  return d > 0.0f;
}

// The shadow ray of a hit: from the centre of the face the ray entered the
// hit node through (the entry point where the ray started inside), nudged
// back into the empty cell the primary ray came from and lifted 1.5 node
// edges along the shading normal, so neither the voxel staircase of a
// smooth surface nor the finer voxels inside a LOD node shadow the hit
// itself. From the face centre, the sun's visibility is one per node face:
// the same for every ray that enters there, which lets reprojection reuse
// it exactly.
OCTARAY_FN TraceRay shade_shadow_ray(TraceHit h, TraceRay r, vec3 sun_dir) {
  vec3 p = r.origin + r.dir * h.t;
  if (h.face >= 0) {
    int size = 1 << h.node_log2;
    ivec3 lo = h.cell & ivec3(~(size - 1));
    p = vec3(lo) + vec3(0.5f * float(size));
    p[h.face] = float(r.dir[h.face] > 0.0f ? lo[h.face] : lo[h.face] + size);
    float nudge = 1.0f / 64.0f + max(max(abs(p.x), abs(p.y)), abs(p.z)) * 2.0e-6f;
    p[h.face] += r.dir[h.face] > 0.0f ? -nudge : nudge;
  }
  p = p + shade_normal(h, r) * (1.5f * float(1 << h.node_log2));
  TraceRay s;
  s.origin = p;
  s.dir = sun_dir;
  s.t_min = 0.0f;
  s.t_max = 3.0e38f;
  s.lod_cone = r.lod_cone;
  s.max_iterations = r.max_iterations;
  return s;
}

OCTARAY_FN vec3 shade_sky(vec3 dir) {
  float up = normalize(dir).y;
  return mix(vec3(0.60f, 0.66f, 0.74f), vec3(0.22f, 0.36f, 0.62f), clamp(up, 0.0f, 1.0f));
}

// Cook-Torrance (GGX, Smith-Schlick, Schlick Fresnel) for one sun + ambient.
OCTARAY_FN vec3 shade_cook_torrance(vec3 albedo, vec3 n, vec3 v, FrameParams f, float sun_visible) {
  vec3 l = vec3(f.sun_dir.x, f.sun_dir.y, f.sun_dir.z);
  float rough = f.sun_dir.w;
  vec3 sun = vec3(f.sun_color.x, f.sun_color.y, f.sun_color.z);
  vec3 ambient = vec3(f.ambient.x, f.ambient.y, f.ambient.z);
  float n_l = max(dot(n, l), 0.0f);
  float n_v = max(dot(n, v), 1.0e-4f);
  // The half vector; looking straight at the sun (l = -v) it has no
  // direction, and n stands in (that sun lights nothing seen: n_l = 0).
  vec3 lv = l + v;
  vec3 hv = dot(lv, lv) > 1.0e-12f ? normalize(lv) : n;
  float n_h = max(dot(n, hv), 0.0f);
  float v_h = clamp(dot(v, hv), 0.0f, 1.0f);  // above 1 by rounding, pow() of a negative base is undefined
  float a = rough * rough;
  float a2 = a * a;
  float dd = n_h * n_h * (a2 - 1.0f) + 1.0f;
  float distribution = a2 / (k_pi * dd * dd);
  float k = (rough + 1.0f) * (rough + 1.0f) / 8.0f;
  float geometry = (n_l / (n_l * (1.0f - k) + k)) * (n_v / (n_v * (1.0f - k) + k));
  float fresnel = 0.04f + 0.96f * pow(1.0f - v_h, 5.0f);
  float specular = distribution * geometry * fresnel / (4.0f * n_l * n_v + 1.0e-4f);
  vec3 direct = (albedo * ((1.0f - fresnel) / k_pi) + vec3(specular)) * sun * (n_l * sun_visible);
  // Ambient from a hemisphere: brighter for normals that face up.
  float sky = 0.6f + 0.4f * n.y;
  return direct + albedo * ambient * sky;
}

// Blue-to-red ramp for 0..1.
OCTARAY_FN vec3 shade_heat(float x) {
  x = clamp(x, 0.0f, 1.0f);
  return clamp(vec3(1.5f * x - 0.25f, 1.0f - abs(2.0f * x - 1.0f) * 1.2f, 1.25f - 1.5f * x), vec3(0.0f), vec3(1.0f));
}

// The colour of a pixel for the frame's mode; `sun_visible` is 1 unless a
// shadow ray found the sun blocked.
OCTARAY_FN vec3 shade_pixel(FrameParams f, TraceHit h, TraceRay r, float sun_visible) {
  int mode = f.image.z;
  if (mode == OCTARAY_MODE_ITERATIONS) return shade_heat(float(h.iterations) / 128.0f);
  if (!h.hit) return mode == OCTARAY_MODE_SHADED ? shade_sky(r.dir) : vec3(0.0f);
  vec3 n = shade_normal(h, r);
  if (mode == OCTARAY_MODE_NORMALS) return n * 0.5f + vec3(0.5f);
  if (mode == OCTARAY_MODE_DEPTH) return vec3(clamp(1.0f - h.t * f.cam_up.w, 0.0f, 1.0f));
  if (mode == OCTARAY_MODE_LOD) return shade_heat(float(h.level) / float(max(f.svo_root.z, 1)));
  vec3 v = -normalize(r.dir);
  return shade_cook_torrance(payload_rgb(h.payload), n, v, f, sun_visible) * f.sun_color.w;
}

// Everything one pixel does, for the CPU reference and the GPU alike: the
// primary ray, the shadow ray where it can matter, and the colour.
struct PixelResult {
  TraceRay ray;
  TraceHit hit;
  vec3 color;
  int rays;           // rays cast: 1, or 2 with a shadow ray
  float sun_visible;  // 0 where the shadow ray found the sun blocked
};

// `t_start`: where the primary ray may start (the beam pre-pass's result for
// the pixel's tile; the near plane without it), `start`: the node it may
// start in (the tile's; the root without the pre-pass).
OCTARAY_FN PixelResult shade_render_pixel(NodeBuf buf, FrameParams f, ivec2 pixel, float t_start, TraceStart start) {
  PixelResult px;
  SvoInfo info = frame_svo(f);
  px.ray = frame_camera_ray(f, pixel);
  px.ray.t_min = max(px.ray.t_min, t_start);
  if (t_start >= px.ray.t_max) {
    // The beam pre-pass proved that nothing of the tile can be hit: a miss
    // without a traversal.
    px.ray.t_min = px.ray.t_max;
    px.hit = svo_miss(px.ray.t_max);
    px.rays = 0;
  } else {
    px.hit = svo_trace_from(buf, info, px.ray, start);
    px.rays = 1;
  }
  float sun_visible = 1.0f;
  vec3 sun = vec3(f.sun_dir.x, f.sun_dir.y, f.sun_dir.z);
  if (f.svo_grid.y != 0 && f.image.z == OCTARAY_MODE_SHADED && px.hit.hit && shade_faces_sun(px.hit, px.ray, sun)) {
    sun_visible = svo_trace(buf, info, shade_shadow_ray(px.hit, px.ray, sun)).hit ? 0.0f : 1.0f;
    px.rays = 2;
  }
  px.color = shade_pixel(f, px.hit, px.ray, sun_visible);
  px.sun_visible = sun_visible;
  return px;
}

#endif  // OCTARAY_SHADE_GLSL
