#include "scene_source.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <cmath>
#include <string>

namespace octaray::editor {
namespace {

std::string in_quotes(std::string_view s) {
  std::string out(1, '\'');  // built up in place: GCC 12 warns (-Wrestrict) on "'" + std::string
  out.append(printable(s)).push_back('\'');
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

// The whole of `text` as one number, or nothing.
template <class T>
bool parse_number(std::string_view text, T& out) {
  text = trim(text);
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);  // from_chars rejects '+'
  if (text.empty()) return false;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), out);
  return ec == std::errc() && end == text.data() + text.size();
}

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return std::tolower(c); });
  return out;
}

std::string param_names(const procgen::SceneDesc& scene) {
  std::string out;
  for (const procgen::ParamDesc& p : scene.params) out += (out.empty() ? "" : ", ") + p.name;
  return out.empty() ? "none" : out;
}

const procgen::ParamDesc* find_param(const procgen::SceneDesc& scene, std::string_view name) {
  for (const procgen::ParamDesc& p : scene.params) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

// Applies "name=value" assignments over the scene's defaults. Unknown names
// are passed through (as zero) so that procgen::make_scene() reports them in
// its own words, like every other parameter fault.
Result<procgen::Params> apply_assignments(const procgen::SceneDesc& scene, const std::vector<std::string>& assignments) {
  procgen::Params params = procgen::default_params(scene);
  for (const std::string& assignment : assignments) {
    std::size_t eq = assignment.find('=');
    std::string_view name = trim(std::string_view(assignment).substr(0, eq));
    if (eq == std::string::npos || name.empty()) {
      return Error{"parameter " + in_quotes(assignment) + " is not name=value (parameters of " + scene.name + ": " +
                   param_names(scene) + ")"};
    }
    std::string_view text = std::string_view(assignment).substr(eq + 1);
    const procgen::ParamDesc* desc = find_param(scene, name);
    if (desc == nullptr) {
      params[std::string(name)] = glm::vec3(0.0f);
      continue;
    }
    Result<glm::vec3> value = parse_param_value(*desc, text);
    if (!value) return Error{scene.name + " parameter " + desc->name + ": " + value.error().message};
    params[desc->name] = *value;
  }
  return params;
}

}  // namespace

std::string_view param_type_name(procgen::ParamType type) {
  switch (type) {
    case procgen::ParamType::real: return "real";
    case procgen::ParamType::integer: return "integer";
    case procgen::ParamType::boolean: return "boolean";
    case procgen::ParamType::color: return "color";
  }
  return "?";
}

Result<glm::vec3> parse_param_value(const procgen::ParamDesc& desc, std::string_view text) {
  float x = 0.0f;
  switch (desc.type) {
    case procgen::ParamType::real:
      if (!parse_number(text, x)) return Error{in_quotes(text) + " is not a number"};
      return glm::vec3(x, 0.0f, 0.0f);
    case procgen::ParamType::integer: {
      // Read as a double: a float would round 16777217 to 16777216 before
      // the scene's range check sees it.
      double n = 0.0;
      if (!parse_number(text, n) || !std::isfinite(n) || n != std::round(n)) return Error{in_quotes(text) + " is not an integer"};
      if (static_cast<double>(static_cast<float>(n)) != n) {
        return Error{in_quotes(text) + " is out of range (integer parameters lie within +-2^24)"};
      }
      return glm::vec3(static_cast<float>(n), 0.0f, 0.0f);
    }
    case procgen::ParamType::boolean: {
      std::string word = lower(trim(text));
      if (word == "true" || word == "on" || word == "yes" || word == "1") return glm::vec3(1.0f, 0.0f, 0.0f);
      if (word == "false" || word == "off" || word == "no" || word == "0") return glm::vec3(0.0f);
      return Error{in_quotes(text) + " is not a boolean (true/false, on/off, yes/no, 1/0)"};
    }
    case procgen::ParamType::color: {
      std::vector<float> c;
      bool numbers = true;
      for (std::string_view rest = text;;) {
        std::size_t comma = rest.find(',');
        numbers = numbers && parse_number(rest.substr(0, comma), x);
        c.push_back(x);
        if (comma == std::string_view::npos) break;
        rest.remove_prefix(comma + 1);
      }
      if (numbers && c.size() == 1) return glm::vec3(c[0]);
      if (numbers && c.size() == 3) return glm::vec3(c[0], c[1], c[2]);
      return Error{in_quotes(text) + " is not a colour (r,g,b with 0..1 each, or one grey value)"};
    }
  }
  return Error{"unknown parameter type"};
}

std::string format_param_value(const procgen::ParamDesc& desc, glm::vec3 value) {
  auto number = [](float v) {
    std::array<char, 32> buf{};
    auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return ec == std::errc() ? std::string(buf.data(), end) : std::string("?");
  };
  switch (desc.type) {
    case procgen::ParamType::integer: return std::to_string(static_cast<long long>(std::lround(value.x)));
    case procgen::ParamType::boolean: return value.x != 0.0f ? "true" : "false";
    case procgen::ParamType::color: return number(value.x) + "," + number(value.y) + "," + number(value.z);
    case procgen::ParamType::real: break;
  }
  return number(value.x);
}

std::string builtin_scene_names() {
  std::string out;
  for (const procgen::SceneDesc& s : procgen::scenes()) out += (out.empty() ? "" : ", ") + s.name;
  return out;
}

bool has_extension(std::string_view path, std::string_view ext) {
  return path.size() > ext.size() && lower(path.substr(path.size() - ext.size())) == ext;
}

bool is_mesh_path(std::string_view spec) { return has_extension(spec, ".gltf") || has_extension(spec, ".glb"); }

Result<SceneSource> resolve_scene(std::string_view spec, const std::vector<std::string>& assignments,
                                  const SourceOptions& options) {
  if (is_mesh_path(spec)) {
    if (!assignments.empty()) {
      return Error{"parameter " + in_quotes(assignments.front()) + ": meshes have no parameters (" + std::string(spec) + ")"};
    }
    auto mesh = load_gltf_generator({.path = std::filesystem::path(spec), .solid_fill = options.solid_fill,
                                      .allow_outside_folder = options.allow_outside_folder});
    if (!mesh) return mesh.error();
    SceneSource source;
    source.kind = SceneKind::mesh;
    source.name = std::filesystem::path(spec).filename().string();
    source.mesh = (*mesh)->stats();
    source.generator = std::move(*mesh);
    return source;
  }
  const procgen::SceneDesc* desc = procgen::find_scene(spec);
  if (desc == nullptr) {
    return Error{"unknown scene " + in_quotes(spec) + " (built-in scenes: " + builtin_scene_names() + ")"};
  }
  Result<procgen::Params> params = apply_assignments(*desc, assignments);
  if (!params) return params.error();
  Result<std::unique_ptr<Generator>> generator = procgen::make_scene(desc->name, *params);
  if (!generator) {
    return Error{generator.error().message + " (parameters of " + desc->name + ": " + param_names(*desc) + ")"};
  }
  SceneSource source;
  source.kind = SceneKind::builtin;
  source.name = desc->name;
  source.desc = desc;
  source.params = std::move(*params);
  source.generator = std::move(*generator);
  return source;
}

}  // namespace octaray::editor
