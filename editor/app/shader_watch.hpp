// octaray-editor: notices edits to the shader files in a folder (for hot
// reload), by polling modification times: no inotify, works on any file system.
#pragma once

#include <filesystem>
#include <cstdint>
#include <map>

namespace octaray::editor {

class ShaderWatch {
 public:
  // Watches every regular file below `dir` (recursively); empty = nothing.
  explicit ShaderWatch(std::filesystem::path dir = {});

  // True when a file appeared, vanished or changed its mtime or size since
  // the last call (or since construction). Cheap enough to call once a second.
  bool changed();
  const std::filesystem::path& dir() const { return dir_; }

 private:
  struct Stamp {
    std::filesystem::file_time_type mtime;
    std::uintmax_t size = 0;
    bool operator==(const Stamp&) const = default;
  };
  std::map<std::filesystem::path, Stamp> scan() const;

  std::filesystem::path dir_;
  std::map<std::filesystem::path, Stamp> stamps_;
};

}  // namespace octaray::editor
