#include "gl/gl_state.hpp"

#include <algorithm>

#include "octaray/layout.h"

namespace octaray::gl {
namespace {

constexpr GLuint k_storage_slots[18] = {OCTARAY_BINDING_NODES,          OCTARAY_BINDING_HITS,           OCTARAY_BINDING_STATS,
                                       OCTARAY_BINDING_BEAM,           OCTARAY_BINDING_HISTORY_IN,     OCTARAY_BINDING_HISTORY_OUT,
                                       OCTARAY_BINDING_REPROJECT,      OCTARAY_BINDING_INSTANCES,      OCTARAY_BINDING_TILES,
                                       OCTARAY_BINDING_CHANGED,        OCTARAY_BINDING_CULL,           OCTARAY_BINDING_NODE_PAGES,
                                       OCTARAY_BINDING_NODE_PAGES + 1, OCTARAY_BINDING_NODE_PAGES + 2, OCTARAY_BINDING_NODE_PAGES + 3,
                                       OCTARAY_BINDING_NODE_PAGES + 4, OCTARAY_BINDING_NODE_PAGES + 5, OCTARAY_BINDING_NODE_PAGES + 6};
static_assert(OCTARAY_MAX_NODE_PAGES == 8, "k_storage_slots lists the node pages");
static_assert(OCTARAY_MAX_NODE_TEXTURES == 16, "ScopedGlState::node_textures_ has a slot per node texture");
constexpr GLuint k_uniform_slots[2] = {OCTARAY_BINDING_FRAME, OCTARAY_BINDING_REPROJECT_PARAMS};
constexpr GLenum k_raster_enables[8] = {GL_BLEND,        GL_DEPTH_TEST,      GL_STENCIL_TEST, GL_CULL_FACE,
                                        GL_SCISSOR_TEST, GL_FRAMEBUFFER_SRGB, GL_RASTERIZER_DISCARD,
                                        GL_COLOR_LOGIC_OP};
constexpr GLenum k_pack_params[8] = {GL_PACK_SWAP_BYTES, GL_PACK_LSB_FIRST,  GL_PACK_ROW_LENGTH, GL_PACK_IMAGE_HEIGHT,
                                     GL_PACK_SKIP_ROWS,  GL_PACK_SKIP_PIXELS, GL_PACK_SKIP_IMAGES, GL_PACK_ALIGNMENT};
constexpr GLint k_default_pack[8] = {GL_FALSE, GL_FALSE, 0, 0, 0, 0, 0, 4};

GLint get_int(GLenum name) {
  GLint v = 0;
  glGetIntegerv(name, &v);
  return v;
}

struct IndexedNames {
  GLenum binding, start, size;
};
constexpr IndexedNames k_storage_names{GL_SHADER_STORAGE_BUFFER_BINDING, GL_SHADER_STORAGE_BUFFER_START,
                                       GL_SHADER_STORAGE_BUFFER_SIZE};
constexpr IndexedNames k_uniform_names{GL_UNIFORM_BUFFER_BINDING, GL_UNIFORM_BUFFER_START, GL_UNIFORM_BUFFER_SIZE};

template <class Slot>
Slot save_slot(IndexedNames names, GLuint index) {
  Slot s;
  glGetIntegeri_v(names.binding, index, &s.buffer);
  glGetInteger64i_v(names.start, index, &s.start);
  glGetInteger64i_v(names.size, index, &s.size);
  return s;
}

template <class Slot>
void restore_slot(GLenum target, GLuint index, const Slot& s) {
  if (s.buffer != 0 && s.size > 0) {
    glBindBufferRange(target, index, static_cast<GLuint>(s.buffer), static_cast<GLintptr>(s.start),
                      static_cast<GLsizeiptr>(s.size));
  } else {
    glBindBufferBase(target, index, static_cast<GLuint>(s.buffer));
  }
}

}  // namespace

ScopedGlState::ScopedGlState(unsigned parts) : parts_(parts) {
  if (parts_ & (k_compute_state | k_present_state)) program_ = get_int(GL_CURRENT_PROGRAM);
  if (parts_ & k_compute_state) save_compute();
  if (parts_ & k_present_state) save_present();
  if (parts_ & k_pack_state) save_pack();
  if (parts_ & k_node_texture_state) save_node_textures();
}

ScopedGlState::~ScopedGlState() {
  if (parts_ & k_node_texture_state) restore_node_textures();
  if (parts_ & k_pack_state) restore_pack();
  if (parts_ & k_present_state) restore_present();
  if (parts_ & k_compute_state) restore_compute();
  if (parts_ & (k_compute_state | k_present_state)) glUseProgram(static_cast<GLuint>(program_));
}

void ScopedGlState::save_compute() {
  // k_storage_slots ascend; a slot past GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS is never bound.
  const auto bindings = static_cast<GLuint>(std::max(get_int(GL_MAX_SHADER_STORAGE_BUFFER_BINDINGS), 0));
  storage_slots_ = 0;
  while (storage_slots_ < storage_.size() && k_storage_slots[storage_slots_] < bindings) ++storage_slots_;
  for (std::size_t i = 0; i < storage_slots_; ++i) storage_[i] = save_slot<BufferSlot>(k_storage_names, k_storage_slots[i]);
  for (std::size_t i = 0; i < uniform_.size(); ++i) uniform_[i] = save_slot<BufferSlot>(k_uniform_names, k_uniform_slots[i]);
  generic_storage_ = get_int(GL_SHADER_STORAGE_BUFFER_BINDING);
  generic_uniform_ = get_int(GL_UNIFORM_BUFFER_BINDING);
  const GLuint unit = OCTARAY_IMAGE_COLOR;
  glGetIntegeri_v(GL_IMAGE_BINDING_NAME, unit, &image_.texture);
  glGetIntegeri_v(GL_IMAGE_BINDING_LEVEL, unit, &image_.level);
  glGetBooleani_v(GL_IMAGE_BINDING_LAYERED, unit, &image_.layered);
  glGetIntegeri_v(GL_IMAGE_BINDING_LAYER, unit, &image_.layer);
  glGetIntegeri_v(GL_IMAGE_BINDING_ACCESS, unit, &image_.access);
  glGetIntegeri_v(GL_IMAGE_BINDING_FORMAT, unit, &image_.format);
}

void ScopedGlState::restore_compute() const {
  // Indexed binds also set the generic binding point: restore that last.
  for (std::size_t i = 0; i < storage_slots_; ++i) restore_slot(GL_SHADER_STORAGE_BUFFER, k_storage_slots[i], storage_[i]);
  for (std::size_t i = 0; i < uniform_.size(); ++i) restore_slot(GL_UNIFORM_BUFFER, k_uniform_slots[i], uniform_[i]);
  glBindBuffer(GL_SHADER_STORAGE_BUFFER, static_cast<GLuint>(generic_storage_));
  glBindBuffer(GL_UNIFORM_BUFFER, static_cast<GLuint>(generic_uniform_));
  glBindImageTexture(OCTARAY_IMAGE_COLOR, static_cast<GLuint>(image_.texture), image_.level, image_.layered,
                     image_.layer, static_cast<GLenum>(image_.access),
                     image_.format != 0 ? static_cast<GLenum>(image_.format) : GL_R8);  // 0 from some drivers when unbound
}

void ScopedGlState::save_present() {
  vertex_array_ = get_int(GL_VERTEX_ARRAY_BINDING);
  active_texture_ = get_int(GL_ACTIVE_TEXTURE);
  // Texture bindings are per unit and per target: query unit k_present_unit's 2D slot only.
  glActiveTexture(GL_TEXTURE0 + k_present_unit);
  texture_ = get_int(GL_TEXTURE_BINDING_2D);
  sampler_ = get_int(GL_SAMPLER_BINDING);
  glActiveTexture(static_cast<GLenum>(active_texture_));
  glGetIntegerv(GL_VIEWPORT, viewport_.data());
  for (int i = 0; i < k_enables; ++i) enabled_[i] = glIsEnabled(k_raster_enables[i]);
  for (int i = 0; i < k_draw_buffers; ++i) {
    blend_[i] = glIsEnabledi(GL_BLEND, static_cast<GLuint>(i));
    glGetBooleani_v(GL_COLOR_WRITEMASK, static_cast<GLuint>(i), color_masks_[i].data());
  }
  GLint modes[2] = {GL_FILL, GL_FILL};  // some drivers report front and back
  glGetIntegerv(GL_POLYGON_MODE, modes);
  polygon_mode_ = modes[0];
}

void ScopedGlState::restore_present() const {
  glBindVertexArray(static_cast<GLuint>(vertex_array_));
  // glBindTextureUnit(unit, 0) would unbind every target of the unit; rebind the 2D one only.
  glActiveTexture(GL_TEXTURE0 + k_present_unit);
  glBindTexture(GL_TEXTURE_2D, static_cast<GLuint>(texture_));
  glActiveTexture(static_cast<GLenum>(active_texture_));
  glBindSampler(k_present_unit, static_cast<GLuint>(sampler_));
  glViewport(viewport_[0], viewport_[1], viewport_[2], viewport_[3]);
  for (int i = 0; i < k_enables; ++i) (enabled_[i] ? glEnable : glDisable)(k_raster_enables[i]);
  for (int i = 0; i < k_draw_buffers; ++i) {
    auto b = static_cast<GLuint>(i);
    (blend_[i] ? glEnablei : glDisablei)(GL_BLEND, b);
    glColorMaski(b, color_masks_[i][0], color_masks_[i][1], color_masks_[i][2], color_masks_[i][3]);
  }
  glPolygonMode(GL_FRONT_AND_BACK, static_cast<GLenum>(polygon_mode_));
}

void ScopedGlState::save_pack() {
  pack_buffer_ = get_int(GL_PIXEL_PACK_BUFFER_BINDING);
  for (int i = 0; i < 8; ++i) pack_params_[i] = get_int(k_pack_params[i]);
}

void ScopedGlState::restore_pack() const {
  glBindBuffer(GL_PIXEL_PACK_BUFFER, static_cast<GLuint>(pack_buffer_));
  for (int i = 0; i < 8; ++i) glPixelStorei(k_pack_params[i], pack_params_[i]);
}

// Texture bindings are per unit and per target: the buffer-texture slot of each node unit only.
void ScopedGlState::save_node_textures() {
  node_active_texture_ = get_int(GL_ACTIVE_TEXTURE);
  for (std::size_t i = 0; i < node_textures_.size(); ++i) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + OCTARAY_NODE_TEXTURE_UNIT + i));
    node_textures_[i] = get_int(GL_TEXTURE_BINDING_BUFFER);
  }
  glActiveTexture(static_cast<GLenum>(node_active_texture_));
}

void ScopedGlState::restore_node_textures() const {
  for (std::size_t i = 0; i < node_textures_.size(); ++i) {
    glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + OCTARAY_NODE_TEXTURE_UNIT + i));
    glBindTexture(GL_TEXTURE_BUFFER, static_cast<GLuint>(node_textures_[i]));
  }
  glActiveTexture(static_cast<GLenum>(node_active_texture_));
}

void set_present_raster_state() {
  for (GLenum e : k_raster_enables) glDisable(e);
  glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  for (GLuint i = 1; i < k_draw_buffers; ++i) glColorMaski(i, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
  glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
}

void set_default_pack_state() {
  glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
  for (int i = 0; i < 8; ++i) glPixelStorei(k_pack_params[i], k_default_pack[i]);
}

}  // namespace octaray::gl
