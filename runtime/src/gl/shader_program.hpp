// A linked GL program built from shader files (embedded or on disk), with
// compiler messages translated to real file names and sent to octaray::log.
#pragma once

#include <string_view>

#include "gl/gl_object.hpp"
#include "gl/shader_files.hpp"
#include "octaray/result.hpp"

namespace octaray::gl {

class ShaderProgram {
 public:
  // A compute program from one .comp file. `defines`: lines inserted after #version.
  static Result<ShaderProgram> compute(const ShaderFiles& files, std::string_view comp, std::string_view defines = {});
  // A vertex + fragment program.
  static Result<ShaderProgram> graphics(const ShaderFiles& files, std::string_view vert, std::string_view frag,
                                        std::string_view defines = {});

  GLuint id() const { return program_.id(); }

 private:
  explicit ShaderProgram(GlObject program) : program_(std::move(program)) {}
  GlObject program_;
};

}  // namespace octaray::gl
