// The main menu bar: File (New, Open, Open glTF mesh, Save, Save As, Screenshot, Quit) and
// View (which panels show). There is no file dialog: paths are typed into a
// small modal text field.
#include <imgui.h>
#include <imgui_stdlib.h>

#include "panels.hpp"

namespace octaray::editor {
namespace {

const char* dialog_title(UiState::PathDialog d) {
  switch (d) {
    case UiState::PathDialog::open: return "Open scene file";
    case UiState::PathDialog::open_mesh: return "Open glTF mesh (.gltf, .glb)";
    case UiState::PathDialog::save_as: return "Save scene file";
    case UiState::PathDialog::screenshot: return "Save screenshot (PNG)";
    case UiState::PathDialog::none: break;
  }
  return "";
}

void finish_dialog(EditorState& state, UiState& ui, UiState::PathDialog dialog) {
  const std::string& path = ui.path_input;
  switch (dialog) {
    case UiState::PathDialog::open:
      if (ui.report(state.open_scene(path))) ui.inform("opened " + path);
      break;
    case UiState::PathDialog::open_mesh:
      if (ui.report(state.set_mesh(path, state.scene().solid_fill))) ui.inform("voxelising " + path);
      break;
    case UiState::PathDialog::save_as:
      if (ui.report(state.save_scene(path))) ui.inform("saved " + path);
      break;
    case UiState::PathDialog::screenshot: ui.screenshot_path = path; break;
    case UiState::PathDialog::none: break;
  }
}

// The modal path field.
void draw_path_dialog(EditorState& state, UiState& ui) {
  UiState::PathDialog& which = ui.shown_dialog;
  if (ui.open_dialog != UiState::PathDialog::none) {
    which = ui.open_dialog;
    ui.open_dialog = UiState::PathDialog::none;
    ImGui::OpenPopup(dialog_title(which));
  }
  if (which == UiState::PathDialog::none) return;
  if (!ImGui::BeginPopupModal(dialog_title(which), nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  ImGui::SetNextItemWidth(420.0f);
  bool enter = ImGui::InputText("path", &ui.path_input, ImGuiInputTextFlags_EnterReturnsTrue);
  if (enter || ImGui::Button("OK")) {
    finish_dialog(state, ui, which);
    ImGui::CloseCurrentPopup();
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) ImGui::CloseCurrentPopup();
  ImGui::EndPopup();
}

std::string default_path(const EditorState& state, const char* fallback) {
  return state.scene_path().empty() ? fallback : state.scene_path().string();
}

}  // namespace

void open_mesh_dialog(const EditorState& state, UiState& ui) {
  ui.path_input = state.scene().mesh.empty() ? "model.glb" : state.scene().mesh.string();
  ui.open_dialog = UiState::PathDialog::open_mesh;
}

void draw_main_menu(EditorState& state, UiState& ui) {
  if (ImGui::BeginMainMenuBar()) {
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("New")) {
        if (ui.report(state.new_scene())) ui.inform("new scene");
      }
      if (ImGui::MenuItem("Open...")) {
        ui.path_input = default_path(state, "scene.json");
        ui.open_dialog = UiState::PathDialog::open;
      }
      if (ImGui::MenuItem("Open glTF mesh...")) open_mesh_dialog(state, ui);
      if (ImGui::MenuItem("Save", "Ctrl+S", false, !state.scene_path().empty())) {
        std::string path = state.scene_path().string();
        if (ui.report(state.save_scene(path))) ui.inform("saved " + path);
      }
      if (ImGui::MenuItem("Save As...")) {
        ui.path_input = default_path(state, "scene.json");
        ui.open_dialog = UiState::PathDialog::save_as;
      }
      ImGui::Separator();
      if (ImGui::MenuItem("Screenshot...")) {
        ui.path_input = "octaray-screenshot.png";
        ui.open_dialog = UiState::PathDialog::screenshot;
      }
      ImGui::Separator();
      if (ImGui::MenuItem("Quit", "Ctrl+Q")) ui.quit = true;
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
      ImGui::MenuItem("Scene", nullptr, &ui.show_scene);
      ImGui::MenuItem("Render", nullptr, &ui.show_render);
      ImGui::MenuItem("Camera", nullptr, &ui.show_camera);
      ImGui::MenuItem("Stats", nullptr, &ui.show_stats);
      ImGui::EndMenu();
    }
    if (!state.scene_path().empty()) ImGui::TextDisabled("%s", state.scene_path().string().c_str());
    if (!ui.notice.empty()) {
      ImGui::TextColored(ui.notice_is_error ? ImVec4(1.0f, 0.4f, 0.35f, 1.0f) : ImVec4(0.6f, 0.9f, 0.6f, 1.0f), "%s",
                         ui.notice.c_str());
    }
    ImGui::EndMainMenuBar();
  }
  draw_path_dialog(state, ui);
}

}  // namespace octaray::editor
