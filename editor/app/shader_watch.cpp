#include "shader_watch.hpp"

namespace octaray::editor {

ShaderWatch::ShaderWatch(std::filesystem::path dir) : dir_(std::move(dir)) { stamps_ = scan(); }

std::map<std::filesystem::path, ShaderWatch::Stamp> ShaderWatch::scan() const {
  std::map<std::filesystem::path, Stamp> out;
  if (dir_.empty()) return out;
  std::error_code ec;
  // A file half-written by an editor's save can vanish mid-scan; the next scan sees it.
  for (auto it = std::filesystem::recursive_directory_iterator(dir_, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    std::error_code fe;
    if (!it->is_regular_file(fe)) continue;
    Stamp s{it->last_write_time(fe), it->file_size(fe)};
    if (!fe) out[it->path()] = s;
  }
  return out;
}

bool ShaderWatch::changed() {
  auto now = scan();
  bool differs = now != stamps_;
  stamps_ = std::move(now);
  return differs;
}

}  // namespace octaray::editor
