// octaray editor/CLI: turns what a user typed (a scene name and "name=value"
// parameter overrides) into a Generator. Shared by the `octaray` CLI and the
// editor so that both accept exactly the same scenes and parameter syntax.
//
// A scene source is a built-in procgen scene or a glTF mesh (.gltf/.glb,
// voxelised by octaray::import); callers only see a SceneSource either way.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "octaray/generator.hpp"
#include "octaray/gltf.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/result.hpp"

namespace octaray::editor {

// Where a scene came from.
enum class SceneKind { builtin, mesh };

// How a mesh source is voxelised (ignored for built-in scenes).
struct SourceOptions {
  bool solid_fill = false;            // fill closed meshes (MeshDesc::solid_fill)
  bool allow_outside_folder = false;  // URIs may name files outside the mesh's folder (MeshDesc)
};

// A resolved scene: ready to hand to octaray::build().
struct SceneSource {
  SceneKind kind = SceneKind::builtin;
  std::string name;                       // built-in scene name ("sphere"), or the mesh's file name
  const procgen::SceneDesc* desc = nullptr;  // the scene's parameter list (built-ins; null for meshes)
  procgen::Params params;                 // every parameter, defaults filled in (built-ins)
  std::optional<MeshStats> mesh;          // what the loader found (meshes)
  std::unique_ptr<Generator> generator;   // never null on success
};

// True where `path` is a name followed by `ext` (".svo"; lower case), in
// any letter case (tree.SVO).
bool has_extension(std::string_view path, std::string_view ext);
// True for paths the mesh loader reads (.gltf, .glb; any letter case).
bool is_mesh_path(std::string_view spec);

// Resolves `spec` (a built-in scene name, or a .gltf/.glb path) with
// `assignments` ("name=value", later ones win; built-ins only). Errors name
// the scene or parameter: an unknown scene (the message lists the known
// ones), a malformed assignment, a value that is not a number, what
// procgen::make_scene() rejects (unknown name, out of range), or what the
// glTF loader rejects (missing file, broken JSON, ...).
Result<SceneSource> resolve_scene(std::string_view spec, const std::vector<std::string>& assignments,
                                  const SourceOptions& options = {});

// "sphere, menger, ..." : the built-in scene names in procgen's order.
std::string builtin_scene_names();

// Parses one parameter value as `desc.type` says: real takes a number,
// integer a whole number, boolean true/false/on/off/yes/no/1/0, color "r,g,b"
// (0..1 each) or one number for grey. Range checks are procgen's job.
Result<glm::vec3> parse_param_value(const procgen::ParamDesc& desc, std::string_view text);

// A value as parse_param_value() reads it back ("0.375", "7", "true", "1,0.5,0").
std::string format_param_value(const procgen::ParamDesc& desc, glm::vec3 value);

// Names of a type as the help text shows them ("real", "integer", ...).
std::string_view param_type_name(procgen::ParamType type);

}  // namespace octaray::editor
