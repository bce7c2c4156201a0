// Small helpers the panels share.
#include <imgui.h>

#include "panels.hpp"

namespace octaray::editor {

bool UiState::report(const Status& s) {
  if (s) return true;
  notice = s.error().message;
  notice_is_error = true;
  return false;
}

void UiState::inform(std::string message) {
  notice = std::move(message);
  notice_is_error = false;
}

void section(const char* title) {
  ImGui::Spacing();
  ImGui::Separator();
  ImGui::TextDisabled("%s", title);
}

void item_help(const std::string& text) {
  if (!text.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text.c_str());
}

void place_panel(bool right, int slot, float top, float bottom, float width) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  const float margin = 8.0f, menu = ImGui::GetFrameHeight() + margin;
  const float column = display.y - menu - margin;
  // A small window would be all panels: start them as a stack of title bars.
  bool compact = display.x < 1000.0f || display.y < 640.0f;
  float y = compact ? menu + static_cast<float>(slot) * (ImGui::GetFrameHeight() + 4.0f) : menu + top * column;
  float height = compact ? 0.4f * column : (bottom - top) * column - (bottom < 1.0f ? margin : 0.0f);
  float x = right ? display.x - width - margin : margin;
  ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(width, height), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowCollapsed(compact, ImGuiCond_FirstUseEver);
}

void branching_combo(EditorState& state, UiState& ui) {
  const Branching choices[] = {Branching::b8, Branching::b64, Branching::b512};
  Branching current = state.scene().branching;
  if (ImGui::BeginCombo("branching", std::to_string(static_cast<int>(current)).c_str())) {
    for (Branching b : choices) {
      std::string name = std::to_string(static_cast<int>(b));
      if (ImGui::Selectable(name.c_str(), b == current)) ui.report(state.set_branching(b));
    }
    ImGui::EndCombo();
  }
  item_help("Children per node: 8 (octree), 64 or 512 (wider, shallower trees); a change rebuilds the tree");
}

}  // namespace octaray::editor
