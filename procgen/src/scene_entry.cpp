// Parameter description builders and readers shared by the scene files.
#include "scene_entry.hpp"

#include <cassert>
#include <cmath>
#include <utility>

namespace octaray::procgen {
namespace {

glm::vec3 lookup(const Params& params, std::string_view name) {
  const auto it = params.find(name);
  assert(it != params.end() && "factories get resolved parameter sets");
  return it == params.end() ? glm::vec3(0.0f) : it->second;
}

}  // namespace

ParamDesc real_param(std::string name, float min, float max, float value, std::string help) {
  return {std::move(name), ParamType::real, min, max, glm::vec3(value, 0.0f, 0.0f),
          std::move(help)};
}

ParamDesc integer_param(std::string name, int min, int max, int value, std::string help) {
  return {std::move(name),
          ParamType::integer,
          static_cast<float>(min),
          static_cast<float>(max),
          glm::vec3(static_cast<float>(value), 0.0f, 0.0f),
          std::move(help)};
}

ParamDesc boolean_param(std::string name, bool value, std::string help) {
  return {
      std::move(name), ParamType::boolean, 0.0f, 1.0f, glm::vec3(value ? 1.0f : 0.0f, 0.0f, 0.0f),
      std::move(help)};
}

ParamDesc color_param(std::string name, glm::vec3 value, std::string help) {
  return {std::move(name), ParamType::color, 0.0f, 1.0f, value, std::move(help)};
}

float read_real(const Params& params, std::string_view name) { return lookup(params, name).x; }

int read_integer(const Params& params, std::string_view name) {
  return static_cast<int>(std::lround(lookup(params, name).x));
}

bool read_boolean(const Params& params, std::string_view name) {
  return read_integer(params, name) != 0;
}

glm::vec3 read_color(const Params& params, std::string_view name) { return lookup(params, name); }

}  // namespace octaray::procgen
