#include "input_map.hpp"

#include <algorithm>
#include <GLFW/glfw3.h>
#include <imgui.h>

#include "editor_state.hpp"
#include "panels.hpp"

namespace octaray::editor {
namespace {

// Mouse speed (pixels per second) that asks for the full torque, so turning
// does not depend on the frame rate.
constexpr float k_full_torque_px_per_s = 400.0f;

float key_axis(GLFWwindow* w, int positive, int negative) {
  return (glfwGetKey(w, positive) == GLFW_PRESS ? 1.0f : 0.0f) - (glfwGetKey(w, negative) == GLFW_PRESS ? 1.0f : 0.0f);
}

void shortcuts(EditorState& state, UiState& ui) {
  const ImGuiIO& io = ImGui::GetIO();
  // ImGui 1.86 indexes keys by the backend's codes: GLFW's here.
  if (io.WantTextInput || !io.KeyCtrl) return;
  if (ImGui::IsKeyPressed(GLFW_KEY_Q, false)) request(state, ui, UiState::Action::quit);
  if (ImGui::IsKeyPressed(GLFW_KEY_S, false)) {
    if (state.scene_path().empty()) {
      ui.path_input = "scene.json";
      ui.open_dialog = UiState::PathDialog::save_as;
    } else if (ui.report(state.save_scene(state.scene_path()))) {
      ui.inform("saved " + state.scene_path().string());
    }
  }
}

}  // namespace

void InputMap::apply(GLFWwindow* window, EditorState& state, UiState& ui, double dt) {
  shortcuts(state, ui);
  const ImGuiIO& io = ImGui::GetIO();
  bool viewport_mouse = !io.WantCaptureMouse;
  if (ImGui::IsMouseClicked(ImGuiMouseButton_Left)) looking_ = viewport_mouse;
  if (ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
    orbiting_ = viewport_mouse;
    if (orbiting_) state.begin_orbit();
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) looking_ = false;
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Right)) orbiting_ = false;

  CameraInput input;
  // Ctrl+S, Ctrl+Q and the like are shortcuts, not flight.
  if (!io.WantCaptureKeyboard && !io.KeyCtrl && !io.KeySuper) {
    input.thrust = {key_axis(window, GLFW_KEY_D, GLFW_KEY_A), key_axis(window, GLFW_KEY_E, GLFW_KEY_Q),
                    key_axis(window, GLFW_KEY_W, GLFW_KEY_S)};
    input.boost = glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ||
                  glfwGetKey(window, GLFW_KEY_RIGHT_SHIFT) == GLFW_PRESS;
  }
  if (looking_ && dt > 0.0) {
    float px_per_s = k_full_torque_px_per_s * static_cast<float>(dt);
    // Mouse right turns right (yaw is positive to the left); mouse up pitches up.
    input.torque.y = std::clamp(-io.MouseDelta.x / px_per_s, -1.0f, 1.0f);
    input.torque.x = std::clamp(-io.MouseDelta.y / px_per_s, -1.0f, 1.0f);
  }
  if (orbiting_ && (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f)) state.orbit_drag(io.MouseDelta.x, io.MouseDelta.y);
  if (viewport_mouse && io.MouseWheel != 0.0f) state.scale_thrust(io.MouseWheel);
  state.update_camera(input, dt);
}

}  // namespace octaray::editor
