// One shader's GLSL text with its #include lines expanded, and the map from
// GLSL source-string numbers (set by #line) back to file names, so that
// compiler messages name the real file and line. Included files are numbered
// from 1; their #line numbers are file * 100000 + line (see shader_source.cpp).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "gl/shader_files.hpp"
#include "octaray/result.hpp"

namespace octaray::gl {

struct ShaderSource {
  std::string text;                // ready for glShaderSource
  std::vector<std::string> files;  // [source-string number] = file name; 0 is the root

  // A driver log with "N:line" / "N(line)" locations rewritten as
  // "file:line" / "file(line)" (Mesa, NVIDIA and AMD styles).
  std::string translate_log(std::string_view log) const;
};

// Expands `root` (a file that starts with #version): every line
// `#include "name"` is replaced by that file, each file at most once (the
// shared sources carry include guards too), framed by #line directives.
// `defines` (whole lines) go right after the #version line. Errors name the
// file and line of a missing or malformed include.
Result<ShaderSource> expand_shader(const ShaderFiles& files, std::string_view root, std::string_view defines = {});

}  // namespace octaray::gl
