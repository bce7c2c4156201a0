// octaray-editor: GLFW keys and mouse -> the camera (CameraInput for the fly
// camera, drags for the orbit camera, wheel for speed). Input that ImGui
// wants (a hovered panel, a focused text field) never reaches the camera.
#pragma once

struct GLFWwindow;

namespace octaray::editor {

class EditorState;
struct UiState;

// Remembers which drag is in progress between frames.
class InputMap {
 public:
  // Call once a frame after ImGui::NewFrame(): reads the keyboard and mouse,
  // advances the camera by `dt` seconds, and handles the shortcuts
  // (Ctrl+S save, Ctrl+Q quit) unless a text field has the keyboard.
  void apply(GLFWwindow* window, EditorState& state, UiState& ui, double dt);

 private:
  bool looking_ = false;   // left button went down over the viewport
  bool orbiting_ = false;  // right button went down over the viewport
};

}  // namespace octaray::editor
