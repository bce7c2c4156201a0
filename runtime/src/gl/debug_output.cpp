#include "gl/debug_output.hpp"

#include <string>

#include "octaray/log.hpp"

namespace octaray::gl {
namespace {

LogLevel level_of(GLenum severity) {
  switch (severity) {
    case GL_DEBUG_SEVERITY_HIGH: return LogLevel::error;
    case GL_DEBUG_SEVERITY_MEDIUM: return LogLevel::warning;
    case GL_DEBUG_SEVERITY_LOW: return LogLevel::info;
    default: return LogLevel::debug;
  }
}

const char* type_name(GLenum type) {
  switch (type) {
    case GL_DEBUG_TYPE_ERROR: return "error";
    case GL_DEBUG_TYPE_DEPRECATED_BEHAVIOR: return "deprecated";
    case GL_DEBUG_TYPE_UNDEFINED_BEHAVIOR: return "undefined behaviour";
    case GL_DEBUG_TYPE_PORTABILITY: return "portability";
    case GL_DEBUG_TYPE_PERFORMANCE: return "performance";
    default: return "message";
  }
}

void GLAPIENTRY forward(GLenum source, GLenum type, GLuint id, GLenum severity, GLsizei length, const GLchar* message,
                        const void*) {
  // Our own debug groups echo back as push/pop messages: noise.
  if (type == GL_DEBUG_TYPE_PUSH_GROUP || type == GL_DEBUG_TYPE_POP_GROUP) return;
  // Compiler messages are logged by ShaderProgram, with real file names.
  if (source == GL_DEBUG_SOURCE_SHADER_COMPILER) return;
  std::string text = "GL ";
  text += type_name(type);
  text += ' ';
  text += std::to_string(id);  // appended piecewise: GCC 12 warns (-Wrestrict) on " " + std::string
  text += ": ";
  text.append(message, length >= 0 ? static_cast<std::size_t>(length) : std::char_traits<char>::length(message));
  log(level_of(severity), text);
}

}  // namespace

void forward_debug_output() {
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(forward, nullptr);
}

}  // namespace octaray::gl
