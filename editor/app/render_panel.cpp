// The Render panel: every field of RenderSettings plus the resolution
// scale. Each change goes through EditorState::set_render_settings and shows
// in the next frame. Also the shader hot-reload status.
#include <algorithm>
#include <cmath>
#include <imgui.h>

#include "panels.hpp"

namespace octaray::editor {
namespace {

constexpr RenderMode k_modes[] = {RenderMode::shaded, RenderMode::normals, RenderMode::iterations, RenderMode::depth,
                                  RenderMode::lod};

// The sun as azimuth (degrees about +Y, 0 = +Z) and elevation above the horizon.
bool sun_widgets(glm::vec3& direction) {
  glm::vec3 d = glm::normalize(direction);
  float elevation = glm::degrees(std::asin(std::clamp(d.y, -1.0f, 1.0f)));
  float azimuth = glm::degrees(std::atan2(d.x, d.z));
  bool changed = ImGui::SliderFloat("sun azimuth", &azimuth, -180.0f, 180.0f, "%.1f deg");
  changed |= ImGui::SliderFloat("sun elevation", &elevation, -10.0f, 90.0f, "%.1f deg");
  if (changed) {
    float a = glm::radians(azimuth), e = glm::radians(elevation);
    direction = glm::vec3(std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e));
  }
  return changed;
}

void shader_status(const EditorState& state) {
  section("Shaders");
  if (state.shader_dir().empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("embedded (start with --shader-dir DIR to edit them live)");
    ImGui::PopStyleColor();
    return;
  }
  ImGui::TextWrapped("from %s, reloaded %d times (checked every second)", state.shader_dir().c_str(),
                     state.shader_reloads());
  if (!state.shader_error().empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.35f, 1.0f));
    ImGui::TextWrapped("%s", state.shader_error().c_str());
    ImGui::PopStyleColor();
    ImGui::TextDisabled("the previous shaders keep running");
  }
}

}  // namespace

void draw_render_panel(EditorState& state, UiState& ui) {
  if (!ui.show_render) return;
  place_panel(false, 1, 0.5f, 1.0f, 330.0f);
  if (!ImGui::Begin("Render", &ui.show_render)) {
    ImGui::End();
    return;
  }
  ImGui::PushItemWidth(-110.0f);
  RenderSettings s = state.render_settings();
  bool changed = false;
  if (ImGui::BeginCombo("mode", std::string(to_string(s.mode)).c_str())) {
    for (RenderMode m : k_modes) {
      if (ImGui::Selectable(std::string(to_string(m)).c_str(), m == s.mode)) s.mode = m, changed = true;
    }
    ImGui::EndCombo();
  }
  float scale = state.resolution_scale();
  if (ImGui::SliderFloat("resolution", &scale, 0.1f, 2.0f, "%.2f x", ImGuiSliderFlags_AlwaysClamp)) {
    ui.report(state.set_resolution_scale(scale));
  }
  item_help("Raycast size relative to the window (the image is scaled to fit)");
  branching_combo(state, ui);
  changed |= ImGui::SliderFloat("LOD bias", &s.lod_bias, 0.0f, 8.0f, "%.2f px", ImGuiSliderFlags_AlwaysClamp);
  item_help("Stop descending at nodes smaller than this many pixels; 0 = always the finest level");
  changed |= ImGui::SliderInt("iterations", &s.max_iterations, 1, 1 << 16, "%d",
                              ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
  item_help("Loop steps per ray; a ray past the bound counts as a miss");
  changed |= ImGui::Checkbox("shadows", &s.shadows);
  changed |= sun_widgets(s.sun_direction);
  const ImGuiColorEditFlags hdr = ImGuiColorEditFlags_Float | ImGuiColorEditFlags_HDR;
  changed |= ImGui::ColorEdit3("sun colour", &s.sun_color.x, hdr);
  item_help("Sun radiance (may exceed 1)");
  changed |= ImGui::ColorEdit3("ambient", &s.ambient.x, hdr);
  item_help("Sky radiance (may exceed 1)");
  changed |= ImGui::SliderFloat("roughness", &s.roughness, 0.05f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::SliderFloat("exposure", &s.exposure, 0.05f, 16.0f, "%.3f",
                                ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
  section("Optimisations");
  changed |= ImGui::Checkbox("beam pre-pass", &s.beam);
  item_help("One conservative walk per screen tile tells its rays where they may start; same image, fewer iterations");
  if (s.beam) {
    changed |= ImGui::SliderInt("beam tile", &s.beam_tile, 1, 64, "%d px", ImGuiSliderFlags_AlwaysClamp);
  }
  changed |= ImGui::Checkbox("reprojection", &s.reprojection);
  item_help("Reuse the previous frame: a still view casts no rays, a moving one mostly short confirming rays");
  if (s.reprojection) {
    changed |= ImGui::SliderInt("refresh period", &s.refresh_period, 0, 600, "%d frames", ImGuiSliderFlags_AlwaysClamp);
    item_help("While the view moves, each tile is cast in full again once per this many frames, tiles taking turns; "
              "0 = never");
    changed |= ImGui::SliderFloat("depth tolerance", &s.depth_tolerance, 0.001f, 0.2f, "%.3f",
                                  ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
    item_help("How far (relative to depth) in front of the surfaces seen last frame a confirming ray starts");
    changed |= ImGui::Checkbox("confirm reused pixels", &s.reprojection_verify);
    item_help("On: a short ray confirms each reused surface (near-exact). Off: a pixel whose reprojected node lies on "
              "its ray, with no hole or nearer surface around it, is reused without a ray");
  }
  // The scene file's range (0..1000): what the panel sets can be saved.
  s.sun_color = glm::clamp(s.sun_color, glm::vec3(0.0f), glm::vec3(1000.0f));
  s.ambient = glm::clamp(s.ambient, glm::vec3(0.0f), glm::vec3(1000.0f));
  if (changed) ui.report(state.set_render_settings(s));
  if (ImGui::Button("Defaults")) ui.report(state.set_render_settings(SceneFile{}.render));
  shader_status(state);
  ImGui::PopItemWidth();
  ImGui::End();
}

}  // namespace octaray::editor
