#include "scene_file.hpp"

#include "octaray/atomic_file.hpp"
#include "octaray/json_check.hpp"

#include <cmath>
#include <sstream>

#include <nlohmann/json.hpp>

namespace octaray::editor {
namespace {

using Json = nlohmann::ordered_json;

// Reads one JSON object field by field, so that every unknown key and bad
// value is reported with its dotted path.
class Reader {
 public:
  Reader(const Json& object, std::string path) : object_(object), path_(std::move(path)) {}

  Status check_object() const {
    if (!object_.is_object()) return Error{where("") + "must be an object"};
    return {};
  }
  Status unknown_keys(std::initializer_list<const char*> known) const {
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      bool ok = false;
      for (const char* k : known) ok = ok || it.key() == k;
      if (!ok) return Error{where(it.key()) + "unknown key"};
    }
    return {};
  }
  bool has(const char* key) const { return object_.contains(key); }
  const Json& at(const char* key) const { return object_.at(key); }
  std::string where(const std::string& key) const {
    std::string k = printable(key);  // keys come from the file
    std::string p = path_.empty() ? k : k.empty() ? path_ : path_ + "." + k;
    return p.empty() ? "" : p + ": ";
  }

  Status number(const char* key, float& out, double lo, double hi) const {
    if (!has(key)) return {};
    const Json& v = at(key);
    if (!v.is_number()) return Error{where(key) + "must be a number"};
    double d = v.get<double>();
    // Checked as the float it becomes: a saved float (0.0001f is
    // 9.99999975e-05) reads back within the bounds it was read within.
    float f = static_cast<float>(d);
    if (!std::isfinite(d) || f < static_cast<float>(lo) || f > static_cast<float>(hi)) {
      return Error{where(key) + "must be in " + num(lo) + ".." + num(hi)};
    }
    out = f;
    return {};
  }
  Status integer(const char* key, int& out, long lo, long hi) const {
    if (!has(key)) return {};
    const Json& v = at(key);
    if (!v.is_number_integer()) return Error{where(key) + "must be an integer"};
    long i = v.get<long>();
    if (i < lo || i > hi) return Error{where(key) + "must be in " + std::to_string(lo) + ".." + std::to_string(hi)};
    out = static_cast<int>(i);
    return {};
  }
  Status boolean(const char* key, bool& out) const {
    if (!has(key)) return {};
    if (!at(key).is_boolean()) return Error{where(key) + "must be true or false"};
    out = at(key).get<bool>();
    return {};
  }
  Status vec3(const char* key, glm::vec3& out, double lo, double hi) const {
    if (!has(key)) return {};
    const Json& v = at(key);
    if (!v.is_array() || v.size() != 3) return Error{where(key) + "must be [x, y, z]"};
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number() || !std::isfinite(v[i].get<double>()) || v[i].get<double>() < lo || v[i].get<double>() > hi) {
        return Error{where(key) + "components must be numbers in " + num(lo) + ".." + num(hi)};
      }
      out[i] = v[i].get<float>();
    }
    return {};
  }

 private:
  static std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  const Json& object_;
  std::string path_;
};

#define OCTARAY_TRY(expr)            \
  if (Status s_ = (expr); !s_) {     \
    return s_.error();               \
  }

