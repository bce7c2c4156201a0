// octaray: a physics-style fly camera (mass, momentum, damping) and an orbit
// camera for inspecting models. Input is a plain struct, so neither has a
// windowing dependency; the editor maps keys and mouse to it.
//
// Forces: thrust along the camera's axes, and a damping force -c * v (so a
// constant thrust F settles at the terminal speed F / c). Torques likewise
// with angular damping. Each fixed step integrates these exactly for a
// constant input (an exponential integrator), so results do not depend on
// the frame rate; camera() interpolates between the last two steps.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include "octaray/camera.hpp"
#include "octaray/render.hpp"
#include "octaray/svo.hpp"

namespace octaray {

// What the player asks for this frame; components in -1..1 (clamped; NaN reads as 0).
struct CameraInput {
  glm::vec3 thrust{0.0f};  // camera axes: x right, y up, z forward
  glm::vec3 torque{0.0f};  // x pitch up, y yaw left, z roll left
  bool boost = false;      // multiplies thrust by FlyCameraDesc::boost
};

// Settings of a FlyCamera (world units, seconds, kilograms).
struct FlyCameraDesc {
  float mass = 1.0f;             // kg
  float inertia = 1.0f;          // kg m^2, about every axis
  float thrust = 2.0f;           // N at full input
  float torque = 6.0f;           // N m at full input
  float linear_damping = 4.0f;   // N per m/s: terminal speed = thrust / linear_damping
  float angular_damping = 8.0f;  // N m per rad/s
  float boost = 5.0f;            // thrust factor while boosting
  float step_hz = 120.0f;        // fixed integration rate
  bool collide = false;          // keep a sphere of `radius` out of solid voxels
  float radius = 0.004f;         // collision sphere radius, world units
};
// Errors name a non-finite or non-positive field.
Status check_fly_camera_desc(const FlyCameraDesc& desc);

// A fly camera. Not thread-safe; a plain value otherwise (copyable).
class FlyCamera {
 public:
  // A desc that check_fly_camera_desc() rejects is logged as an error and
  // replaced by the defaults (a step rate of 0 or NaN would never finish a step).
  explicit FlyCamera(const FlyCameraDesc& desc = {}, const Camera& start = {});

  // Advances by `dt` seconds of wall time with `input` held, in whole fixed
  // steps (the remainder carries over). With desc().collide and a tree, the
  // collision sphere never enters a solid voxel of `volume` (each step then
  // moves at most 128 radii: faster flight is slowed to that).
  void update(const CameraInput& input, double dt, const Svo* volume = nullptr, const VolumeTransform& transform = {});

  // The pose to render: interpolated between the last two steps.
  Camera camera() const;
  // State of the latest step.
  glm::vec3 position() const { return position_; }
  glm::quat orientation() const { return orientation_; }
  glm::vec3 velocity() const { return momentum_ / desc_.mass; }
  glm::vec3 angular_velocity() const { return angular_momentum_ / desc_.inertia; }
  // Fixed steps taken so far.
  long long steps() const { return steps_; }

  const FlyCameraDesc& desc() const { return desc_; }
  // Changes settings; momentum is kept. Errors as check_fly_camera_desc(),
  // and then the settings stay as they were.
  Status set_desc(const FlyCameraDesc& desc);
  // Jumps to a pose (a bookmark) and stops. A pose that cannot be rendered
  // (a non-finite position, a zero quaternion, a bad lens) is logged and
  // ignored.
  void set_pose(const Camera& camera);

 private:
  void step(const CameraInput& input, double h, const Svo* volume, const VolumeTransform& transform);
  glm::vec3 move_colliding(glm::vec3 from, glm::vec3 to, const Svo& volume, const VolumeTransform& transform);

  FlyCameraDesc desc_;
  Camera lens_;  // fov, near, far of the camera
  glm::vec3 position_{0.0f}, previous_position_{0.0f};
  glm::quat orientation_{1, 0, 0, 0}, previous_orientation_{1, 0, 0, 0};
  glm::vec3 momentum_{0.0f}, angular_momentum_{0.0f};
  double accumulator_ = 0.0;
  long long steps_ = 0;
};

// An orbit camera: yaw and pitch around a target at a distance.
struct OrbitCamera {
  glm::vec3 target{0.5f};
  float distance = 1.6f;
  float yaw_degrees = 40.0f;    // about +Y, 0 = looking down -Z
  float pitch_degrees = 25.0f;  // above the horizon, clamped to +-89
  float fov_y_degrees = 50.0f;

  // Drags by pixels (degrees per pixel `speed`) and zooms by scroll steps;
  // NaN or infinite input is ignored.
  void drag(float dx_pixels, float dy_pixels, float speed = 0.3f);
  void zoom(float steps);
  Camera camera() const;
};

// True when a sphere (world centre and radius) overlaps a solid voxel of
// `volume` placed by `transform`. Exact on the tree's leaves under a uniform
// scale; under a non-uniform one the sphere is taken as large as its longest
// axis in the grid (it may stop short, never enter). A negative or NaN
// radius, or a centre that is not finite, touches nothing.
bool sphere_touches_solid(const Svo& volume, const VolumeTransform& transform, glm::vec3 center, float radius);

}  // namespace octaray
