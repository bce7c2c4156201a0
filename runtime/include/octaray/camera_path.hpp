// octaray: camera paths, for rendering and measuring any sequence of frames
// (`octaray render --path`, `octaray bench`, the reprojection tests).
//
// A path is a list of key poses (a look-at position and target, and a field
// of view) over a duration. Between keys, position and target follow a
// Catmull-Rom spline (the curve passes through every key with a continuous
// tangent: a smooth flight) and the field of view is linear. JSON form:
//
//   {
//     "octaray_camera_path": 1,
//     "duration": 4.0,                     // seconds, > 0
//     "keys": [                             // at least 2
//       {"position": [1.6, 1.0, 1.9], "target": [0.5, 0.3, 0.5], "fov": 50, "time": 0},
//       {"position": [1.2, 0.8, 2.0], "target": [0.5, 0.3, 0.5]}
//     ]
//   }
//
// "fov" defaults to 50 degrees; "time" (seconds) is optional on every key:
// the first key is at 0 and the last at the duration (a time given there
// must say so), and keys without a time are spread evenly between the timed
// keys around them. Times must increase. Unknown keys and bad values are
// errors naming them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "octaray/camera.hpp"
#include "octaray/result.hpp"

namespace octaray {

struct CameraKey {
  glm::vec3 position{1.3f, 0.95f, 1.5f};
  glm::vec3 target{0.5f, 0.3f, 0.5f};
  float fov_y_degrees = 50.0f;
  double time = 0.0;  // seconds from the start
};

struct CameraPath {
  std::vector<CameraKey> keys{};  // times increasing, the first at 0
  double duration = 1.0;        // seconds; the last key's time
};

// Checks a path made in code: >= 2 keys, finite values, position != target,
// fov in 1..170, times from 0 increasing to `duration`.
Status check_camera_path(const CameraPath& path);

// The pose at time t (clamped to [0, duration]; NaN reads as 0). A path that
// check_camera_path() would reject for having fewer than 2 keys gives its
// one key's pose, or with no key a default Camera.
Camera camera_at(const CameraPath& path, double t);
// `frames` poses evenly over the path: frame i at duration * i / (frames - 1)
// (one frame: the start).
std::vector<Camera> sample_camera_path(const CameraPath& path, int frames);

// JSON text (above); `what` names the source in errors ("path.json: keys[1].fov: ...").
Result<CameraPath> parse_camera_path(const std::string& text, const std::string& what);
Result<CameraPath> load_camera_path(const std::filesystem::path& path);

}  // namespace octaray