Status read_generator(const Reader& r, SceneFile& scene) {
  OCTARAY_TRY(r.check_object());
  OCTARAY_TRY(r.unknown_keys({"name", "params", "svo", "mesh", "solid_fill"}));
  if (int(r.has("name")) + int(r.has("svo")) + int(r.has("mesh")) != 1) {
    return Error{r.where("") + "needs exactly one of \"name\", \"svo\" or \"mesh\""};
  }
  if (!r.has("mesh") && r.has("solid_fill")) return Error{r.where("solid_fill") + "applies to \"mesh\" only"};
  if ((r.has("svo") || r.has("mesh")) && r.has("params")) return Error{r.where("params") + "applies to \"name\" only"};
  if (r.has("mesh")) {
    if (!r.at("mesh").is_string() || r.at("mesh").get<std::string>().empty()) return Error{r.where("mesh") + "must be a path"};
    scene.mesh = r.at("mesh").get<std::string>();
    return r.boolean("solid_fill", scene.solid_fill);
  }
  if (r.has("svo")) {
    if (!r.at("svo").is_string() || r.at("svo").get<std::string>().empty()) return Error{r.where("svo") + "must be a path"};
    scene.svo = r.at("svo").get<std::string>();
    return {};
  }
  if (!r.at("name").is_string()) return Error{r.where("name") + "must be a scene name"};
  scene.generator = r.at("name").get<std::string>();
  const procgen::SceneDesc* desc = procgen::find_scene(scene.generator);
  if (!desc) return Error{r.where("name") + "unknown scene '" + printable(scene.generator) + "'"};
  if (!r.has("params")) return {};
  const Json& params = r.at("params");
  if (!params.is_object()) return Error{r.where("params") + "must be an object"};
  for (auto it = params.begin(); it != params.end(); ++it) {
    std::string key = r.where("params." + it.key());
    const procgen::ParamDesc* p = nullptr;
    for (const auto& d : desc->params) p = d.name == it.key() ? &d : p;
    if (!p) return Error{key + "unknown parameter of scene '" + printable(scene.generator) + "'"};
    glm::vec3 value(0.0f);
    if (p->type == procgen::ParamType::color) {
      Reader one(params, r.where("params").empty() ? "params" : "generator.params");
      OCTARAY_TRY(one.vec3(it.key().c_str(), value, p->min, p->max));
    } else if (p->type == procgen::ParamType::boolean) {
      if (!it->is_boolean()) return Error{key + "must be true or false"};
      value.x = it->get<bool>() ? 1.0f : 0.0f;
    } else {
      if (!it->is_number() || (p->type == procgen::ParamType::integer && !it->is_number_integer())) {
        return Error{key + "must be " + (p->type == procgen::ParamType::integer ? "an integer" : "a number")};
      }
      value.x = it->get<float>();
    }
    scene.params[it.key()] = value;
  }
  if (Status s = procgen::check_params(*desc, scene.params); !s) return Error{r.where("params") + s.error().message};
  return {};
}

Status read_build(const Reader& r, SceneFile& scene) {
  OCTARAY_TRY(r.check_object());
  OCTARAY_TRY(r.unknown_keys({"depth", "branching", "dag"}));
  OCTARAY_TRY(r.integer("depth", scene.depth, 1, OCTARAY_MAX_DEPTH));
  int branching = static_cast<int>(scene.branching);
  OCTARAY_TRY(r.integer("branching", branching, 0, 1 << 20));
  auto b = branching_from_int(branching);
  if (!b) return Error{r.where("branching") + b.error().message};
  scene.branching = *b;
  return r.boolean("dag", scene.dag);
}

Status read_bookmarks(const Reader& r, const Json& list, SceneFile& scene) {
  if (!list.is_array()) return Error{r.where("bookmarks") + "must be an array"};
  for (std::size_t i = 0; i < list.size(); ++i) {
    Reader b(list[i], "camera.bookmarks[" + std::to_string(i) + "]");
    Bookmark mark;
    OCTARAY_TRY(b.check_object());
    OCTARAY_TRY(b.unknown_keys({"name", "position", "target"}));
    if (b.has("name")) {
      if (!b.at("name").is_string()) return Error{b.where("name") + "must be a string"};
      mark.name = b.at("name").get<std::string>();
    }
    OCTARAY_TRY(b.vec3("position", mark.position, -1e6, 1e6));
    OCTARAY_TRY(b.vec3("target", mark.target, -1e6, 1e6));
    if (mark.position == mark.target) return Error{b.where("target") + "must differ from position"};
    scene.bookmarks.push_back(std::move(mark));
  }
  return {};
}

Status read_camera(const Reader& r, SceneFile& scene) {
  OCTARAY_TRY(r.check_object());
  OCTARAY_TRY(r.unknown_keys({"position", "target", "fov", "near", "far", "bookmarks"}));
  OCTARAY_TRY(r.vec3("position", scene.camera_position, -1e6, 1e6));
  OCTARAY_TRY(r.vec3("target", scene.camera_target, -1e6, 1e6));
  if (scene.camera_position == scene.camera_target) return Error{r.where("target") + "must differ from position"};
  OCTARAY_TRY(r.number("fov", scene.fov_y_degrees, 1.0, 170.0));
  OCTARAY_TRY(r.number("near", scene.near_plane, 0.0, 1e6));
  OCTARAY_TRY(r.number("far", scene.far_plane, 1e-6, 1e9));
  if (!(scene.far_plane > scene.near_plane)) return Error{r.where("far") + "must be greater than near"};
  if (r.has("bookmarks")) return read_bookmarks(r, r.at("bookmarks"), scene);
  return {};
}

