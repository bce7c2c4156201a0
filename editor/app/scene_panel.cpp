// The Scene panel: generator, one widget per parameter drawn from the
// scene's ParamDesc list (no per-scene code), build settings, and the
// background build's progress with Cancel.
#include <algorithm>
#include <cmath>
#include <imgui.h>

#include "panels.hpp"

namespace octaray::editor {
namespace {

// One widget for `p`; true when the user changed `value`.
bool param_widget(const procgen::ParamDesc& p, glm::vec3& value) {
  const char* label = p.name.c_str();
  switch (p.type) {
    case procgen::ParamType::real:
      return ImGui::SliderFloat(label, &value.x, p.min, p.max, "%.4g", ImGuiSliderFlags_AlwaysClamp);
    case procgen::ParamType::integer: {
      int i = static_cast<int>(std::lround(value.x));
      int lo = static_cast<int>(p.min), hi = static_cast<int>(p.max);
      // A slider cannot pick one value in millions (seeds); a drag field can.
      bool changed = hi - lo <= 256 ? ImGui::SliderInt(label, &i, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp)
                                    : ImGui::DragInt(label, &i, 1.0f, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp);
      value.x = static_cast<float>(i);
      return changed;
    }
    case procgen::ParamType::boolean: {
      bool b = value.x != 0.0f;
      bool changed = ImGui::Checkbox(label, &b);
      value.x = b ? 1.0f : 0.0f;
      return changed;
    }
    case procgen::ParamType::color: {
      bool changed = ImGui::ColorEdit3(label, &value.x, ImGuiColorEditFlags_Float);
      value = glm::clamp(value, glm::vec3(p.min), glm::vec3(p.max));
      return changed;
    }
  }
  return false;
}

// The mesh on screen: its file, solid fill, and what the loader found.
void mesh_widgets(EditorState& state, UiState& ui) {
  const SceneFile& scene = state.scene();
  ImGui::TextWrapped("Mesh: %s", scene.mesh.string().c_str());
  bool solid = scene.solid_fill;
  if (ImGui::Checkbox("solid fill", &solid)) ui.report(state.set_mesh(scene.mesh, solid));
  item_help("Fill the inside of a closed mesh; a mesh with holes stays a surface");
  if (std::optional<MeshStats> m = state.build_info().mesh) {
    ImGui::Text("%llu triangles, %u primitives, %s%s", static_cast<unsigned long long>(m->triangles), m->primitives,
                m->closed ? "closed" : "open", m->solid_filled ? ", filled" : "");
    ImGui::Text("loaded in %.0f ms, %u textures", m->load_ms, m->textures);
  }
  ImGui::TextDisabled("Pick a generator to leave the mesh.");
}

void generator_widgets(EditorState& state, UiState& ui) {
  const SceneFile& scene = state.scene();
  if (!scene.svo.empty()) {
    ImGui::TextWrapped("Prebuilt tree: %s", scene.svo.string().c_str());
    ImGui::TextDisabled("Pick a generator to edit parameters.");
  }
  if (!scene.mesh.empty()) mesh_widgets(state, ui);
  if (ImGui::Button("Open glTF...")) open_mesh_dialog(state, ui);
  item_help("Voxelise a glTF 2.0 mesh (.gltf, .glb), scaled into the unit cube");
  const procgen::SceneDesc* current = procgen::find_scene(scene.generator);
  if (ImGui::BeginCombo("generator", current ? current->name.c_str() : "(none)")) {
    for (const procgen::SceneDesc& s : procgen::scenes()) {
      if (ImGui::Selectable(s.name.c_str(), &s == current)) ui.report(state.set_generator(s.name));
      item_help(s.help);
    }
    ImGui::EndCombo();
  }
  if (!current || !scene.svo.empty() || !scene.mesh.empty()) return;
  item_help(current->help);
  for (const procgen::ParamDesc& p : current->params) {
    auto it = scene.params.find(p.name);
    glm::vec3 value = it != scene.params.end() ? it->second : p.default_value;
    bool changed = param_widget(p, value);
    item_help(p.help);
    if (changed) ui.report(state.set_param(p.name, value));
  }
  if (ImGui::Button("Defaults")) state.reset_params();
}

void build_widgets(EditorState& state, UiState& ui) {
  const SceneFile& scene = state.scene();
  int depth = scene.depth;
  if (ImGui::SliderInt("depth", &depth, 1, OCTARAY_MAX_DEPTH, "%d", ImGuiSliderFlags_AlwaysClamp)) {
    ui.report(state.set_depth(depth));
  }
  item_help("2^depth voxels per axis; every level doubles the resolution (and roughly quadruples the build time)");
  branching_combo(state, ui);
  bool dag = scene.dag;
  if (ImGui::Checkbox("share identical blocks (DAG)", &dag)) ui.report(state.set_dag(dag));
}

void progress_widgets(EditorState& state) {
  BuildInfo info = state.build_info();
  if (info.running) {
    ImGui::ProgressBar(static_cast<float>(info.progress), ImVec2(-80.0f, 0.0f));
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) state.cancel_build();
  } else if (ImGui::Button("Rebuild")) {
    state.rebuild();
  }
  if (!info.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.45f, 0.35f, 1.0f), "last build: %s", info.error.c_str());
  if (state.has_volume()) {
    ImGui::Text("on screen: %s", info.label.c_str());
    ImGui::Text("built in %.0f ms, %llu nodes, %.2f MiB", info.stats.wall_ms,
                static_cast<unsigned long long>(info.stats.nodes), info.stats.bytes / (1024.0 * 1024.0));
  } else {
    ImGui::TextDisabled("building the first tree...");
  }
}

}  // namespace

void draw_scene_panel(EditorState& state, UiState& ui) {
  if (!ui.show_scene) return;
  place_panel(false, 0, 0.0f, 0.5f, 330.0f);
  if (!ImGui::Begin("Scene", &ui.show_scene)) {
    ImGui::End();
    return;
  }
  ImGui::PushItemWidth(-110.0f);
  generator_widgets(state, ui);
  section("Build");
  build_widgets(state, ui);
  progress_widgets(state);
  ImGui::PopItemWidth();
  ImGui::End();
}

}  // namespace octaray::editor
