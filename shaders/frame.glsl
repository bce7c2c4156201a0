// octaray per-frame parameters and camera rays, shared by C++ and GLSL.
// FrameParams is a std140 uniform block on the GPU: vec4/ivec4 members only,
// so the C++ struct has the same offsets (a GL test compares them).
#ifndef OCTARAY_FRAME_GLSL
#define OCTARAY_FRAME_GLSL

struct FrameParams {
  vec4 cam_origin;   // xyz: camera position, grid space; w: t_min (near plane, view depth)
  vec4 cam_forward;  // xyz: ray direction through the image centre (view depth 1); w: t_max
  vec4 cam_right;    // xyz: ray offset per unit of NDC x; w: lod_cone (voxels per unit t)
  vec4 cam_up;       // xyz: ray offset per unit of NDC y (NDC y = +1 at the top row); w: 1/far for depth mode
  vec4 sun_dir;      // xyz: unit vector towards the sun, grid space; w: roughness
  vec4 sun_color;    // rgb: sun radiance; w: exposure
  vec4 ambient;      // rgb: ambient radiance; w: unused
  vec4 pixel;        // x: 2/width, y: 2/height; zw: unused
  ivec4 image;       // x, y: image size; z: mode (OCTARAY_MODE_*); w: max iterations per ray
  ivec4 svo_root;    // x: root payload, y: root child word (as int bits), z: levels, w: bits per axis
  ivec4 svo_grid;    // x: depth; y: shadows on; z: beam tile edge in pixels (0 = no beam pre-pass);
                     // w: beam step bound per tile
  ivec4 svo_extra;   // x: interior payload (as int bits); yzw: unused
};

OCTARAY_FN SvoInfo frame_svo(FrameParams f) {
  SvoInfo s;
  s.root_payload = uint(f.svo_root.x);
  s.root_child = uint(f.svo_root.y);
  s.interior = uint(f.svo_extra.x);
  s.levels = f.svo_root.z;
  s.bits = f.svo_root.w;
  s.depth = f.svo_grid.x;
  return s;
}

// The primary ray of pixel (x, y), y = 0 the top row, through the pixel
// centre. t along it is the view depth in world units.
OCTARAY_FN TraceRay frame_camera_ray(FrameParams f, ivec2 pixel) {
  OCTARAY_PRECISE float ndc_x = (float(pixel.x) + 0.5f) * f.pixel.x - 1.0f;
  OCTARAY_PRECISE float ndc_y = 1.0f - (float(pixel.y) + 0.5f) * f.pixel.y;
  TraceRay r;
  r.origin = vec3(f.cam_origin.x, f.cam_origin.y, f.cam_origin.z);
  OCTARAY_PRECISE vec3 d = vec3(f.cam_forward.x, f.cam_forward.y, f.cam_forward.z);
  d = d + vec3(f.cam_right.x, f.cam_right.y, f.cam_right.z) * ndc_x;
  d = d + vec3(f.cam_up.x, f.cam_up.y, f.cam_up.z) * ndc_y;
  r.dir = d;
  r.t_min = f.cam_origin.w;
  r.t_max = f.cam_forward.w;
  r.lod_cone = f.cam_right.w;
  r.max_iterations = f.image.w;
  return r;
}

#endif  // OCTARAY_FRAME_GLSL
