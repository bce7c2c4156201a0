// The registry of built-in scenes, parameter validation and make_scene().
#include "octaray/procgen/scenes.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "scene_entry.hpp"

namespace octaray::procgen {
namespace {

const std::vector<SceneEntry>& registry() {
  // Function-local statics: built once, thread-safe, never modified.
  static const std::vector<SceneEntry> entries = {sphere_scene(), menger_scene(), terrain_scene(),
                                                  mandelbulb_scene(), csg_scene()};
  return entries;
}

const std::vector<SceneDesc>& descs() {
  static const std::vector<SceneDesc> list = [] {
    std::vector<SceneDesc> out;
    for (const SceneEntry& e : registry()) out.push_back(e.desc);
    return out;
  }();
  return list;
}

const ParamDesc* find_param(const SceneDesc& scene, std::string_view name) {
  const auto it = std::find_if(scene.params.begin(), scene.params.end(),
                               [&](const ParamDesc& p) { return p.name == name; });
  return it == scene.params.end() ? nullptr : &*it;
}

Error param_error(const SceneDesc& scene, std::string_view param, std::string_view what) {
  std::ostringstream out;
  out << "scene '" << scene.name << "': parameter '" << param << "' " << what;
  return {out.str()};
}

// Checks one value against its description; empty string when it is fine.
std::string value_problem(const ParamDesc& desc, glm::vec3 value) {
  const int components = desc.type == ParamType::color ? 3 : 1;
  for (int i = 0; i < components; ++i) {
    std::ostringstream out;
    out.precision(10);  // whole numbers up to 2^24 print in full (seed 16777217, not 1.67772e+07)
    if (!std::isfinite(value[i])) {
      out << "is not a finite number";
      return out.str();
    }
    if (value[i] < desc.min || value[i] > desc.max) {
      out << "= " << value[i] << " is out of range [" << desc.min << ", " << desc.max << "]";
      return out.str();
    }
  }
  return {};
}

std::string scene_list() {
  std::string names;
  for (const SceneDesc& d : descs()) names += (names.empty() ? "" : ", ") + d.name;
  return names;
}

}  // namespace

std::span<const SceneDesc> scenes() { return descs(); }

const SceneDesc* find_scene(std::string_view name) {
  const auto& list = descs();
  const auto it =
      std::find_if(list.begin(), list.end(), [&](const SceneDesc& d) { return d.name == name; });
  return it == list.end() ? nullptr : &*it;
}

std::string_view default_scene() { return "terrain"; }

Params default_params(const SceneDesc& scene) {
  Params params;
  for (const ParamDesc& p : scene.params) params[p.name] = p.default_value;
  return params;
}

Status check_params(const SceneDesc& scene, const Params& params) {
  for (const auto& [name, value] : params) {
    const ParamDesc* desc = find_param(scene, name);
    if (desc == nullptr) return param_error(scene, name, "is unknown");
    const std::string problem = value_problem(*desc, value);
    if (!problem.empty()) return param_error(scene, name, problem);
  }
  return {};
}

Result<std::unique_ptr<Generator>> make_scene(std::string_view name, const Params& params) {
  const auto& entries = registry();
  const auto it = std::find_if(entries.begin(), entries.end(),
                               [&](const SceneEntry& e) { return e.desc.name == name; });
  if (it == entries.end()) {
    return Error{"unknown scene '" + printable(name) + "' (built-in: " + scene_list() + ")"};
  }
  if (Status status = check_params(it->desc, params); !status) return status.error();
  Params resolved = default_params(it->desc);
  for (const auto& [key, value] : params) resolved[key] = value;
  return it->make(resolved);
}

}  // namespace octaray::procgen
