// The Camera panel: the fly camera's physics (FlyCameraDesc), field of view,
// collision, and bookmarks (saved in the scene file).
#include <imgui.h>
#include <imgui_stdlib.h>

#include "panels.hpp"

namespace octaray::editor {
namespace {

constexpr ImGuiSliderFlags k_log = ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp;

void physics_widgets(EditorState& state, UiState& ui) {
  FlyCameraDesc d = state.fly_desc();
  bool changed = false;
  changed |= ImGui::SliderFloat("mass", &d.mass, 0.05f, 50.0f, "%.3g kg", k_log);
  changed |= ImGui::SliderFloat("thrust", &d.thrust, 0.01f, 100.0f, "%.3g N", k_log);
  item_help("Force at full input; the mouse wheel scales it. Top speed = thrust / damping");
  changed |= ImGui::SliderFloat("damping", &d.linear_damping, 0.05f, 50.0f, "%.3g N s/m", k_log);
  item_help("Linear damping: higher stops sooner");
  changed |= ImGui::SliderFloat("boost", &d.boost, 1.0f, 20.0f, "%.2g x", k_log);
  item_help("Thrust factor while Shift is held");
  changed |= ImGui::SliderFloat("inertia", &d.inertia, 0.05f, 50.0f, "%.3g kg m2", k_log);
  changed |= ImGui::SliderFloat("torque", &d.torque, 0.1f, 100.0f, "%.3g N m", k_log);
  item_help("Turning torque at full mouse input (400 px/s)");
  changed |= ImGui::SliderFloat("angular damping", &d.angular_damping, 0.05f, 50.0f, "%.3g", k_log);
  changed |= ImGui::Checkbox("collide", &d.collide);
  item_help("Keep a sphere of the radius below out of solid voxels");
  changed |= ImGui::SliderFloat("radius", &d.radius, 1e-4f, 0.2f, "%.4f", k_log);
  if (changed) ui.report(state.set_fly_desc(d));
  bool level = state.keep_level();
  if (ImGui::Checkbox("keep horizon level", &level)) state.set_keep_level(level);
  item_help("Yaw about world up and right the roll, so a saved scene file (look-at) shows the same view");
  float fov = state.fov();
  if (ImGui::SliderFloat("fov", &fov, 10.0f, 120.0f, "%.1f deg", ImGuiSliderFlags_AlwaysClamp)) {
    ui.report(state.set_fov(fov));
  }
  if (ImGui::Button("Defaults")) ui.report(state.set_fly_desc(FlyCameraDesc{}));
}

void pose_text(const EditorState& state) {
  Camera c = state.camera();
  glm::vec3 f = camera_forward(c);
  ImGui::Text("position %.3f %.3f %.3f", c.position.x, c.position.y, c.position.z);
  ImGui::Text("looking  %.3f %.3f %.3f", f.x, f.y, f.z);
  ImGui::Text("speed    %.3f /s", glm::length(state.camera_velocity()));
}

void bookmark_widgets(EditorState& state, UiState& ui) {
  ImGui::SetNextItemWidth(-110.0f);
  bool enter = ImGui::InputTextWithHint("##bookmark", "name", &ui.bookmark_name, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  if (ImGui::Button("Save current") || enter) {
    state.add_bookmark(ui.bookmark_name);
    ui.bookmark_name.clear();
  }
  const auto& marks = state.scene().bookmarks;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    ImGui::PushID(static_cast<int>(i));
    if (ImGui::Button("Go")) ui.report(state.jump_to_bookmark(i));
    ImGui::SameLine();
    bool remove = ImGui::SmallButton("x");
    ImGui::SameLine();
    ImGui::TextUnformatted(marks[i].name.c_str());
    ImGui::PopID();
    if (remove) {
      state.remove_bookmark(i);
      break;  // the list changed under the loop
    }
  }
  if (marks.empty()) ImGui::TextDisabled("none yet (saved with the scene file)");
}

}  // namespace

void draw_camera_panel(EditorState& state, UiState& ui) {
  if (!ui.show_camera) return;
  place_panel(true, 0, 0.0f, 0.62f, 330.0f);
  if (!ImGui::Begin("Camera", &ui.show_camera)) {
    ImGui::End();
    return;
  }
  ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
  ImGui::TextWrapped("Left drag: look, WASD/QE: fly, Shift: boost, right drag: orbit, wheel: speed");
  ImGui::PopStyleColor();
  ImGui::PushItemWidth(-110.0f);
  physics_widgets(state, ui);
  ImGui::PopItemWidth();
  pose_text(state);
  section("Bookmarks");
  bookmark_widgets(state, ui);
  ImGui::End();
}

}  // namespace octaray::editor
