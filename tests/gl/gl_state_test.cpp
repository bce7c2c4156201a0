// The renderer is a polite guest: after every call the host's GL state is
// exactly what it was, for a host that set a lot of it to odd values.
#include <algorithm>
#include <cmath>
#include <map>

#include "gl_test.hpp"
#include "hit_compare.hpp"
#include "octaray/builder.hpp"
#include "octaray/layout.h"
#include "test_generators.hpp"

namespace octaray::test {
namespace {

using Snapshot = std::map<std::string, std::vector<GLint64>>;

// "name[n]" (built with append: GCC 12 warns on "literal" + std::string).
std::string key(std::string_view name, long n) {
  std::string k(name);
  k.append("[").append(std::to_string(n)).append("]");
  return k;
}

// An independent list (not the renderer's): everything a compute dispatch,
// a draw or a readback could plausibly leave behind.
Snapshot snapshot() {
  Snapshot s;
  auto get = [&](const char* name, GLenum e, int n = 1) {
    std::vector<GLint64> v(static_cast<std::size_t>(n), -7);
    glGetInteger64v(e, v.data());
    s[name] = v;
  };
  auto get_i = [&](const char* name, GLenum e, GLuint count) {
    for (GLuint i = 0; i < count; ++i) {
      GLint64 v = -7;
      glGetInteger64i_v(e, i, &v);
      s[key(name, i)] = {v};
    }
  };
  get("program", GL_CURRENT_PROGRAM);
  get("vertex_array", GL_VERTEX_ARRAY_BINDING);
  get("draw_framebuffer", GL_DRAW_FRAMEBUFFER_BINDING);
  get("read_framebuffer", GL_READ_FRAMEBUFFER_BINDING);
  get("viewport", GL_VIEWPORT, 4);
  get("scissor_box", GL_SCISSOR_BOX, 4);
  get("active_texture", GL_ACTIVE_TEXTURE);
  get("array_buffer", GL_ARRAY_BUFFER_BINDING);
  get("ssbo", GL_SHADER_STORAGE_BUFFER_BINDING);
  get("ubo", GL_UNIFORM_BUFFER_BINDING);
  get("pack_buffer", GL_PIXEL_PACK_BUFFER_BINDING);
  get("unpack_buffer", GL_PIXEL_UNPACK_BUFFER_BINDING);
  get("dispatch_indirect", GL_DISPATCH_INDIRECT_BUFFER_BINDING);
  get("copy_read", GL_COPY_READ_BUFFER_BINDING);
  get("copy_write", GL_COPY_WRITE_BUFFER_BINDING);
  get("polygon_mode", GL_POLYGON_MODE, 2);
  get("blend_func", GL_BLEND_SRC_RGB);
  for (GLenum e : {GL_PACK_ALIGNMENT, GL_PACK_ROW_LENGTH, GL_PACK_SKIP_ROWS, GL_PACK_SKIP_PIXELS, GL_PACK_SWAP_BYTES,
                   GL_PACK_IMAGE_HEIGHT, GL_PACK_SKIP_IMAGES, GL_UNPACK_ALIGNMENT, GL_UNPACK_ROW_LENGTH}) {
    get(key("pixel_store", e).c_str(), e);
  }
  get_i("ssbo_binding", GL_SHADER_STORAGE_BUFFER_BINDING, 24);
  get_i("ssbo_start", GL_SHADER_STORAGE_BUFFER_START, 24);
  get_i("ssbo_size", GL_SHADER_STORAGE_BUFFER_SIZE, 24);
  get_i("ubo_binding", GL_UNIFORM_BUFFER_BINDING, 10);
  get_i("ubo_start", GL_UNIFORM_BUFFER_START, 10);
  get_i("ubo_size", GL_UNIFORM_BUFFER_SIZE, 10);
  for (GLenum e : {GL_IMAGE_BINDING_NAME, GL_IMAGE_BINDING_LEVEL, GL_IMAGE_BINDING_LAYERED, GL_IMAGE_BINDING_LAYER,
                   GL_IMAGE_BINDING_ACCESS, GL_IMAGE_BINDING_FORMAT}) {
    get_i(key("image", e).c_str(), e, 4);
  }
  for (GLenum e : {GL_BLEND, GL_DEPTH_TEST, GL_STENCIL_TEST, GL_CULL_FACE, GL_SCISSOR_TEST, GL_FRAMEBUFFER_SRGB,
                   GL_RASTERIZER_DISCARD, GL_COLOR_LOGIC_OP, GL_DEBUG_OUTPUT, GL_DEBUG_OUTPUT_SYNCHRONOUS}) {
    s[key("enabled", e)] = {glIsEnabled(e)};
  }
  for (GLuint i = 0; i < 2; ++i) {
    GLboolean mask[4];
    glGetBooleani_v(GL_COLOR_WRITEMASK, i, mask);
    s[key("color_mask", i)] = {mask[0], mask[1], mask[2], mask[3]};
    s[key("blend_enabled", i)] = {glIsEnabledi(GL_BLEND, i)};
  }
  GLint active = 0;
  glGetIntegerv(GL_ACTIVE_TEXTURE, &active);
  for (GLuint unit = 0; unit < 20; ++unit) {
    glActiveTexture(GL_TEXTURE0 + unit);
    for (GLenum e : {GL_TEXTURE_BINDING_2D, GL_TEXTURE_BINDING_3D, GL_TEXTURE_BINDING_CUBE_MAP, GL_TEXTURE_BINDING_BUFFER,
                     GL_SAMPLER_BINDING}) {
      GLint v = -7;
      glGetIntegerv(e, &v);
      s[key(key("unit", unit), e)] = {v};
    }
  }
  glActiveTexture(static_cast<GLenum>(active));
  return s;
}

// Host objects with every binding the renderer uses set to something odd.
class HostState {
 public:
  HostState() {
    glCreateBuffers(4, buffers_);
    for (GLuint b : buffers_) glNamedBufferData(b, 4096, nullptr, GL_STATIC_DRAW);
    glCreateTextures(GL_TEXTURE_2D, 2, textures_);
    glTextureStorage2D(textures_[0], 1, GL_RGBA8, 16, 16);
    glTextureStorage2D(textures_[1], 1, GL_R32F, 8, 8);
    glCreateTextures(GL_TEXTURE_CUBE_MAP, 1, &cube_);
    glTextureStorage2D(cube_, 1, GL_RGBA8, 4, 4);
    glCreateTextures(GL_TEXTURE_BUFFER, 1, &buffer_texture_);
    glTextureBuffer(buffer_texture_, GL_R32UI, buffers_[2]);
    glCreateSamplers(1, &sampler_);
    glCreateVertexArrays(1, &vertex_array_);
    glCreateFramebuffers(1, &framebuffer_);
    glNamedFramebufferTexture(framebuffer_, GL_COLOR_ATTACHMENT0, textures_[0], 0);
    compile_program();
    bind_everything();
  }
  // Back to GL's defaults, for the tests that follow in this process.
  ~HostState() {
    glUseProgram(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindVertexArray(0);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, 0);
    glActiveTexture(GL_TEXTURE0);
    glViewport(0, 0, 1, 1);
    for (GLenum e : {GL_BLEND, GL_DEPTH_TEST, GL_STENCIL_TEST, GL_CULL_FACE, GL_SCISSOR_TEST, GL_FRAMEBUFFER_SRGB}) glDisable(e);
    glColorMaski(0, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    glPolygonMode(GL_FRONT_AND_BACK, GL_FILL);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glPixelStorei(GL_PACK_ROW_LENGTH, 0);
    glPixelStorei(GL_PACK_SKIP_ROWS, 0);
    glPixelStorei(GL_PACK_SKIP_PIXELS, 0);
    glDeleteProgram(program_);
    glDeleteFramebuffers(1, &framebuffer_);
    glDeleteVertexArrays(1, &vertex_array_);
    glDeleteSamplers(1, &sampler_);
    glDeleteTextures(2, textures_);
    glDeleteTextures(1, &cube_);
    glDeleteTextures(1, &buffer_texture_);
    glDeleteBuffers(4, buffers_);
  }

 private:
  void compile_program() {
    const char* src = "#version 450 core\nlayout(local_size_x = 1) in;\nvoid main() {}\n";
    GLuint shader = glCreateShader(GL_COMPUTE_SHADER);
    glShaderSource(shader, 1, &src, nullptr);
    glCompileShader(shader);
    program_ = glCreateProgram();
    glAttachShader(program_, shader);
    glLinkProgram(program_);
    glDeleteShader(shader);
  }

  void bind_everything() {
    GLint align = 256;
    glGetIntegerv(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT, &align);
    glUseProgram(program_);
    glBindVertexArray(vertex_array_);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    for (GLuint slot = 0; slot < 20; ++slot) {
      glBindBufferRange(GL_SHADER_STORAGE_BUFFER, slot, buffers_[slot % 4], align * (slot % 2), 512);
    }
    glBindBufferBase(GL_UNIFORM_BUFFER, OCTARAY_BINDING_FRAME, buffers_[2]);
    glBindBufferBase(GL_UNIFORM_BUFFER, OCTARAY_BINDING_REPROJECT_PARAMS, buffers_[1]);
    glBindBufferRange(GL_UNIFORM_BUFFER, 0, buffers_[3], 0, 256);
    glBindBuffer(GL_SHADER_STORAGE_BUFFER, buffers_[1]);
    glBindBuffer(GL_UNIFORM_BUFFER, buffers_[0]);
    glBindBuffer(GL_PIXEL_PACK_BUFFER, buffers_[3]);
    glBindImageTexture(OCTARAY_IMAGE_COLOR, textures_[1], 0, GL_FALSE, 0, GL_READ_ONLY, GL_R32F);
    glBindImageTexture(1, textures_[0], 0, GL_TRUE, 0, GL_READ_WRITE, GL_RGBA8);
    glBindTextureUnit(0, textures_[1]);
    glBindTextureUnit(0, cube_);
    glBindTextureUnit(3, textures_[0]);
    glBindTextureUnit(OCTARAY_NODE_TEXTURE_UNIT + 2, buffer_texture_);  // where paged nodes go
    glBindTextureUnit(OCTARAY_NODE_TEXTURE_UNIT + 2, textures_[0]);     // the same unit's 2D slot too
    glBindSampler(0, sampler_);
    glActiveTexture(GL_TEXTURE2);
    glViewport(1, 2, 13, 11);
    glScissor(2, 3, 4, 5);
    for (GLenum e : {GL_BLEND, GL_DEPTH_TEST, GL_STENCIL_TEST, GL_CULL_FACE, GL_SCISSOR_TEST, GL_FRAMEBUFFER_SRGB}) glEnable(e);
    glDisablei(GL_BLEND, 1);  // blending is per draw buffer
    glColorMaski(0, GL_TRUE, GL_FALSE, GL_TRUE, GL_FALSE);
    glColorMaski(1, GL_FALSE, GL_TRUE, GL_FALSE, GL_TRUE);
    glPolygonMode(GL_FRONT_AND_BACK, GL_LINE);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glPixelStorei(GL_PACK_ROW_LENGTH, 7);
    glPixelStorei(GL_PACK_SKIP_ROWS, 2);
    glPixelStorei(GL_PACK_SKIP_PIXELS, 3);
  }

  GLuint buffers_[4] = {}, textures_[2] = {}, cube_ = 0, buffer_texture_ = 0, sampler_ = 0, vertex_array_ = 0,
         framebuffer_ = 0, program_ = 0;
};

std::string differences(const Snapshot& before, const Snapshot& after) {
  std::string out;
  for (const auto& [name, value] : before) {
    if (after.at(name) == value) continue;
    out += name + ": before";
    for (GLint64 v : value) out.append(" ").append(std::to_string(v));
    out += ", after";
    for (GLint64 v : after.at(name)) out.append(" ").append(std::to_string(v));
    out += "\n";
  }
  return out;
}

// Once with the tree in one buffer, once paged into buffer textures (a
// block limit that 8 storage pages cannot hold it in, but that still holds
// a frame's hit and history records).
class HostStateTest : public GlTest, public ::testing::WithParamInterface<bool> {};

TEST_P(HostStateTest, EveryCallRestoresTheHostState) {
  BoxesGenerator generator(5u, 7, 12, 5);
  auto svo = build(generator, build_desc(7));
  ASSERT_TRUE(svo.ok());
  gl::RendererDesc desc;
  if (GetParam()) desc.max_storage_block_bytes = std::bit_floor((svo->words().size() * 4 - 1) / 8);
  auto renderer = make_renderer(desc);
  ASSERT_NE(renderer, nullptr);
  HostState host;
  Snapshot before = snapshot();
  Camera camera = look_at({1.6f, 1.2f, 1.8f}, glm::vec3(0.5f));
  RenderSettings settings;
  settings.shadows = true;

  ASSERT_TRUE(renderer->upload(*svo).ok());
  EXPECT_EQ(differences(before, snapshot()), "") << "after upload()";
  ASSERT_TRUE(renderer->update_range(*svo, 0, static_cast<std::uint32_t>(svo->words().size())).ok());
  EXPECT_EQ(differences(before, snapshot()), "") << "after update_range()";
  ASSERT_TRUE(renderer->render(camera, settings, 40, 24).ok());
  EXPECT_EQ(differences(before, snapshot()), "") << "after render()";
  // The second frame runs every pass: beam, reprojection splat, raycast.
  ASSERT_TRUE(renderer->render(camera, settings, 40, 24).ok());
  EXPECT_EQ(differences(before, snapshot()), "") << "after a reprojected render()";
  ASSERT_TRUE(renderer->present(0, 0, 16, 16).ok());
  EXPECT_EQ(differences(before, snapshot()), "") << "after present()";
  auto color = renderer->read_color();
  ASSERT_TRUE(color.ok());
  EXPECT_EQ(differences(before, snapshot()), "") << "after read_color()";
  ASSERT_TRUE(renderer->read_hits().ok());
  renderer->stats();
  EXPECT_EQ(differences(before, snapshot()), "") << "after read_hits() and stats()";

  // The host's odd pack state did not disturb the readback.
  auto clean = render_cpu(*svo, camera, settings, {.width = 40, .height = 24});
  ASSERT_TRUE(clean.ok());
  HitDiff diff;
  compare_colors(*clean, *color, diff);
  EXPECT_LT(diff.max_color_error, 4e-3f);  // rgba16f rounding
}

INSTANTIATE_TEST_SUITE_P(NodeStores, HostStateTest, ::testing::Values(false, true),
                         [](const ::testing::TestParamInfo<bool>& i) { return i.param ? "buffer_textures" : "one_buffer"; });

// present() draws into draw buffer 0 only: a host framebuffer's other
// attachments keep their contents.
class GlStateTest : public GlTest {};

TEST_F(GlStateTest, PresentLeavesTheHostsOtherAttachments) {
  BoxesGenerator generator(5u, 5, 6, 4);
  auto svo = build(generator, build_desc(5));
  ASSERT_TRUE(svo.ok());
  auto renderer = make_renderer();
  ASSERT_NE(renderer, nullptr);
  ASSERT_TRUE(renderer->upload(*svo).ok());
  ASSERT_TRUE(renderer->render(look_at({1.5f, 1.1f, 1.7f}, glm::vec3(0.5f)), {}, 16, 16).ok());
  GLuint textures[2] = {}, framebuffer = 0;
  glCreateTextures(GL_TEXTURE_2D, 2, textures);
  for (GLuint t : textures) glTextureStorage2D(t, 1, GL_RGBA32F, 16, 16);
  glCreateFramebuffers(1, &framebuffer);
  glNamedFramebufferTexture(framebuffer, GL_COLOR_ATTACHMENT0, textures[0], 0);
  glNamedFramebufferTexture(framebuffer, GL_COLOR_ATTACHMENT1, textures[1], 0);
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
  glNamedFramebufferDrawBuffers(framebuffer, 2, buffers);
  const float green[4] = {0.0f, 1.0f, 0.0f, 1.0f};
  glClearNamedFramebufferfv(framebuffer, GL_COLOR, 1, green);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
  ASSERT_TRUE(renderer->present(0, 0, 16, 16).ok());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  std::vector<float> other(16 * 16 * 4), drawn(16 * 16 * 4);
  glGetTextureImage(textures[1], 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(other.size() * sizeof(float)), other.data());
  glGetTextureImage(textures[0], 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(drawn.size() * sizeof(float)), drawn.data());
  int changed = 0;
  for (std::size_t i = 0; i < other.size(); ++i) changed += other[i] == green[i % 4] ? 0 : 1;
  EXPECT_EQ(changed, 0) << "attachment 1 was written";
  float lit = 0.0f;
  for (float v : drawn) lit = std::max(lit, v);
  EXPECT_GT(lit, 0.0f) << "attachment 0 holds the frame";
  glDeleteFramebuffers(1, &framebuffer);
  glDeleteTextures(2, textures);
}

TEST_F(GlStateTest, PresentDrawsTheSrgbEncodedFrameIntoTheHostFramebuffer) {
  BoxesGenerator generator(5u, 5, 6, 4);
  auto svo = build(generator, build_desc(5));
  ASSERT_TRUE(svo.ok());
  auto renderer = make_renderer({.color_format = gl::ColorFormat::rgba32f});
  ASSERT_NE(renderer, nullptr);
  ASSERT_TRUE(renderer->upload(*svo).ok());
  ASSERT_TRUE(renderer->render(look_at({1.5f, 1.1f, 1.7f}, glm::vec3(0.5f)), {}, 32, 32).ok());
  auto linear = renderer->read_color();
  ASSERT_TRUE(linear.ok());

  std::vector<float> shown;
  {
    DrawTarget target(32, 32);
    ASSERT_TRUE(renderer->present(0, 0, 32, 32).ok());
    shown = target.read();
  }
  EXPECT_FALSE(renderer->present(0, 0, 32, 32).ok()) << "no framebuffer bound: an error, not a GL error";

  float worst = 0.0f;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 32; ++x) {
      float c = std::clamp((*linear)[static_cast<std::size_t>(y * 32 + x)].x, 0.0f, 1.0f);
      float srgb = c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
      worst = std::max(worst, std::abs(shown[static_cast<std::size_t>(((31 - y) * 32 + x) * 4)] - srgb));
    }
  }
  EXPECT_LT(worst, 1e-3f);
}

}  // namespace
}  // namespace octaray::test
