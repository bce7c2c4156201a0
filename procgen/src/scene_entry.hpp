// octaray::procgen (private): how a built-in scene plugs into scenes.cpp.
//
// Each scene's source file owns its parameter list and its factory; the
// registry in scenes.cpp only lists them. Factories receive a complete,
// validated parameter set (every name present, every value in range).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <glm/vec3.hpp>

#include "octaray/generator.hpp"
#include "octaray/procgen/scenes.hpp"

namespace octaray::procgen {

struct SceneEntry {
  SceneDesc desc;
  std::unique_ptr<Generator> (*make)(const Params& resolved) = nullptr;
};

SceneEntry sphere_scene();
SceneEntry menger_scene();
SceneEntry terrain_scene();
SceneEntry mandelbulb_scene();
SceneEntry csg_scene();

// Parameter descriptions, one line each in the scene tables.
ParamDesc real_param(std::string name, float min, float max, float value, std::string help);
ParamDesc integer_param(std::string name, int min, int max, int value, std::string help);
ParamDesc boolean_param(std::string name, bool value, std::string help);
ParamDesc color_param(std::string name, glm::vec3 value, std::string help);

// Readers of a resolved parameter set (integers and booleans are rounded).
float read_real(const Params& params, std::string_view name);
int read_integer(const Params& params, std::string_view name);
bool read_boolean(const Params& params, std::string_view name);
glm::vec3 read_color(const Params& params, std::string_view name);

}  // namespace octaray::procgen
