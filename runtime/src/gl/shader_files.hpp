// Where shader sources come from: the copies embedded at build time
// (shaders/embed.cmake), or a folder on disk for live editing.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "octaray/result.hpp"

namespace octaray::gl {

class ShaderFiles {
 public:
  // `dir` empty: embedded only. Otherwise files are read from `dir` first
  // and fall back to the embedded copy (e.g. octaray/layout.h, which C++
  // shares and so cannot change without a rebuild anyway).
  explicit ShaderFiles(std::string dir = {}) : dir_(std::move(dir)) {}

  // The text of `name` ("raycast.comp", "octaray/layout.h").
  Result<std::string> read(std::string_view name) const;

  // Names of every embedded file.
  static std::vector<std::string_view> embedded_names();

 private:
  std::string dir_;
};

}  // namespace octaray::gl
