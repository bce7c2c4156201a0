// octaray::procgen: the built-in procedural scenes and their parameters.
//
// Every scene is a Generator made from a name and a Params set; each scene
// describes its parameters (name, type, range, default) so that a UI can draw
// a widget per parameter with no code of its own. Generators are pure,
// seeded and thread-safe.
#pragma once

#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>
#include <glm/vec3.hpp>

#include "octaray/generator.hpp"
#include "octaray/result.hpp"

namespace octaray::procgen {

enum class ParamType { real, integer, boolean, color };

// One knob of a scene. Scalars use value.x; colours use all three (0..1).
struct ParamDesc {
  std::string name{};        // identifier, e.g. "radius"
  ParamType type = ParamType::real;
  float min = 0.0f;        // inclusive range of each component
  float max = 1.0f;
  glm::vec3 default_value{0.0f};
  std::string help{};        // one line for tooltips and --help
};

// Parameter values by name. Missing names take their defaults.
using Params = std::map<std::string, glm::vec3, std::less<>>;

// A built-in scene: its name, a line of help and its parameters.
struct SceneDesc {
  std::string name{};
  std::string help{};
  std::vector<ParamDesc> params{};
};

// The built-in scenes: sphere, menger, terrain, mandelbulb, csg.
std::span<const SceneDesc> scenes();
// The scene called `name`, or nullptr.
const SceneDesc* find_scene(std::string_view name);
// The default scene name ("terrain"... see the README).
std::string_view default_scene();
// Every parameter of `scene` at its default.
Params default_params(const SceneDesc& scene);
// Checks names, types and ranges; the Error names the scene and parameter.
Status check_params(const SceneDesc& scene, const Params& params);
// Makes the generator of scene `name`. Errors: unknown scene, unknown
// parameter, a value out of range or not finite.
Result<std::unique_ptr<Generator>> make_scene(std::string_view name, const Params& params = {});

}  // namespace octaray::procgen