Status read_render(const Reader& r, SceneFile& scene) {
  OCTARAY_TRY(r.check_object());
  OCTARAY_TRY(r.unknown_keys({"width", "height", "mode", "lod_bias", "max_iterations", "shadows", "sun_direction",
                              "sun_color", "ambient", "roughness", "exposure", "beam", "beam_tile", "reprojection",
                              "refresh_period", "depth_tolerance", "reprojection_verify"}));
  RenderSettings& s = scene.render;
  OCTARAY_TRY(r.integer("width", scene.width, 1, 16384));
  OCTARAY_TRY(r.integer("height", scene.height, 1, 16384));
  if (r.has("mode")) {
    if (!r.at("mode").is_string()) return Error{r.where("mode") + "must be a string"};
    auto mode = render_mode_from_string(r.at("mode").get<std::string>());
    if (!mode) return Error{r.where("mode") + mode.error().message};
    s.mode = *mode;
  }
  OCTARAY_TRY(r.number("lod_bias", s.lod_bias, 0.0, 64.0));
  OCTARAY_TRY(r.integer("max_iterations", s.max_iterations, 1, 1 << 20));
  OCTARAY_TRY(r.boolean("shadows", s.shadows));
  OCTARAY_TRY(r.vec3("sun_direction", s.sun_direction, -1e3, 1e3));
  OCTARAY_TRY(r.vec3("sun_color", s.sun_color, 0.0, 1e3));
  OCTARAY_TRY(r.vec3("ambient", s.ambient, 0.0, 1e3));
  OCTARAY_TRY(r.number("roughness", s.roughness, 0.05, 1.0));
  OCTARAY_TRY(r.number("exposure", s.exposure, 1e-3, 1e3));
  OCTARAY_TRY(r.boolean("beam", s.beam));
  OCTARAY_TRY(r.integer("beam_tile", s.beam_tile, 1, 64));
  OCTARAY_TRY(r.boolean("reprojection", s.reprojection));
  OCTARAY_TRY(r.integer("refresh_period", s.refresh_period, 0, 1000000));
  OCTARAY_TRY(r.number("depth_tolerance", s.depth_tolerance, 1e-4, 1.0));
  OCTARAY_TRY(r.boolean("reprojection_verify", s.reprojection_verify));
  if (Status st = check_settings(s); !st) return Error{r.where("") + st.error().message};
  return {};
}

Json vec_json(glm::vec3 v) { return Json::array({v.x, v.y, v.z}); }

}  // namespace

Camera scene_camera(const SceneFile& scene) {
  Camera c = look_at(scene.camera_position, scene.camera_target, scene.fov_y_degrees);
  c.near_plane = scene.near_plane;
  c.far_plane = scene.far_plane;
  return c;
}

Result<SceneFile> parse_scene_json(const std::string& text, const std::string& what) {
  if (Status s = check_json_text(text, what); !s) return s.error();
  Json root = Json::parse(text, nullptr, false);
  if (root.is_discarded()) return Error{what + ": not valid JSON"};
  Reader top(root, "");
  SceneFile scene;
  scene.generator = std::string(procgen::default_scene());
  auto fail = [&](const Status& s) { return Error{what + ": " + s.error().message}; };
  if (Status s = top.check_object(); !s) return fail(s);
  if (Status s = top.unknown_keys({"octaray_scene", "generator", "build", "camera", "render"}); !s) return fail(s);
  if (!top.has("octaray_scene")) {
    return Error{what + ": not an octaray scene file (no \"octaray_scene\": " + std::to_string(k_scene_file_version) + " marker)"};
  }
  int version = k_scene_file_version;
  if (Status s = top.integer("octaray_scene", version, k_scene_file_version, k_scene_file_version); !s) return fail(s);
  if (top.has("generator")) {
    scene.generator.clear();
    if (Status s = read_generator(Reader(top.at("generator"), "generator"), scene); !s) return fail(s);
  }
  if (top.has("build")) {
    if (Status s = read_build(Reader(top.at("build"), "build"), scene); !s) return fail(s);
  }
  if (top.has("camera")) {
    if (Status s = read_camera(Reader(top.at("camera"), "camera"), scene); !s) return fail(s);
  }
  if (top.has("render")) {
    if (Status s = read_render(Reader(top.at("render"), "render"), scene); !s) return fail(s);
  }
  return scene;
}

