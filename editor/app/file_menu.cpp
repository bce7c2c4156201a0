// The main menu bar: File (New, Open, Open glTF mesh, Save, Save As, Screenshot, Quit) and
// View (which panels show). There is no file dialog: paths are typed into a
// small modal text field.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <filesystem>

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

// Whether saving to `path` would replace a file other than the scene's own.
bool replaces_another_file(const EditorState& state, UiState::PathDialog dialog, const std::string& path) {
  if (dialog != UiState::PathDialog::save_as && dialog != UiState::PathDialog::screenshot) return false;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  return dialog == UiState::PathDialog::screenshot || state.scene_path().empty() ||
         !std::filesystem::equivalent(path, state.scene_path(), ec);
}

// The modal path field; saving over another file asks first.
void draw_path_dialog(EditorState& state, UiState& ui) {
  UiState::PathDialog& which = ui.shown_dialog;
  if (ui.open_dialog != UiState::PathDialog::none) {
    which = ui.open_dialog;
    ui.open_dialog = UiState::PathDialog::none;
    ui.confirm_replace = false;  // a dialog closed from outside may have left it set
    ImGui::OpenPopup(dialog_title(which));
  }
  if (which == UiState::PathDialog::none) return;
  if (!ImGui::BeginPopupModal(dialog_title(which), nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  ImGui::SetNextItemWidth(420.0f);
  bool enter = ImGui::InputText("path", &ui.path_input, ImGuiInputTextFlags_EnterReturnsTrue);
  if (ImGui::IsItemEdited()) ui.confirm_replace = false;
  bool close = false;
  if (ui.confirm_replace) {
    ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.35f, 1.0f), "%s exists.", ui.path_input.c_str());
    if (ImGui::Button("Replace it")) {
      finish_dialog(state, ui, which);
      close = true;
    }
  } else if (enter || ImGui::Button("OK")) {
    if (replaces_another_file(state, which, ui.path_input)) {
      ui.confirm_replace = true;
    } else {
      finish_dialog(state, ui, which);
      close = true;
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) close = true;
  if (close) {
    ui.confirm_replace = false;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

std::string default_path(const EditorState& state, const char* fallback) {
  return state.scene_path().empty() ? fallback : state.scene_path().string();
}

void perform(EditorState& state, UiState& ui, UiState::Action action) {
  switch (action) {
    case UiState::Action::quit: ui.quit = true; break;
    case UiState::Action::new_scene:
      if (ui.report(state.new_scene())) ui.inform("new scene");
      break;
    case UiState::Action::open:
      ui.path_input = default_path(state, "scene.json");
      ui.open_dialog = UiState::PathDialog::open;
      break;
    case UiState::Action::none: break;
  }
}

// "Discard changes" or "Cancel" for a pending Quit, New or Open.
void draw_unsaved_dialog(EditorState& state, UiState& ui) {
  const char* title = "Unsaved changes";
  if (ui.open_confirm) {
    ui.open_confirm = false;
    ImGui::OpenPopup(title);
  }
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::TextUnformatted("The scene has changes that are not saved.");
  bool close = false;
  if (ImGui::Button("Discard changes")) {
    perform(state, ui, ui.pending);
    close = true;
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel")) close = true;
  if (close) {
    ui.pending = UiState::Action::none;
    ImGui::CloseCurrentPopup();
  }
  ImGui::EndPopup();
}

}  // namespace

void request(EditorState& state, UiState& ui, UiState::Action action) {
  if (!state.modified()) {
    perform(state, ui, action);
    return;
  }
  ui.pending = action;
  ui.open_confirm = true;
}

void open_mesh_dialog(const EditorState& state, UiState& ui) {
  ui.path_input = state.scene().mesh.empty() ? "model.glb" : state.scene().mesh.string();
  ui.open_dialog = UiState::PathDialog::open_mesh;
}

void draw_main_menu(EditorState& state, UiState& ui) {
  if (ImGui::BeginMainMenuBar()) {
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("New")) request(state, ui, UiState::Action::new_scene);
      if (ImGui::MenuItem("Open...")) request(state, ui, UiState::Action::open);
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
      if (ImGui::MenuItem("Quit", "Ctrl+Q")) request(state, ui, UiState::Action::quit);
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
  draw_unsaved_dialog(state, ui);
}

}  // namespace octaray::editor
