// Camera paths: the spline passes through every key, moves smoothly between
// them, and bad files are errors that name the fault.
#include <cmath>

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include "octaray/camera_path.hpp"
#include "octaray/json_check.hpp"

namespace octaray {
namespace {

CameraPath three_keys() {
  CameraPath p;
  p.duration = 2.0;
  p.keys = {{{2.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 40.0f, 0.0},
            {{0.0f, 1.0f, 2.0f}, {0.0f, 0.0f, 0.0f}, 60.0f, 1.0},
            {{-2.0f, 1.0f, 0.0f}, {0.0f, 0.5f, 0.0f}, 60.0f, 2.0}};
  return p;
}

TEST(CameraPath, PassesThroughEveryKey) {
  CameraPath p = three_keys();
  ASSERT_TRUE(check_camera_path(p).ok());
  for (const CameraKey& k : p.keys) {
    Camera c = camera_at(p, k.time);
    Camera want = look_at(k.position, k.target, k.fov_y_degrees);
    EXPECT_LT(glm::distance(c.position, want.position), 1e-5f) << "t " << k.time;
    EXPECT_GT(glm::dot(camera_forward(c), camera_forward(want)), 0.99999f);
    EXPECT_FLOAT_EQ(c.fov_y_degrees, k.fov_y_degrees);
  }
  EXPECT_FLOAT_EQ(camera_at(p, 0.5).fov_y_degrees, 50.0f);  // linear between keys
  EXPECT_LT(glm::distance(camera_at(p, -1.0).position, p.keys[0].position), 1e-6f);  // clamped
  EXPECT_LT(glm::distance(camera_at(p, std::nan("")).position, p.keys[0].position), 1e-6f);  // NaN: the start
}

TEST(CameraPath, MovesSmoothly) {
  std::vector<Camera> frames = sample_camera_path(three_keys(), 201);
  ASSERT_EQ(frames.size(), 201u);
  // Steps of a smooth curve at even times: no jump, and neighbouring steps
  // nearly alike (continuous tangent through the middle key).
  float largest = 0.0f, turn = 0.0f;
  for (std::size_t i = 1; i + 1 < frames.size(); ++i) {
    glm::vec3 a = frames[i].position - frames[i - 1].position;
    glm::vec3 b = frames[i + 1].position - frames[i].position;
    largest = std::max(largest, glm::length(b));
    turn = std::max(turn, glm::length(b - a));
  }
  EXPECT_LT(largest, 0.05f);
  EXPECT_LT(turn, 0.01f);
}

// A path whose keys are one pose holds it bit for bit at every frame, so a
// renderer sees a still camera (and reprojection reuses every pixel).
TEST(CameraPath, EqualKeysHoldThePoseExactly) {
  CameraPath p;
  p.duration = 3.0;
  glm::vec3 position{1.45f, 1.05f, 1.75f}, target{0.5f, 0.35f, 0.5f};
  for (int k = 0; k < 3; ++k) p.keys.push_back({position, target, 50.0f, static_cast<double>(k) * 1.5});
  ASSERT_TRUE(check_camera_path(p).ok());
  Camera want = camera_at(p, 0.0);
  EXPECT_EQ(want.position, position);
  for (const Camera& c : sample_camera_path(p, 97)) {
    EXPECT_EQ(c.position, want.position);
    EXPECT_EQ(c.orientation, want.orientation);
    EXPECT_EQ(c.fov_y_degrees, want.fov_y_degrees);
  }
}

// Keys without times between timed ones are spread between those; the
// README's example (a time on the first key only) parses so.
TEST(CameraPath, UntimedKeysSpreadBetweenTimedOnes) {
  auto p = parse_camera_path(R"({"duration": 4.0, "keys": [
      {"position": [1.6, 1.0, 1.9], "target": [0.5, 0.3, 0.5], "fov": 50, "time": 0},
      {"position": [1.2, 0.9, 2.0], "target": [0.5, 0.3, 0.5]},
      {"position": [0.9, 0.8, 1.9], "target": [0.5, 0.25, 0.5]}]})",
                             "readme");
  ASSERT_TRUE(p.ok()) << p.error().message;
  EXPECT_EQ(p->keys[1].time, 2.0);
  EXPECT_EQ(p->keys[2].time, 4.0);
  auto q = parse_camera_path(R"({"duration": 9.0, "keys": [
      {"position": [1, 1, 1], "target": [0, 0, 0]},
      {"position": [2, 1, 1], "target": [0, 0, 0], "time": 6},
      {"position": [3, 1, 1], "target": [0, 0, 0]},
      {"position": [4, 1, 1], "target": [0, 0, 0]},
      {"position": [5, 1, 1], "target": [0, 0, 0]}]})",
                             "q");
  ASSERT_TRUE(q.ok()) << q.error().message;
  EXPECT_EQ(q->keys[0].time, 0.0);
  EXPECT_EQ(q->keys[2].time, 7.0);
  EXPECT_EQ(q->keys[3].time, 8.0);
  EXPECT_EQ(q->keys[4].time, 9.0);
  EXPECT_FALSE(parse_camera_path(R"({"duration": 2.0, "keys": [
      {"position": [1, 1, 1], "target": [0, 0, 0], "time": 1},
      {"position": [2, 1, 1], "target": [0, 0, 0]}]})", "late").ok());  // the first key is at 0
}

// A path too short to check still answers without reading past its keys.
TEST(CameraPath, ShortPathsGiveTheirOnlyPose) {
  CameraPath none;
  EXPECT_EQ(camera_at(none, 0.5).position, Camera{}.position);
  CameraPath one;
  one.keys.push_back({{2.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 0.0f}, 40.0f, 0.0});
  std::vector<Camera> frames = sample_camera_path(one, 3);
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[2].position, one.keys[0].position);
  EXPECT_EQ(frames[2].fov_y_degrees, 40.0f);
}