Result<SceneFile> load_scene_file(const std::filesystem::path& path) {
  auto text = read_file(path);
  if (!text) return text.error();
  auto scene = parse_scene_json(*text, path.string());
  if (scene && !scene->svo.empty() && scene->svo.is_relative()) scene->svo = path.parent_path() / scene->svo;
  if (scene && !scene->mesh.empty() && scene->mesh.is_relative()) scene->mesh = path.parent_path() / scene->mesh;
  return scene;
}

namespace {

// `file` as a scene saved in `folder` names it. An absolute path stays as it
// is; a relative one (to the working folder) is written relative to `folder`
// through both folders' real paths (symlinks resolved, so ".." climbs where
// the loader's will), and absolute where that does not name the same file.
std::string path_from(const std::filesystem::path& file, const std::filesystem::path& folder) {
  if (folder.empty() || file.is_absolute()) return file.string();
  std::error_code ec;
  std::filesystem::path abs = std::filesystem::absolute(file, ec);
  if (ec) return file.string();
  std::filesystem::path rel = std::filesystem::relative(abs, folder, ec);
  if (ec || rel.empty()) return abs.lexically_normal().string();
  std::error_code missing;
  bool same = !std::filesystem::exists(abs, missing) || std::filesystem::equivalent(folder / rel, abs, ec);
  return same && !ec ? rel.string() : abs.lexically_normal().string();
}

}  // namespace

std::string scene_to_json(const SceneFile& scene, const std::filesystem::path& folder) {
  Json root;
  root["octaray_scene"] = k_scene_file_version;
  Json generator;
  if (!scene.svo.empty()) {
    generator["svo"] = path_from(scene.svo, folder);
  } else if (!scene.mesh.empty()) {
    generator["mesh"] = path_from(scene.mesh, folder);
    generator["solid_fill"] = scene.solid_fill;
  } else {
    generator["name"] = scene.generator;
    Json params = Json::object();
    if (const procgen::SceneDesc* desc = procgen::find_scene(scene.generator)) {
      for (const auto& p : desc->params) {
        auto it = scene.params.find(p.name);
        glm::vec3 v = it != scene.params.end() ? it->second : p.default_value;
        if (p.type == procgen::ParamType::color) params[p.name] = vec_json(v);
        else if (p.type == procgen::ParamType::boolean) params[p.name] = v.x != 0.0f;
        else if (p.type == procgen::ParamType::integer) params[p.name] = static_cast<long>(std::lround(v.x));
        else params[p.name] = v.x;
      }
    }
    generator["params"] = params;
  }
  root["generator"] = generator;
  root["build"] = {{"depth", scene.depth}, {"branching", static_cast<int>(scene.branching)}, {"dag", scene.dag}};
  Json bookmarks = Json::array();
  for (const Bookmark& b : scene.bookmarks) {
    bookmarks.push_back({{"name", b.name}, {"position", vec_json(b.position)}, {"target", vec_json(b.target)}});
  }
  root["camera"] = {{"position", vec_json(scene.camera_position)}, {"target", vec_json(scene.camera_target)},
                    {"fov", scene.fov_y_degrees}, {"near", scene.near_plane}, {"far", scene.far_plane},
                    {"bookmarks", bookmarks}};
  const RenderSettings& s = scene.render;
  root["render"] = {{"width", scene.width}, {"height", scene.height}, {"mode", std::string(to_string(s.mode))},
                    {"lod_bias", s.lod_bias}, {"max_iterations", s.max_iterations}, {"shadows", s.shadows},
                    {"sun_direction", vec_json(s.sun_direction)}, {"sun_color", vec_json(s.sun_color)},
                    {"ambient", vec_json(s.ambient)}, {"roughness", s.roughness}, {"exposure", s.exposure},
                    {"beam", s.beam}, {"beam_tile", s.beam_tile}, {"reprojection", s.reprojection},
                    {"refresh_period", s.refresh_period}, {"depth_tolerance", s.depth_tolerance},
                    {"reprojection_verify", s.reprojection_verify}};
  return root.dump(2) + "\n";
}

Status save_scene_file(const SceneFile& scene, const std::filesystem::path& path) {
  std::string text;
  try {
    text = scene_to_json(scene, path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path());
  } catch (const Json::exception& e) {  // a path that is not UTF-8: JSON cannot hold it
    return Error{path.string() + ": not saved: " + e.what()};
  }
  // What is written must load again: a value past the format's bounds (a
  // camera flown beyond 1e6) is refused here, before the old file is replaced.
  if (auto again = parse_scene_json(text, path.string()); !again) {
    return Error{"not saved (the file would not load): " + again.error().message};
  }
  return write_file_atomic(path, text);
}

}  // namespace octaray::editor
