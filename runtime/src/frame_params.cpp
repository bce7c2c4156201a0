#include "frame_params.hpp"

#include <cmath>
#include <limits>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include "finite.hpp"

namespace octaray {
namespace {

glm::vec4 v4(glm::vec3 v, float w) { return {v.x, v.y, v.z, w}; }

// Cubes one beam tile may visit before it gives up (and skips nothing).
constexpr int k_beam_step_bound = 4096;

}  // namespace

glm::mat4 world_from_grid(const SvoHeader& svo, const VolumeTransform& transform) {
  glm::vec3 extent = svo.bounds_max - svo.bounds_min;
  float cells = std::ldexp(1.0f, static_cast<int>(svo.depth));
  return transform.world_from_volume * glm::translate(glm::mat4(1.0f), svo.bounds_min) *
         glm::scale(glm::mat4(1.0f), extent / cells);
}

Status check_frame_size(int width, int height) {
  // Every frame passes here: no message is made (nothing allocated) unless one is due.
  auto size = [&] { return "image size " + std::to_string(width) + "x" + std::to_string(height); };
  if (width < 1 || height < 1 || width > k_max_frame_side || height > k_max_frame_side) {
    return Error{size() + " is outside 1.." + std::to_string(k_max_frame_side)};
  }
  std::uint64_t pixels = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
  if (pixels > k_max_frame_pixels) {
    return Error{size() + " has " + std::to_string(pixels) + " pixels, over the limit of " + std::to_string(k_max_frame_pixels) +
                 " (8192x8192)"};
  }
  return {};
}

Result<FrameSetup> make_frame_setup(const SvoHeader& svo, const Camera& camera, const RenderSettings& settings,
                                    int width, int height, const VolumeTransform& transform) {
  if (Status s = check_frame_size(width, height); !s) return s.error();
  if (Status s = check_settings(settings); !s) return s.error();
  if (!finite(camera.position)) return Error{"camera position is not finite"};
  glm::vec4 q(camera.orientation.x, camera.orientation.y, camera.orientation.z, camera.orientation.w);
  float q_len = glm::length(q);
  if (!std::isfinite(q_len) || q_len < 1e-6f) return Error{"camera orientation is not a finite, non-zero quaternion"};
  if (!(camera.fov_y_degrees > 0.5f && camera.fov_y_degrees < 179.0f)) return Error{"camera fov must be in (0.5, 179) degrees"};
  if (!(camera.near_plane >= 0.0f && camera.far_plane > camera.near_plane && std::isfinite(camera.far_plane))) {
    return Error{"camera near/far planes must satisfy 0 <= near < far < inf"};
  }
  glm::mat4 world_from_grid = octaray::world_from_grid(svo, transform);
  float det = glm::determinant(glm::mat3(world_from_grid));
  if (!std::isfinite(det) || std::abs(det) < 1e-30f) return Error{"volume transform is singular"};

  FrameSetup s;
  s.grid_from_world = glm::inverse(world_from_grid);
  glm::mat3 linear(s.grid_from_world);
  float aspect = static_cast<float>(width) / static_cast<float>(height);
  s.tan_half_y = std::tan(glm::radians(camera.fov_y_degrees) * 0.5f);
  s.tan_half_x = s.tan_half_y * aspect;
  float voxels_per_unit = std::cbrt(std::abs(glm::determinant(linear)));
  float pixel_angle = 2.0f * s.tan_half_y / static_cast<float>(height);

  shader::FrameParams& f = s.params;
  f.cam_origin = v4(glm::vec3(s.grid_from_world * glm::vec4(camera.position, 1.0f)), camera.near_plane);
  f.cam_forward = v4(linear * camera_forward(camera), camera.far_plane);
  f.cam_right = v4(linear * (camera_right(camera) * s.tan_half_x), settings.lod_bias * pixel_angle * voxels_per_unit);
  f.cam_up = v4(linear * (camera_up(camera) * s.tan_half_y), 1.0f / camera.far_plane);
  f.sun_dir = v4(glm::normalize(linear * glm::normalize(settings.sun_direction)), settings.roughness);
  f.sun_color = v4(settings.sun_color, settings.exposure);
  f.ambient = v4(settings.ambient, 0.0f);
  f.pixel = {2.0f / static_cast<float>(width), 2.0f / static_cast<float>(height), 0.0f, 0.0f};
  f.image = {width, height, static_cast<int>(settings.mode), settings.max_iterations};
  f.svo_root = {static_cast<int>(svo.root.payload), static_cast<int>(svo.root.child), static_cast<int>(svo.levels),
                bits_per_axis(svo.branching)};
  f.svo_grid = {static_cast<int>(svo.depth), settings.shadows ? 1 : 0, settings.beam ? settings.beam_tile : 0,
                k_beam_step_bound};
  f.svo_extra = {static_cast<int>(svo.interior), 0, 0, 0};
  // Bounds far apart in scale (a finite box may still be 1e37 long on one
  // axis and 1 on another) can round the grid camera to inf or NaN, which
  // no traversal step handles.
  for (glm::vec4 v : {f.cam_origin, f.cam_forward, f.cam_right, f.cam_up, f.sun_dir}) {
    if (!finite(glm::vec3(v)) || !std::isfinite(v.w)) {
      return Error{"the camera in the volume's grid is not finite (volume bounds or transform too extreme)"};
    }
  }
  return s;
}

PixelHit make_pixel_hit(const FrameSetup& setup, const shader::TraceHit& hit, const shader::TraceRay& ray,
                        int x, int y) {
  PixelHit p;
  p.iterations = hit.iterations;
  if (!hit.hit) {
    p.t = p.depth = std::numeric_limits<float>::infinity();
    return p;
  }
  const shader::FrameParams& f = setup.params;
  float ndc_x = (static_cast<float>(x) + 0.5f) * f.pixel.x - 1.0f;
  float ndc_y = 1.0f - (static_cast<float>(y) + 0.5f) * f.pixel.y;
  float stretch = std::sqrt(1.0f + ndc_x * ndc_x * setup.tan_half_x * setup.tan_half_x +
                            ndc_y * ndc_y * setup.tan_half_y * setup.tan_half_y);
  (void)ray;
  p.hit = true;
  p.payload = hit.payload;
  p.depth = hit.t;
  p.t = hit.t * stretch;
  int log2 = (f.svo_root.z - hit.level) * f.svo_root.w;
  p.node_origin = hit.cell & glm::ivec3(~((1 << log2) - 1));
  p.level = hit.level;
  return p;
}

}  // namespace octaray