TEST(CameraPath, ParsesEvenlySpacedKeys) {
  auto p = parse_camera_path(R"({"octaray_camera_path": 1, "duration": 3,
      "keys": [{"position": [1, 1, 1], "target": [0, 0, 0]}, {"position": [2, 1, 1], "target": [0, 0, 0], "fov": 30},
               {"position": [3, 1, 1], "target": [0, 0, 0]}, {"position": [4, 1, 1], "target": [0, 0, 0]}]})",
                             "p.json");
  ASSERT_TRUE(p.ok()) << p.error().message;
  ASSERT_EQ(p->keys.size(), 4u);
  EXPECT_DOUBLE_EQ(p->keys[1].time, 1.0);
  EXPECT_DOUBLE_EQ(p->keys[3].time, 3.0);
  EXPECT_FLOAT_EQ(p->keys[1].fov_y_degrees, 30.0f);
  EXPECT_FLOAT_EQ(p->keys[0].fov_y_degrees, 50.0f);
}

TEST(CameraPath, BadInputNamesTheFault) {
  struct Case {
    const char* json;
    const char* error;
  };
  const Case cases[] = {
      {"{", "not valid JSON"},
      {R"({"duration": 1, "keys": [{"position": [0,0,1], "target": [0,0,0]}]})", "at least 2 keys"},
      {R"({"keys": []})", "duration"},
      {R"({"duration": -1, "keys": []})", "duration: must be positive"},
      {R"({"duration": 1, "keyz": []})", "keyz: unknown key"},
      {R"({"duration": 1, "keys": [{"position": [0,0,1], "target": [0,0,0]}, {"position": [0,0,2]}]})",
       "keys[1]: needs position and target"},
      {R"({"duration": 1, "keys": [{"position": [0,0,1], "target": [0,0,1]}, {"position": [0,0,2], "target": [0,0,0]}]})",
       "keys[0]: target must differ"},
      {R"({"duration": 1, "keys": [{"position": [0,0,"x"], "target": [0,0,0]}, {"position": [0,0,2], "target": [0,0,0]}]})",
       "keys[0].position: components must be numbers"},
      {R"({"duration": 1, "keys": [{"position": [0,0,1], "target": [0,0,0], "fov": 500}, {"position": [0,0,2], "target": [0,0,0]}]})",
       "keys[0].fov: must be in 1..170"},
      // Finite, but the spline between them overflowed to NaN poses.
      {R"({"duration": 1, "keys": [{"position": [3e38,0,1], "target": [0,0,0]}, {"position": [-3e38,0,2], "target": [0,0,0]}]})",
       "keys[0]: position and target must lie within -1e6..1e6"},
      {R"({"duration": 1, "keys": [{"position": [0,0,1], "target": [0,0,0], "time": 0}, {"position": [0,0,2], "target": [0,0,0], "time": 0}]})",
       "keys[1].time: times must increase"},
      {R"({"duration": 2, "keys": [{"position": [0,0,1], "target": [0,0,0], "time": 0}, {"position": [0,0,2], "target": [0,0,0], "time": 1}]})",
       "the last key is at the duration"},
  };
  for (const Case& c : cases) {
    auto p = parse_camera_path(c.json, "p.json");
    ASSERT_FALSE(p.ok()) << c.json;
    EXPECT_NE(p.error().message.find(c.error), std::string::npos) << p.error().message;
    EXPECT_EQ(p.error().message.rfind("p.json: ", 0), 0u) << p.error().message;
  }
  auto missing = load_camera_path("/nonexistent/path.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("cannot open"), std::string::npos);
}

// Every JSON file octaray reads: a key given twice is an error naming its
// path (a parser would keep one silently); so is a syntax error.
TEST(JsonCheck, DuplicateKeysAndSyntaxErrorsNameTheirPlace) {
  EXPECT_TRUE(check_json_text(R"({"a": 1, "b": [1, {"a": 2}], "c": {"a": 3}})", "f.json").ok());
  auto message = [](std::string_view text) {
    Status s = check_json_text(text, "f.json");
    return s.ok() ? std::string("accepted") : s.error().message;
  };
  EXPECT_EQ(message(R"({"a": 1, "a": 2})"), "f.json: a: duplicate key");
  EXPECT_EQ(message(R"({"keys": [{"t": 0}, {"t": 1, "fov": 40, "fov": 50}]})"), "f.json: keys[1].fov: duplicate key");
  EXPECT_EQ(message(R"({"render": {"x": [[1], [2, {"y": 1, "y": 1}]]}})"), "f.json: render.x[1][1].y: duplicate key");
  EXPECT_EQ(message(R"({"a": 1,)"), "f.json: not valid JSON (at byte 9)");  // the end of the text
  auto path = parse_camera_path(R"({"duration": 1, "duration": 2, "keys": []})", "p.json");
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.error().message, "p.json: duration: duplicate key");
}

// Names quoted in messages keep every byte visible: a NUL no longer cuts
// the message short, an escape sequence is not sent to the terminal.
TEST(JsonCheck, QuotedNamesArePrintable) {
  EXPECT_EQ(printable(std::string("sph\0ere\x1b[2J\x7f\n", 13)), "sph\\x00ere\\x1b[2J\\x7f\\x0a");
  EXPECT_EQ(printable("r\xc3\xa9gion"), "r\xc3\xa9gion");  // UTF-8 stays as it is
  auto path = parse_camera_path(R"({"dur\u0000ation": 1})", "p.json");
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.error().message, "p.json: dur\\x00ation: unknown key");
}

}  // namespace
}  // namespace octaray
