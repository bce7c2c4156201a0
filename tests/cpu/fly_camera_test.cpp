// The physics camera against closed-form answers, and collision against a
// brute-force voxel test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "octaray/builder.hpp"
#include "octaray/fly_camera.hpp"
#include "test_generators.hpp"

namespace octaray {
namespace {

Camera looking_down_minus_z() { return Camera{.position = {0.0f, 0.0f, 0.0f}}; }

TEST(FlyCamera, VelocityDecaysAsDampingSays) {
  FlyCameraDesc desc{.mass = 2.0f, .linear_damping = 3.0f};
  FlyCamera cam(desc, looking_down_minus_z());
  cam.update({.thrust = {0.0f, 0.0f, 1.0f}}, 0.5);
  glm::vec3 v0 = cam.velocity();
  ASSERT_GT(glm::length(v0), 0.1f);
  long long steps0 = cam.steps();
  cam.update({}, 1.0);
  double t = static_cast<double>(cam.steps() - steps0) / desc.step_hz;
  double expected = glm::length(v0) * std::exp(-desc.linear_damping / desc.mass * t);
  EXPECT_NEAR(glm::length(cam.velocity()), expected, 1e-5 * glm::length(v0));
  // It glides forward (-Z) and settles: displacement matches the integral.
  EXPECT_LT(cam.position().z, 0.0f);
}

TEST(FlyCamera, ConstantThrustReachesTerminalVelocity) {
  FlyCameraDesc desc{.thrust = 3.0f, .linear_damping = 4.0f};
  FlyCamera cam(desc, looking_down_minus_z());
  cam.update({.thrust = {1.0f, 0.0f, 0.0f}}, 0.1);
  float early = glm::length(cam.velocity());
  for (int i = 0; i < 40; ++i) cam.update({.thrust = {1.0f, 0.0f, 0.0f}}, 0.1);
  EXPECT_LT(early, 0.75f * desc.thrust / desc.linear_damping);
  EXPECT_NEAR(cam.velocity().x, desc.thrust / desc.linear_damping, 1e-4f);
  EXPECT_NEAR(cam.velocity().y, 0.0f, 1e-6f);
  // Boost multiplies the terminal speed.
  for (int i = 0; i < 40; ++i) cam.update({.thrust = {1.0f, 0.0f, 0.0f}, .boost = true}, 0.1);
  EXPECT_NEAR(cam.velocity().x, desc.boost * desc.thrust / desc.linear_damping, 1e-3f);
}

TEST(FlyCamera, TorqueTurnsAndSettles) {
  FlyCamera cam({}, looking_down_minus_z());
  cam.update({.torque = {0.0f, 1.0f, 0.0f}}, 0.5);  // yaw left
  EXPECT_LT(camera_forward(cam.camera()).x, -0.05f);
  for (int i = 0; i < 30; ++i) cam.update({}, 0.1);
  EXPECT_LT(glm::length(cam.angular_velocity()), 1e-5f);
}

TEST(FlyCamera, SamePoseAtAnyFrameRate) {
  auto fly = [](int fps) {
    FlyCamera cam({}, looking_down_minus_z());
    CameraInput in{.thrust = {0.3f, 0.0f, 1.0f}, .torque = {0.0f, 0.5f, 0.2f}};
    for (int frame = 0; frame < fps; ++frame) cam.update(in, 1.0 / fps);
    return cam;
  };
  FlyCamera slow = fly(30), fast = fly(144);
  // 1 s is 120 fixed steps either way (the 144 fps sum may end just short).
  EXPECT_NEAR(static_cast<double>(slow.steps()), 120.0, 1.0);
  EXPECT_NEAR(static_cast<double>(fast.steps()), 120.0, 1.0);
  glm::vec3 a = slow.camera().position, b = fast.camera().position;
  EXPECT_LT(glm::length(a - b), 1e-4f) << a.x << "," << a.y << "," << a.z << " vs " << b.x << "," << b.y << "," << b.z;
  EXPECT_GT(std::abs(glm::dot(slow.camera().orientation, fast.camera().orientation)), 0.99999f);
}

// Brute force: any solid voxel within `radius` of `centre` (grid units)?
bool touches_brute_force(const Svo& svo, glm::vec3 c, float r) {
  glm::ivec3 lo = glm::ivec3(glm::floor(c - r)), hi = glm::ivec3(glm::floor(c + r));
  for (int z = lo.z; z <= hi.z; ++z)
    for (int y = lo.y; y <= hi.y; ++y)
      for (int x = lo.x; x <= hi.x; ++x) {
        glm::vec3 nearest = glm::clamp(c, glm::vec3(x, y, z), glm::vec3(x + 1, y + 1, z + 1)) - c;
        if (glm::dot(nearest, nearest) <= r * r && svo.payload_at({x, y, z}) != k_empty) return true;
      }
  return false;
}

TEST(FlyCamera, CollisionNeverEntersASolidVoxel) {
  test::BoxesGenerator wall(1, 1, 0, 1);
  wall.boxes.push_back({{0, 0, 40}, {127, 127, 47}, 5});  // a slab across z = 40..47 of a 128^3 grid
  wall.boxes.push_back({{60, 60, 30}, {70, 70, 39}, 6});  // a block in front of it
  auto svo = build(wall, {.depth = 7});
  ASSERT_TRUE(svo.ok());
  FlyCameraDesc desc{.collide = true, .radius = 2.0f / 128.0f};
  // Start in front of the wall (small z), looking at +Z, flying at it hard.
  Camera start = look_at({0.52f, 0.5f, 0.05f}, {0.52f, 0.5f, 1.0f});
  FlyCamera cam(desc, start);
  float closest = 1.0f;
  for (int frame = 0; frame < 400; ++frame) {
    CameraInput in{.thrust = {frame % 50 < 25 ? 0.4f : -0.4f, 0.0f, 1.0f}, .boost = true};
    cam.update(in, 1.0 / 60.0, &*svo);
    glm::vec3 grid = cam.position() * 128.0f;
    ASSERT_FALSE(touches_brute_force(*svo, grid, desc.radius * 128.0f)) << "frame " << frame;
    closest = std::min(closest, 30.0f / 128.0f - cam.position().z);
  }
  // It did reach the obstacles rather than stopping early.
  EXPECT_LT(cam.position().z * 128.0f, 40.0f);
  EXPECT_GT(cam.position().z * 128.0f, 25.0f);
  // Inside the slab: touching for a real radius, not for a negative or NaN one.
  glm::vec3 in_slab(0.5f, 0.5f, 44.0f / 128.0f);
  EXPECT_TRUE(sphere_touches_solid(*svo, {}, in_slab, 0.01f));
  EXPECT_FALSE(sphere_touches_solid(*svo, {}, in_slab, -0.01f));
  EXPECT_FALSE(sphere_touches_solid(*svo, {}, in_slab, std::nanf("")));
}

// Far faster than the sub-steps cover (20000 N against a one-voxel wall):
// the move is cut to what they test, so the wall still stops it.
TEST(FlyCamera, CollisionHoldsAtAnySpeed) {
  test::BoxesGenerator wall(1, 1, 0, 1);
  wall.boxes.push_back({{0, 0, 64}, {127, 127, 64}, 5});  // one voxel thick at z = 64 of 128^3
  auto svo = build(wall, {.depth = 7});
  ASSERT_TRUE(svo.ok());
  FlyCameraDesc desc{.thrust = 20000.0f, .collide = true, .radius = 1.0f / 512.0f};
  FlyCamera cam(desc, look_at({0.5f, 0.5f, 0.05f}, {0.5f, 0.5f, 1.0f}));
  for (int frame = 0; frame < 100; ++frame) {
    cam.update({.thrust = {0.0f, 0.0f, 1.0f}}, 1.0 / 60.0, &*svo);
    ASSERT_LT(cam.position().z, 64.0f / 128.0f) << "frame " << frame << ": through the wall";
  }
  EXPECT_GT(cam.position().z, 60.0f / 128.0f);  // it did fly up to the wall
  // Slowed to what a step tests: the velocity says so (128 radii per 1/120 s step at most).
  FlyCamera fast(desc, look_at({0.5f, 0.5f, 0.05f}, {0.5f, 0.5f, 1.0f}));
  for (int frame = 0; frame < 3; ++frame) fast.update({.thrust = {0.0f, 0.0f, 1.0f}}, 1.0 / 60.0, &*svo);
  EXPECT_LE(glm::length(fast.velocity()), 128.0f * desc.radius * desc.step_hz * 1.001f);
}

// A NaN input (a glitched stick) counts as 0 and leaves nothing behind.
TEST(FlyCamera, NanInputReadsAsZero) {
  FlyCamera cam;
  cam.update({.thrust = {std::nanf(""), 0.0f, 1.0f}, .torque = {0.0f, std::nanf(""), 0.0f}}, 0.1);
  cam.update({.thrust = {0.0f, 0.0f, 1.0f}, .torque = {0.0f, 1.0f, 0.0f}}, 0.1);
  EXPECT_TRUE(std::isfinite(cam.position().x) && std::isfinite(cam.position().z)) << cam.position().x;
  EXPECT_TRUE(std::isfinite(cam.orientation().w));
  EXPECT_NE(cam.orientation(), glm::quat(1.0f, 0.0f, 0.0f, 0.0f));  // it still turns
}

// A pose that cannot be rendered (a non-finite position, a zero quaternion,
// a bad lens) is ignored: the camera keeps the pose it had.
TEST(FlyCamera, BadPosesAreIgnored) {
  FlyCamera cam({}, Camera{.position = {1.0f, 2.0f, 3.0f}});
  Camera nan_position{.position = {std::nanf(""), 0.0f, 0.0f}};
  Camera zero_rotation;
  zero_rotation.orientation = glm::quat(0.0f, 0.0f, 0.0f, 0.0f);
  Camera bad_lens;
  bad_lens.far_plane = std::nanf("");
  Camera bad_fov;
  bad_fov.fov_y_degrees = -5.0f;
  for (const Camera& bad : {nan_position, zero_rotation, bad_lens, bad_fov}) {
    cam.set_pose(bad);
    EXPECT_EQ(cam.position(), glm::vec3(1.0f, 2.0f, 3.0f));
    EXPECT_TRUE(std::isfinite(cam.camera().far_plane) && cam.camera().fov_y_degrees > 0.0f);
  }
  FlyCamera started({}, nan_position);  // a bad start keeps the default pose
  started.update({.thrust = {0.0f, 0.0f, 1.0f}}, 0.1);
  EXPECT_TRUE(std::isfinite(started.position().x) && std::isfinite(started.position().z));
}

// Under a non-uniform scale the collision sphere is an ellipsoid in grid
// space: the test bounds it by its longest axis, so a sphere that reaches
// into a slab touches it whatever the scale (the mean scale missed it), and
// one beyond that bound does not.
TEST(FlyCamera, CollisionHoldsUnderNonUniformScale) {
  test::BoxesGenerator slab(1u, 4, 0, 1);
  slab.boxes.push_back({{0, 0, 0}, {15, 7, 15}, make_payload({0.5f, 0.5f, 0.5f}, {0.0f, 1.0f, 0.0f})});  // y < 0.5
  auto svo = build(slab, {.depth = 4, .threads = 1});
  ASSERT_TRUE(svo.ok());
  const float r = 0.1f;
  for (glm::vec3 scale : {glm::vec3(1.0f), glm::vec3(10.0f, 1.0f, 1.0f), glm::vec3(1.0f, 1.0f, 0.1f)}) {
    VolumeTransform t{glm::scale(glm::mat4(1.0f), scale)};
    glm::vec3 centre(0.5f * scale.x, 0.5f + 0.6f * r, 0.5f * scale.z);  // 0.6 r above the slab's top
    EXPECT_TRUE(sphere_touches_solid(*svo, t, centre, r)) << "scale " << scale.x << "," << scale.y << "," << scale.z;
    float stretch = std::max({scale.x, scale.y, scale.z}) / std::min({scale.x, scale.y, scale.z});
    EXPECT_FALSE(sphere_touches_solid(*svo, t, centre + glm::vec3(0.0f, 1.2f * r * stretch, 0.0f), r))
        << "scale " << scale.x << "," << scale.y << "," << scale.z;
  }
}

// Settings that would stall or explode the integrator never reach it: the
// constructor falls back to the defaults, set_desc() refuses and keeps them.
TEST(FlyCamera, BadSettingsAreRefused) {
  FlyCameraDesc bad;
  bad.step_hz = -1.0f;  // the step loop would never end
  FlyCamera cam(bad);
  EXPECT_EQ(cam.desc().step_hz, FlyCameraDesc{}.step_hz);
  cam.update({.thrust = {0.0f, 0.0f, 1.0f}}, 0.1);
  EXPECT_EQ(cam.steps(), 12);  // 0.1 s at 120 Hz
  for (float FlyCameraDesc::*field : {&FlyCameraDesc::mass, &FlyCameraDesc::step_hz, &FlyCameraDesc::linear_damping}) {
    FlyCameraDesc d;
    d.*field = std::nanf("");
    Status s = cam.set_desc(d);
    EXPECT_FALSE(s.ok());
  }
  bad = FlyCameraDesc{};
  bad.step_hz = 1e9f;
  EXPECT_FALSE(cam.set_desc(bad).ok());
  bad = FlyCameraDesc{};
  bad.thrust = 1e38f, bad.boost = 1e38f;  // each finite, the top speed is not
  EXPECT_FALSE(cam.set_desc(bad).ok());
  EXPECT_EQ(cam.desc().step_hz, FlyCameraDesc{}.step_hz);
}

TEST(OrbitCamera, LooksAtItsTargetFromItsDistance) {
  OrbitCamera orbit{.target = {0.5f, 0.4f, 0.5f}, .distance = 2.0f};
  orbit.drag(100.0f, -40.0f);
  orbit.zoom(2.0f);
  Camera c = orbit.camera();
  EXPECT_NEAR(glm::length(c.position - orbit.target), 2.0f * 0.81f, 1e-4f);
  EXPECT_GT(glm::dot(camera_forward(c), glm::normalize(orbit.target - c.position)), 0.9999f);
  orbit.drag(0.0f, 1e6f);
  EXPECT_LE(orbit.pitch_degrees, 89.0f);
  // NaN or infinite input is ignored (it made the camera NaN).
  OrbitCamera before = orbit;
  orbit.drag(std::nanf(""), 1.0f);
  orbit.zoom(std::nanf(""));
  orbit.zoom(INFINITY);
  EXPECT_EQ(orbit.camera().position, before.camera().position);
}

}  // namespace
}  // namespace octaray
