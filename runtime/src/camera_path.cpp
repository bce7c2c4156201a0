#include "octaray/camera_path.hpp"
#include "octaray/json_check.hpp"

#include "finite.hpp"
#include "octaray/atomic_file.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

namespace octaray {
namespace {

using Json = nlohmann::json;

// Uniform Catmull-Rom through p1 (u = 0) and p2 (u = 1).
// Written in offsets from p1, so a held pose (equal keys) gives p1 exactly
// at every u: a still camera stays bit for bit still (reprojection then
// reuses every pixel as it is).
glm::vec3 catmull_rom(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2, glm::vec3 p3, float u) {
  float u2 = u * u, u3 = u2 * u;
  glm::vec3 d0 = p0 - p1, d2 = p2 - p1, d3 = p3 - p1;
  return p1 + 0.5f * ((d2 - d0) * u + (2.0f * d0 + 4.0f * d2 - d3) * u2 + (d3 - d0 - 3.0f * d2) * u3);
}

Result<glm::vec3> read_vec3(const Json& v, const std::string& where) {
  if (!v.is_array() || v.size() != 3) return Error{where + ": must be [x, y, z]"};
  glm::vec3 out;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) return Error{where + ": components must be numbers"};
    out[i] = v[i].get<float>();
  }
  if (!finite(out)) return Error{where + ": components must be finite"};
  return out;
}

}  // namespace

Status check_camera_path(const CameraPath& path) {
  if (path.keys.size() < 2) return Error{"a camera path needs at least 2 keys"};
  if (!(path.duration > 0.0 && std::isfinite(path.duration))) return Error{"duration must be a positive number of seconds"};
  for (std::size_t i = 0; i < path.keys.size(); ++i) {
    const CameraKey& k = path.keys[i];
    std::string where = "keys[" + std::to_string(i) + "]";
    if (!finite(k.position) || !finite(k.target)) return Error{where + ": position and target must be finite"};
    // As a scene file's camera: the spline between keys stays finite.
    auto far = [](glm::vec3 v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}) > 1e6f; };
    if (far(k.position) || far(k.target)) return Error{where + ": position and target must lie within -1e6..1e6"};
    if (k.position == k.target) return Error{where + ": target must differ from position"};
    if (!(k.fov_y_degrees >= 1.0f && k.fov_y_degrees <= 170.0f)) return Error{where + ".fov: must be in 1..170"};
    if (i == 0 && k.time != 0.0) return Error{where + ".time: the first key is at 0"};
    if (i > 0 && !(k.time > path.keys[i - 1].time)) return Error{where + ".time: times must increase"};
  }
  if (std::abs(path.keys.back().time - path.duration) > 1e-9 * path.duration) {
    return Error{"keys[" + std::to_string(path.keys.size() - 1) + "].time: the last key is at the duration"};
  }
  return {};
}

Camera camera_at(const CameraPath& path, double t) {
  const std::vector<CameraKey>& k = path.keys;
  if (k.empty()) return Camera{};
  if (k.size() == 1) return look_at(k[0].position, k[0].target, k[0].fov_y_degrees);
  t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, path.duration);
  std::size_t i = 0;
  while (i + 2 < k.size() && t > k[i + 1].time) ++i;
  auto at = [&](std::ptrdiff_t j) -> const CameraKey& {
    return k[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(j, 0, static_cast<std::ptrdiff_t>(k.size()) - 1))];
  };
  auto s = static_cast<std::ptrdiff_t>(i);
  float u = static_cast<float>((t - k[i].time) / (k[i + 1].time - k[i].time));
  u = std::clamp(u, 0.0f, 1.0f);
  glm::vec3 position = catmull_rom(at(s - 1).position, at(s).position, at(s + 1).position, at(s + 2).position, u);
  glm::vec3 target = catmull_rom(at(s - 1).target, at(s).target, at(s + 1).target, at(s + 2).target, u);
  float fov = k[i].fov_y_degrees + (k[i + 1].fov_y_degrees - k[i].fov_y_degrees) * u;
  if (position == target) target = position + (k[i + 1].target - k[i + 1].position);  // a degenerate blend
  return look_at(position, target, fov);
}

