// Saves the pieces of the host's GL state a renderer call is about to change
// and puts them back when the scope ends: the renderer is a guest in the
// host's context (like Dear ImGui's OpenGL backend).
#pragma once

#include <epoxy/gl.h>

#include <array>

namespace octaray::gl {

// What a call changes; combine with |.
enum GlStateParts : unsigned {
  k_compute_state = 1u,  // program, SSBO/UBO bindings at octaray's slots, the colour image unit
  k_present_state = 2u,  // program, VAO, texture unit, sampler, viewport, raster enables, colour mask, polygon mode
  k_pack_state = 4u,     // pixel pack buffer and pack parameters (texture readback)
  k_node_texture_state = 8u,  // buffer textures at the node texture units (a tree paged into textures)
};

// The texture unit the present pass samples from (OCTARAY_PRESENT_UNIT).
inline constexpr GLuint k_present_unit = 0;

constexpr int k_draw_buffers = 8;  // GL 4.5's least GL_MAX_DRAW_BUFFERS

class ScopedGlState {
 public:
  explicit ScopedGlState(unsigned parts);
  ~ScopedGlState();
  ScopedGlState(const ScopedGlState&) = delete;
  ScopedGlState& operator=(const ScopedGlState&) = delete;

 private:
  struct BufferSlot {
    GLint buffer = 0;
    GLint64 start = 0, size = 0;  // size 0: bound whole (glBindBufferBase)
  };
  struct ImageUnit {
    GLint texture = 0, level = 0, layer = 0, access = GL_READ_ONLY, format = GL_R8;
    GLboolean layered = GL_FALSE;
  };
  static constexpr int k_enables = 8;

  void save_compute();
  void save_present();
  void save_pack();
  void save_node_textures();
  void restore_compute() const;
  void restore_present() const;
  void restore_pack() const;
  void restore_node_textures() const;

  unsigned parts_;
  GLint program_ = 0;
  // compute
  std::size_t storage_slots_ = 0;         // of storage_: the slots the context has (the node pages' may be missing)
  std::array<BufferSlot, 18> storage_{};  // nodes, hits, stats, beam, history in/out, reprojection, instances,
                                          // tiles, changed rectangles, cull records, node pages 1..7
  std::array<BufferSlot, 2> uniform_{};  // frame, reprojection parameters
  GLint generic_storage_ = 0, generic_uniform_ = 0;
  ImageUnit image_{};
  // present
  GLint vertex_array_ = 0, active_texture_ = GL_TEXTURE0, texture_ = 0, sampler_ = 0;
  std::array<GLint, 4> viewport_{};
  std::array<GLboolean, k_enables> enabled_{};
  std::array<GLboolean, k_draw_buffers> blend_{};                     // per draw buffer
  std::array<std::array<GLboolean, 4>, k_draw_buffers> color_masks_{};  // per draw buffer
  GLint polygon_mode_ = GL_FILL;
  // pack
  GLint pack_buffer_ = 0;
  std::array<GLint, 8> pack_params_{};
  // node textures (OCTARAY_MAX_NODE_TEXTURES units from OCTARAY_NODE_TEXTURE_UNIT)
  std::array<GLint, 16> node_textures_{};
  GLint node_active_texture_ = GL_TEXTURE0;
};

// Puts the raster state the present pass needs: no blending, tests or
// culling, no sRGB conversion (the shader encodes), all colour channels of
// draw buffer 0 and none of the others (the pass writes only output 0, so
// a host's other attachments stay as they are), fill.
void set_present_raster_state();
// Pack parameters for tightly packed rows (row length 0, no skips, alignment 4).
void set_default_pack_state();

}  // namespace octaray::gl
