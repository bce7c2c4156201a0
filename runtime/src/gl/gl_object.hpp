// Owning handles for the GL objects of the gl layer. Destruction needs the
// context that made the object to be current (the Renderer's contract).
#pragma once

#include <epoxy/gl.h>

#include <string_view>
#include <utility>

namespace octaray::gl {

enum class GlKind { buffer, texture, vertex_array, sampler, query, shader, program };

class GlObject {
 public:
  GlObject() = default;
  GlObject(GlKind kind, GLuint id) : kind_(kind), id_(id) {}
  GlObject(GlObject&& other) noexcept : kind_(other.kind_), id_(std::exchange(other.id_, 0)) {}
  GlObject& operator=(GlObject&& other) noexcept;
  GlObject(const GlObject&) = delete;
  GlObject& operator=(const GlObject&) = delete;
  ~GlObject() { reset(); }

  GLuint id() const { return id_; }
  explicit operator bool() const { return id_ != 0; }
  void reset();

 private:
  GlKind kind_ = GlKind::buffer;
  GLuint id_ = 0;
};

// Created with the DSA entry points, so no binding of the host's changes.
GlObject make_buffer();
GlObject make_texture(GLenum target);
GlObject make_vertex_array();
GlObject make_sampler();
GlObject make_query(GLenum target);

// A name for GL debuggers and debug messages (KHR_debug object labels).
void label(GLenum identifier, GLuint id, std::string_view name);

}  // namespace octaray::gl