std::vector<Camera> sample_camera_path(const CameraPath& path, int frames) {
  std::vector<Camera> out;
  for (int i = 0; i < frames; ++i) {
    double t = frames > 1 ? path.duration * static_cast<double>(i) / static_cast<double>(frames - 1) : 0.0;
    out.push_back(camera_at(path, t));
  }
  return out;
}

Result<CameraPath> parse_camera_path(const std::string& text, const std::string& what) {
  if (Status s = check_json_text(text, what); !s) return s.error();
  Json root = Json::parse(text, nullptr, false);
  auto fail = [&](const std::string& m) { return Error{what + ": " + m}; };
  if (root.is_discarded()) return fail("not valid JSON");
  if (!root.is_object()) return fail("must be a JSON object");
  for (auto it = root.begin(); it != root.end(); ++it) {
    if (it.key() != "octaray_camera_path" && it.key() != "duration" && it.key() != "keys") return fail(printable(it.key()) + ": unknown key");
  }
  if (root.contains("octaray_camera_path") && root["octaray_camera_path"] != 1) return fail("octaray_camera_path: unsupported version");
  CameraPath path;
  if (!root.contains("duration") || !root["duration"].is_number()) return fail("duration: a number of seconds is required");
  path.duration = root["duration"].get<double>();
  if (!(path.duration > 0.0 && std::isfinite(path.duration))) return fail("duration: must be positive");
  if (!root.contains("keys") || !root["keys"].is_array() || root["keys"].size() < 2) return fail("keys: at least 2 keys are required");
  const Json& keys = root["keys"];
  for (std::size_t i = 0; i < keys.size(); ++i) {
    std::string where = "keys[" + std::to_string(i) + "]";
    const Json& j = keys[i];
    if (!j.is_object()) return fail(where + ": must be an object");
    CameraKey key;
    key.time = std::numeric_limits<double>::quiet_NaN();  // not given
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string& name = it.key();
      if (name == "position" || name == "target") {
        auto v = read_vec3(*it, where + "." + name);
        if (!v) return fail(v.error().message);
        (name == "position" ? key.position : key.target) = *v;
      } else if (name == "fov" || name == "time") {
        if (!it->is_number()) return fail(where + "." + name + ": must be a number");
        if (name == "fov") key.fov_y_degrees = it->get<float>();
        else key.time = it->get<double>();
      } else {
        return fail(where + "." + printable(name) + ": unknown key");
      }
    }
    if (!j.contains("position") || !j.contains("target")) return fail(where + ": needs position and target");
    path.keys.push_back(key);
  }
  // Keys without a time: the first at 0, the last at the duration, and
  // each run between two timed keys spread evenly between them.
  std::vector<CameraKey>& k = path.keys;
  if (std::isnan(k.front().time)) k.front().time = 0.0;
  if (std::isnan(k.back().time)) k.back().time = path.duration;
  for (std::size_t i = 1; i < k.size(); ++i) {
    if (!std::isnan(k[i].time)) continue;
    std::size_t j = i;  // the next timed key
    while (std::isnan(k[j].time)) ++j;
    double t0 = k[i - 1].time, t1 = k[j].time;
    for (std::size_t m = i; m < j; ++m) {
      k[m].time = t0 + (t1 - t0) * static_cast<double>(m - i + 1) / static_cast<double>(j - i + 1);
    }
    i = j;
  }
  if (Status s = check_camera_path(path); !s) return fail(s.error().message);
  return path;
}

Result<CameraPath> load_camera_path(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  return parse_camera_path(*text, path.string());
}

}  // namespace octaray
