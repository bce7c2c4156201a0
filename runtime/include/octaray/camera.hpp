// octaray: the camera value that produces primary rays (CPU and GPU alike).
//
// Convention (enough to regenerate every ray): world up is +Y. forward =
// normalize(target - position), right = normalize(cross(forward, up)),
// up' = cross(right, forward). For an image of W x H pixels, aspect = W / H,
// pixel (x, y) with y = 0 the top row, through the pixel centre:
//   ndc_x = (x + 0.5) * 2 / W - 1,   ndc_y = 1 - (y + 0.5) * 2 / H
//   dir   = forward + right * (ndc_x * tan(fov_y / 2) * aspect)
//                   + up'   * (ndc_y * tan(fov_y / 2))
// dir is not normalised: the ray parameter t is the view depth (distance
// along forward) in world units.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace octaray {

struct Camera {
  glm::vec3 position{1.3f, 0.95f, 1.5f};  // world units
  // Rotates camera space (looking down -Z, +Y up, +X right) into the world.
  glm::quat orientation{1.0f, 0.0f, 0.0f, 0.0f};
  float fov_y_degrees = 50.0f;  // vertical field of view
  float near_plane = 1e-3f;     // rays start at this view depth (world units)
  float far_plane = 100.0f;     // rays end here; also the depth mode's range
};

// A camera at `position` looking at `target` with world up +Y (a view
// straight up or down uses +Z as up instead).
Camera look_at(glm::vec3 position, glm::vec3 target, float fov_y_degrees = 50.0f);
// Unit world-space axes of the camera.
glm::vec3 camera_forward(const Camera& camera);
glm::vec3 camera_right(const Camera& camera);
glm::vec3 camera_up(const Camera& camera);

}  // namespace octaray
