#include "octaray/camera.hpp"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

namespace octaray {

Camera look_at(glm::vec3 position, glm::vec3 target, float fov_y_degrees) {
  Camera c;
  c.position = position;
  c.fov_y_degrees = fov_y_degrees;
  glm::vec3 forward = target - position;
  if (!(glm::dot(forward, forward) > 0.0f)) forward = {0.0f, 0.0f, -1.0f};
  forward = glm::normalize(forward);
  glm::vec3 up(0.0f, 1.0f, 0.0f);
  if (std::abs(glm::dot(forward, up)) > 0.9999f) up = {0.0f, 0.0f, 1.0f};
  glm::vec3 right = glm::normalize(glm::cross(forward, up));
  glm::vec3 true_up = glm::cross(right, forward);
  // Columns: camera +X, +Y, +Z (= -forward) in world space.
  c.orientation = glm::quat_cast(glm::mat3(right, true_up, -forward));
  return c;
}

glm::vec3 camera_forward(const Camera& c) { return glm::normalize(c.orientation * glm::vec3(0, 0, -1)); }
glm::vec3 camera_right(const Camera& c) { return glm::normalize(c.orientation * glm::vec3(1, 0, 0)); }
glm::vec3 camera_up(const Camera& c) { return glm::normalize(c.orientation * glm::vec3(0, 1, 0)); }

}  // namespace octaray
