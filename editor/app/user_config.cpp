#include "user_config.hpp"

#include <cstdlib>
#include <fstream>
#include <string>

#include "octaray/atomic_file.hpp"

namespace octaray::editor {

std::filesystem::path config_dir() {
  std::filesystem::path dir;
  if (const char* xdg = std::getenv("XDG_CONFIG_HOME"); xdg && *xdg) {
    dir = std::filesystem::path(xdg) / "octaray";
  } else if (const char* home = std::getenv("HOME"); home && *home) {
    dir = std::filesystem::path(home) / ".config" / "octaray";
  } else {
    return {};
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  return ec ? std::filesystem::path() : dir;
}

std::optional<WindowSize> load_window_size(const std::filesystem::path& dir) {
  if (dir.empty()) return std::nullopt;
  std::ifstream f(dir / "window.txt");
  WindowSize s;
  if (!(f >> s.width >> s.height)) return std::nullopt;
  if (s.width < 64 || s.height < 64 || s.width > 16384 || s.height > 16384) return std::nullopt;
  return s;
}

void save_window_size(const std::filesystem::path& dir, WindowSize size) {
  if (dir.empty()) return;
  // Through a temporary file: a crash mid-write never leaves a broken config.
  (void)write_file_atomic(dir / "window.txt", std::to_string(size.width) + " " + std::to_string(size.height) + "\n");
}

}  // namespace octaray::editor
