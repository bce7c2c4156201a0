#include "gl/shader_program.hpp"

#include <algorithm>
#include <initializer_list>
#include <string>

#include "gl/shader_source.hpp"
#include "octaray/log.hpp"

namespace octaray::gl {
namespace {

// The info log of a shader or a program.
std::string info_log(GLuint id, bool program) {
  GLint length = 0;
  program ? glGetProgramiv(id, GL_INFO_LOG_LENGTH, &length) : glGetShaderiv(id, GL_INFO_LOG_LENGTH, &length);
  std::string text(static_cast<std::size_t>(std::max(length, 1)), '\0');
  GLsizei written = 0;
  program ? glGetProgramInfoLog(id, length, &written, text.data()) : glGetShaderInfoLog(id, length, &written, text.data());
  text.resize(static_cast<std::size_t>(written));
  return text;
}

Result<GlObject> compile(GLenum stage, const ShaderFiles& files, std::string_view name, std::string_view defines) {
  auto source = expand_shader(files, name, defines);
  if (!source) return source.error();
  GlObject shader(GlKind::shader, glCreateShader(stage));
  label(GL_SHADER, shader.id(), name);
  const char* text = source->text.c_str();
  glShaderSource(shader.id(), 1, &text, nullptr);
  glCompileShader(shader.id());
  GLint ok = GL_FALSE;
  glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
  std::string messages = source->translate_log(info_log(shader.id(), false));
  if (!ok) {
    std::string error = std::string(name) + ": compile failed\n" + messages;
    log(LogLevel::error, error);
    return Error{error};
  }
  if (!messages.empty()) log(LogLevel::debug, std::string(name) + ": " + messages);
  return shader;
}

Result<GlObject> link(std::string_view name, std::initializer_list<const GlObject*> shaders) {
  GlObject program(GlKind::program, glCreateProgram());
  label(GL_PROGRAM, program.id(), name);
  for (const GlObject* s : shaders) glAttachShader(program.id(), s->id());
  glLinkProgram(program.id());
  for (const GlObject* s : shaders) glDetachShader(program.id(), s->id());
  GLint ok = GL_FALSE;
  glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
  std::string messages = info_log(program.id(), true);
  if (!ok) {
    std::string error = std::string(name) + ": link failed\n" + messages;
    log(LogLevel::error, error);
    return Error{error};
  }
  if (!messages.empty()) log(LogLevel::debug, std::string(name) + ": " + messages);
  return program;
}

}  // namespace

Result<ShaderProgram> ShaderProgram::compute(const ShaderFiles& files, std::string_view comp, std::string_view defines) {
  auto shader = compile(GL_COMPUTE_SHADER, files, comp, defines);
  if (!shader) return shader.error();
  auto program = link(comp, {&*shader});
  if (!program) return program.error();
  return ShaderProgram(std::move(*program));
}

Result<ShaderProgram> ShaderProgram::graphics(const ShaderFiles& files, std::string_view vert, std::string_view frag,
                                              std::string_view defines) {
  auto vs = compile(GL_VERTEX_SHADER, files, vert, defines);
  if (!vs) return vs.error();
  auto fs = compile(GL_FRAGMENT_SHADER, files, frag, defines);
  if (!fs) return fs.error();
  auto program = link(std::string(vert) + "+" + std::string(frag), {&*vs, &*fs});
  if (!program) return program.error();
  return ShaderProgram(std::move(*program));
}

}  // namespace octaray::gl
