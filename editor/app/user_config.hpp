// octaray-editor: per-user settings kept between runs: ImGui's panel layout
// (imgui.ini) and the window size (window.txt), both in config_dir().
#pragma once

#include <filesystem>
#include <optional>

namespace octaray::editor {

// $XDG_CONFIG_HOME/octaray, else $HOME/.config/octaray; created if missing.
// Empty when neither variable is set or the folder cannot be made.
std::filesystem::path config_dir();

struct WindowSize {
  int width = 1280;
  int height = 800;
};

// The size saved by save_window_size(), if any and sane.
std::optional<WindowSize> load_window_size(const std::filesystem::path& dir);
// Best effort: a failure to write only costs the next run its size.
void save_window_size(const std::filesystem::path& dir, WindowSize size);

}  // namespace octaray::editor
