// libFuzzer target for camera paths (render --path): any text must give a
// path or an Error, never a crash, undefined behaviour, a hang or a leak. A
// path that parses is sampled (its keys, between them and past both ends)
// and every pose must be one a renderer takes: a finite position, a unit
// orientation and a field of view in range, as parse_camera_path() promises.
//
// Build as for gltf_fuzz.cpp (see its top), target octaray_camera_path_fuzz:
//   build-fuzz/tests/fuzz/octaray_camera_path_fuzz build-fuzz/corpus-path tests/fuzz/corpus \
//     -max_total_time=60 -max_len=4096 -dict=tests/fuzz/path.dict
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "octaray/camera_path.hpp"

namespace {

bool renderable(const octaray::Camera& c) {
  float q = c.orientation.x * c.orientation.x + c.orientation.y * c.orientation.y + c.orientation.z * c.orientation.z +
            c.orientation.w * c.orientation.w;
  return std::isfinite(c.position.x) && std::isfinite(c.position.y) && std::isfinite(c.position.z) &&
         std::abs(q - 1.0f) < 1e-3f && c.fov_y_degrees > 0.5f && c.fov_y_degrees < 179.0f;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  auto path = octaray::parse_camera_path(text, "fuzz.json");
  if (!path) return 0;
  for (const octaray::Camera& c : octaray::sample_camera_path(*path, 9)) {
    if (!renderable(c)) std::abort();
  }
  for (double t : {-1.0, 0.0, path->duration * 0.37, path->duration, path->duration * 2.0 + 1.0}) {
    if (!renderable(octaray::camera_at(*path, t))) std::abort();
  }
  return 0;
}
