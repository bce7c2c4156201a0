#include "octaray/fly_camera.hpp"

#include "finite.hpp"
#include "octaray/log.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

namespace octaray {
namespace {

bool positive(float v) { return std::isfinite(v) && v > 0.0f; }

// Inputs in -1..1; NaN reads as 0 (a glitched stick must not poison the state).
glm::vec3 clamp_input(glm::vec3 v) {
  for (int a = 0; a < 3; ++a) v[a] = std::isnan(v[a]) ? 0.0f : std::clamp(v[a], -1.0f, 1.0f);
  return v;
}

// One axis-free exponential step of dv/dt = (F - c v) / m over h seconds:
// returns the displacement and updates v. Exact for constant F.
glm::vec3 damped_step(glm::vec3& v, glm::vec3 force, float c, float m, double h) {
  double k = static_cast<double>(c) / m;
  double e = std::exp(-k * h);
  glm::dvec3 v_inf = glm::dvec3(force) / static_cast<double>(c);
  glm::dvec3 v0(v);
  v = glm::vec3(v_inf + (v0 - v_inf) * e);
  return glm::vec3(v_inf * h + (v0 - v_inf) * ((1.0 - e) / k));
}

// Distance test of a sphere against the tree, descending only into nodes
// that the sphere's box reaches.
bool node_touches(const Svo& svo, const Node& node, glm::ivec3 origin, int level, glm::vec3 c, float r2) {
  if (node.payload == k_empty) return false;
  int log2 = (svo.levels() - level) * svo.bits();
  glm::vec3 lo(origin), hi = lo + std::ldexp(1.0f, log2);
  glm::vec3 nearest = glm::clamp(c, lo, hi) - c;
  if (glm::dot(nearest, nearest) > r2) return false;
  if (node.is_leaf()) return true;
  int b = svo.bits();
  int child_log2 = log2 - b;
  for (std::uint32_t slot = 0; slot < (1u << 3 * b); ++slot) {
    Node child = svo.child(node, slot);
    if (child.payload == k_empty) continue;
    glm::ivec3 sub(slot & ((1u << b) - 1u), (slot >> b) & ((1u << b) - 1u), slot >> 2 * b);
    if (node_touches(svo, child, origin + (sub << child_log2), level + 1, c, r2)) return true;
  }
  return false;
}

}  // namespace

Status check_fly_camera_desc(const FlyCameraDesc& d) {
  if (!positive(d.mass) || !positive(d.inertia)) return Error{"camera mass and inertia must be positive"};
  if (!positive(d.linear_damping) || !positive(d.angular_damping)) return Error{"camera damping must be positive"};
  if (!(d.thrust >= 0.0f && std::isfinite(d.thrust)) || !(d.torque >= 0.0f && std::isfinite(d.torque))) {
    return Error{"camera thrust and torque must be finite and >= 0"};
  }
  if (!positive(d.boost) || !positive(d.radius)) return Error{"camera boost and radius must be positive"};
  if (!(d.step_hz >= 10.0f && d.step_hz <= 10000.0f)) return Error{"camera step_hz must be in 10..10000"};
  // Top speeds (force over damping) that floats hold: each setting finite
  // is not enough (thrust 1e38 x boost 1e38).
  double top_speed = static_cast<double>(d.thrust) * d.boost / d.linear_damping;
  double top_spin = static_cast<double>(d.torque) / d.angular_damping;
  if (!(top_speed <= 1e12) || !(top_spin <= 1e12)) {
    return Error{"camera top speed (thrust x boost / damping) and spin (torque / angular damping) must be at most 1e12"};
  }
  return {};
}

FlyCamera::FlyCamera(const FlyCameraDesc& desc, const Camera& start) {
  if (Status s = set_desc(desc); !s) log(LogLevel::error, "FlyCamera: " + s.error().message + "; using the defaults");
  set_pose(start);
}

Status FlyCamera::set_desc(const FlyCameraDesc& desc) {
  if (Status s = check_fly_camera_desc(desc); !s) return s;
  desc_ = desc;
  return {};
}

void FlyCamera::set_pose(const Camera& camera) {
  glm::vec4 q(camera.orientation.x, camera.orientation.y, camera.orientation.z, camera.orientation.w);
  float q_len = glm::length(q);
  if (!finite(camera.position) || !std::isfinite(q_len) || q_len < 1e-6f ||
      !(camera.fov_y_degrees > 0.5f && camera.fov_y_degrees < 179.0f) ||
      !(camera.near_plane >= 0.0f && camera.far_plane > camera.near_plane && std::isfinite(camera.far_plane))) {
    log(LogLevel::error, "FlyCamera: a pose with a non-finite position or orientation, or a bad lens, is ignored");
    return;
  }
  lens_ = camera;
  position_ = previous_position_ = camera.position;
  orientation_ = previous_orientation_ = glm::normalize(camera.orientation);
  momentum_ = angular_momentum_ = glm::vec3(0.0f);
  accumulator_ = 0.0;
}

void FlyCamera::update(const CameraInput& input, double dt, const Svo* volume, const VolumeTransform& transform) {
  if (!std::isfinite(dt) || dt <= 0.0) return;
  double h = 1.0 / desc_.step_hz;
  // A stall (a breakpoint, a slow frame) must not turn into thousands of steps.
  accumulator_ = std::min(accumulator_ + dt, 0.25);
  while (accumulator_ >= h) {
    step(input, h, volume, transform);
    accumulator_ -= h;
  }
}

void FlyCamera::step(const CameraInput& input, double h, const Svo* volume, const VolumeTransform& transform) {
  previous_position_ = position_;
  previous_orientation_ = orientation_;
  glm::vec3 thrust = clamp_input(input.thrust) * (desc_.thrust * (input.boost ? desc_.boost : 1.0f));
  glm::vec3 force = orientation_ * glm::vec3(thrust.x, thrust.y, -thrust.z);
  glm::vec3 torque_in = clamp_input(input.torque) * desc_.torque;
  glm::vec3 torque = orientation_ * glm::vec3(torque_in.x, torque_in.y, -torque_in.z);

  glm::vec3 v = velocity();
  glm::vec3 target = position_ + damped_step(v, force, desc_.linear_damping, desc_.mass, h);
  glm::vec3 w = angular_velocity();
  glm::vec3 turn = damped_step(w, torque, desc_.angular_damping, desc_.inertia, h);
  momentum_ = v * desc_.mass;
  angular_momentum_ = w * desc_.inertia;
  float angle = glm::length(turn);
  if (angle > 0.0f) orientation_ = glm::normalize(glm::angleAxis(angle, turn / angle) * orientation_);
  position_ = desc_.collide && volume ? move_colliding(position_, target, *volume, transform) : target;
  ++steps_;
}

// Moves in sub-steps of at most half the radius, axis by axis: an axis whose
// move would touch a solid voxel is blocked and loses its momentum, so the
// camera slides along walls and never tunnels through thin ones.
glm::vec3 FlyCamera::move_colliding(glm::vec3 from, glm::vec3 to, const Svo& volume, const VolumeTransform& transform) {
  if (sphere_touches_solid(volume, transform, from, desc_.radius)) return to;  // already inside: let it escape
  glm::vec3 delta = to - from;
  // Sub-steps of half the radius, at most 256: a faster move is cut to
  // what they test (128 radii per step), so nothing thin is passed through.
  constexpr int k_max_parts = 256;
  float reach = 0.5f * desc_.radius * static_cast<float>(k_max_parts), length = glm::length(delta);
  if (length > reach) {  // slowed: the momentum too, so velocity() is the speed flown
    delta *= reach / length;
    momentum_ *= reach / length;
  }
  int parts = std::clamp(static_cast<int>(std::ceil(std::min(length, reach) / (0.5f * desc_.radius))), 1, k_max_parts);
  glm::vec3 p = from;
  for (int i = 0; i < parts; ++i) {
    for (int a = 0; a < 3; ++a) {
      glm::vec3 q = p;
      q[a] += delta[a] / static_cast<float>(parts);
      if (sphere_touches_solid(volume, transform, q, desc_.radius)) {
        momentum_[a] = 0.0f;
        delta[a] = 0.0f;
      } else {
        p = q;
      }
    }
  }
  return p;
}

Camera FlyCamera::camera() const {
  float alpha = static_cast<float>(std::clamp(accumulator_ * desc_.step_hz, 0.0, 1.0));
  Camera c = lens_;
  c.position = glm::mix(previous_position_, position_, alpha);
  c.orientation = glm::slerp(previous_orientation_, orientation_, alpha);
  return c;
}

void OrbitCamera::drag(float dx, float dy, float speed) {
  if (!std::isfinite(dx * speed) || !std::isfinite(dy * speed)) return;  // NaN or inf input: no move
  yaw_degrees -= dx * speed;
  pitch_degrees = std::clamp(pitch_degrees + dy * speed, -89.0f, 89.0f);
}

void OrbitCamera::zoom(float steps) {
  if (!std::isfinite(steps)) return;
  distance = std::clamp(distance * std::pow(0.9f, std::clamp(steps, -1000.0f, 1000.0f)), 1e-3f, 1e4f);
}

Camera OrbitCamera::camera() const {
  float yaw = glm::radians(yaw_degrees), pitch = glm::radians(pitch_degrees);
  glm::vec3 back(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
  return look_at(target + back * distance, target, fov_y_degrees);
}

namespace {

// The largest factor by which `m` stretches a vector (its largest singular
// value): a sphere of radius r maps into one of radius r times it (under a
// non-uniform scale the image is an ellipsoid, which its longest axis
// bounds). The square root of the largest eigenvalue of the symmetric m^T m,
// in closed form (the trigonometric solution of its characteristic cubic),
// widened by a rounding margin.
float largest_scale(const glm::mat3& m) {
  glm::dmat3 a = glm::transpose(glm::dmat3(m)) * glm::dmat3(m);
  double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
  double largest = std::max({a[0][0], a[1][1], a[2][2]});
  if (off > 0.0) {
    double q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
    double p2 = (a[0][0] - q) * (a[0][0] - q) + (a[1][1] - q) * (a[1][1] - q) + (a[2][2] - q) * (a[2][2] - q) + 2.0 * off;
    double p = std::sqrt(p2 / 6.0);
    double r = glm::determinant((a - q * glm::dmat3(1.0)) / p) / 2.0;
    largest = q + 2.0 * p * std::cos(std::acos(std::clamp(r, -1.0, 1.0)) / 3.0);
  }
  return static_cast<float>(std::sqrt(std::max(largest, 0.0)) * (1.0 + 1e-6));
}

}  // namespace

bool sphere_touches_solid(const Svo& volume, const VolumeTransform& transform, glm::vec3 center, float radius) {
  if (!(radius >= 0.0f) || !finite(center)) return false;  // r * r would make a negative radius positive
  glm::mat4 grid_from_world = glm::inverse(world_from_grid(volume.header(), transform));
  glm::vec3 c(grid_from_world * glm::vec4(center, 1.0f));
  float r = radius * largest_scale(glm::mat3(grid_from_world));
  // Outside the grid there is nothing solid; clamp the query to it.
  return node_touches(volume, volume.root(), glm::ivec3(0), 0, c, r * r) &&
         glm::all(glm::greaterThan(c + r, glm::vec3(0.0f))) &&
         glm::all(glm::lessThan(c - r, glm::vec3(std::ldexp(1.0f, volume.depth()))));
}

}  // namespace octaray
