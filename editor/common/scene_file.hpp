// octaray scene files (JSON): what to build, from where to look, how to
// render. The CLI and the editor read and write exactly this format.
//
//   {
//     "octaray_scene": 1,
//     "generator": {"name": "terrain", "params": {"seed": 7}},
//                  // or {"svo": "file.svo"}, or {"mesh": "model.glb", "solid_fill": false}
//     "build":  {"depth": 10, "branching": 8, "dag": false},
//     "camera": {"position": [1.3, 0.95, 1.5], "target": [0.5, 0.3, 0.5],
//                "fov": 50, "near": 0.001, "far": 100,
//                "bookmarks": [{"name": "overview", "position": [2, 1, 2], "target": [0.5, 0.5, 0.5]}]},
//     "render": {"width": 1280, "height": 720, "mode": "shaded", "lod_bias": 1,
//                "max_iterations": 4096, "shadows": true, "sun_direction": [0.45, 0.8, 0.35],
//                "sun_color": [2.6, 2.45, 2.2], "ambient": [0.32, 0.36, 0.42],
//                "roughness": 0.75, "exposure": 1, "beam": true, "beam_tile": 8,
//                "reprojection": true, "refresh_period": 60, "depth_tolerance": 0.01,
//                "reprojection_verify": true}
//   }
//
// Every section and key is optional (defaults as in the structs below);
// unknown keys and out-of-range values are errors that name the key.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "octaray/builder.hpp"
#include "octaray/camera.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/render.hpp"
#include "octaray/result.hpp"

namespace octaray::editor {

inline constexpr int k_scene_file_version = 1;

// A saved viewpoint (the editor's camera bookmarks): a look-at pose.
struct Bookmark {
  std::string name;
  glm::vec3 position{1.3f, 0.95f, 1.5f};
  glm::vec3 target{0.5f, 0.3f, 0.5f};
};

struct SceneFile {
  std::string generator;           // built-in scene name (empty when `svo` or `mesh` is set)
  procgen::Params params;          // overrides; missing ones take their defaults
  std::filesystem::path svo;       // a prebuilt .svo instead of a generator (relative to the file)
  std::filesystem::path mesh;      // a glTF mesh (.gltf/.glb) to voxelise (relative to the file)
  bool solid_fill = false;         // mesh: fill it if it is closed
  int depth = 10;                  // build depth, 2^depth voxels per axis
  Branching branching = Branching::b8;
  bool dag = false;
  glm::vec3 camera_position{1.3f, 0.95f, 1.5f};
  glm::vec3 camera_target{0.5f, 0.3f, 0.5f};
  float fov_y_degrees = 50.0f;
  float near_plane = 1e-3f;
  float far_plane = 100.0f;
  std::vector<Bookmark> bookmarks;  // "camera.bookmarks"; the CLI ignores them
  int width = 1280;
  int height = 720;
  RenderSettings render{.shadows = true};
};

// The camera a scene file describes (look-at, world up +Y).
Camera scene_camera(const SceneFile& scene);

// Parses scene JSON; `what` names the source in errors ("scene.json: render.mode: ...").
Result<SceneFile> parse_scene_json(const std::string& text, const std::string& what);
// Reads a scene file; relative `svo` and `mesh` paths are taken relative to the file.
Result<SceneFile> load_scene_file(const std::filesystem::path& path);
// The JSON text of a scene (every field written, so files document
// themselves); with `folder`, `svo` and `mesh` paths are written relative to
// it (the folder of the file being saved). Throws nlohmann::json::exception
// for a path that is not UTF-8.
std::string scene_to_json(const SceneFile& scene, const std::filesystem::path& folder = {});
// Writes through a temporary file and a rename, with `svo` and `mesh` paths
// relative to the file's folder. Errors: a path that is not UTF-8, a scene
// whose text would not load again (a value past the format's bounds); the
// file is then left as it was.
Status save_scene_file(const SceneFile& scene, const std::filesystem::path& path);

}  // namespace octaray::editor
