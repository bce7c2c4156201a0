// octaray-editor: the ImGui panels. Each draws plain ImGui windows from
// EditorState and calls its setters on change; none keeps a copy of the
// document. What the UI itself needs between frames lives in UiState.
#pragma once

#include <string>

#include "editor_state.hpp"

namespace octaray::editor {

// Dialog and notice state of the UI (not of the document).
struct UiState {
  enum class PathDialog { none, open, open_mesh, save_as, screenshot };
  PathDialog open_dialog = PathDialog::none;  // set by the menu; the dialog opens next frame
  PathDialog shown_dialog = PathDialog::none;  // the dialog last opened
  std::string path_input;                     // the text field of the path dialog
  bool confirm_replace = false;               // the save dialog asks before replacing another file
  // Quit, New and Open ask first when the scene has unsaved changes.
  enum class Action { none, quit, new_scene, open };
  Action pending = Action::none;              // waiting for "Discard changes"
  bool open_confirm = false;                  // the confirmation opens next frame
  std::string notice;                         // the latest message, shown in the menu bar
  bool notice_is_error = false;
  std::string screenshot_path;                // a requested screenshot, taken by the frame loop
  std::string bookmark_name;                  // the Camera panel's name field
  bool quit = false;                          // File > Quit
  bool show_scene = true, show_render = true, show_camera = true, show_stats = true;

  // Shows `s`'s error (if any) as the notice; returns s.ok().
  bool report(const Status& s);
  void inform(std::string message);
};

void draw_main_menu(EditorState& state, UiState& ui);
// Quit, New or Open now, or (unsaved changes) once the user discards them.
void request(EditorState& state, UiState& ui, UiState::Action action);
// Opens the path dialog for a glTF mesh (File menu and Scene panel).
void open_mesh_dialog(const EditorState& state, UiState& ui);
void draw_scene_panel(EditorState& state, UiState& ui);
void draw_render_panel(EditorState& state, UiState& ui);
void draw_camera_panel(EditorState& state, UiState& ui);
void draw_stats_panel(EditorState& state, UiState& ui);

// A separator with a dim heading.
void section(const char* title);
// A tooltip with `text` when the last item is hovered (nothing for "").
void item_help(const std::string& text);
// The branching of the tree (Scene and Render panels): a change rebuilds.
void branching_combo(EditorState& state, UiState& ui);
// Where a panel starts the first time (no imgui.ini yet): in the column at
// the left or right edge of the display, from `top` to `bottom` (fractions
// of the column's height), `width` pixels wide. In a window under
// 1000 x 640 panels start collapsed, stacked by `slot`, so the scene shows.
void place_panel(bool right, int slot, float top, float bottom, float width);

}  // namespace octaray::editor
