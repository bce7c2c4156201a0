#include "gl/gl_object.hpp"

namespace octaray::gl {

GlObject& GlObject::operator=(GlObject&& other) noexcept {
  if (this != &other) {
    reset();
    kind_ = other.kind_;
    id_ = std::exchange(other.id_, 0);
  }
  return *this;
}

void GlObject::reset() {
  if (id_ == 0) return;
  switch (kind_) {
    case GlKind::buffer: glDeleteBuffers(1, &id_); break;
    case GlKind::texture: glDeleteTextures(1, &id_); break;
    case GlKind::vertex_array: glDeleteVertexArrays(1, &id_); break;
    case GlKind::sampler: glDeleteSamplers(1, &id_); break;
    case GlKind::query: glDeleteQueries(1, &id_); break;
    case GlKind::shader: glDeleteShader(id_); break;
    case GlKind::program: glDeleteProgram(id_); break;
  }
  id_ = 0;
}

GlObject make_buffer() {
  GLuint id = 0;
  glCreateBuffers(1, &id);
  return {GlKind::buffer, id};
}

GlObject make_texture(GLenum target) {
  GLuint id = 0;
  glCreateTextures(target, 1, &id);
  return {GlKind::texture, id};
}

GlObject make_vertex_array() {
  GLuint id = 0;
  glCreateVertexArrays(1, &id);
  return {GlKind::vertex_array, id};
}

GlObject make_sampler() {
  GLuint id = 0;
  glCreateSamplers(1, &id);
  return {GlKind::sampler, id};
}

GlObject make_query(GLenum target) {
  GLuint id = 0;
  glCreateQueries(target, 1, &id);
  return {GlKind::query, id};
}

void label(GLenum identifier, GLuint id, std::string_view name) {
  glObjectLabel(identifier, id, static_cast<GLsizei>(name.size()), name.data());
}

}  // namespace octaray::gl
