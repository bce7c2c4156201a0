// The GL tier's fixture: one headless context per test process. Without a
// GL 4.5 context every GL test fails (CI must provide llvmpipe) and says why.
#pragma once

#include <gtest/gtest.h>

#include <epoxy/gl.h>

#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "octaray/builder.hpp"
#include "octaray/gl/headless_context.hpp"
#include "octaray/gl/renderer.hpp"
#include "octaray/log.hpp"

namespace octaray::test {

// Error-level messages seen through octaray::log (GL debug output included).
inline std::vector<std::string>& logged_errors() {
  static std::vector<std::string> errors;
  return errors;
}

// Never destroyed: tearing it down at exit would unload the driver before
// LeakSanitizer walks the stacks of its allocations.
inline const Result<std::unique_ptr<gl::HeadlessContext>>& headless_context() {
  static const auto* context = new Result<std::unique_ptr<gl::HeadlessContext>>([] {
    set_log_callback([](LogLevel level, std::string_view message) {
      if (level == LogLevel::error) logged_errors().emplace_back(message);
      if (level >= LogLevel::warning) std::fprintf(stderr, "[octaray] %.*s\n", static_cast<int>(message.size()), message.data());
    });
    auto c = gl::HeadlessContext::create();
    if (c) {
      std::printf("[ GL       ] %s | %s | %s\n", (*c)->renderer_name().c_str(), (*c)->version().c_str(),
                  (*c)->platform().c_str());
    }
    return c;
  }());
  return *context;
}

// Build settings for test trees (BuildDesc has members without defaults
// that designated initializers would warn about).
inline BuildDesc build_desc(int depth, Branching branching = Branching::b8, bool dag = false) {
  BuildDesc d;
  d.depth = depth;
  d.branching = branching;
  d.dag = dag;
  return d;
}

// An RGBA32F framebuffer bound for drawing while it lives (present() needs one:
// a headless context has no default framebuffer).
class DrawTarget {
 public:
  DrawTarget(int width, int height) : width_(width), height_(height) {
    glCreateTextures(GL_TEXTURE_2D, 1, &texture_);
    glTextureStorage2D(texture_, 1, GL_RGBA32F, width, height);
    glCreateFramebuffers(1, &framebuffer_);
    glNamedFramebufferTexture(framebuffer_, GL_COLOR_ATTACHMENT0, texture_, 0);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer_);
  }
  ~DrawTarget() {
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    glDeleteFramebuffers(1, &framebuffer_);
    glDeleteTextures(1, &texture_);
  }
  DrawTarget(const DrawTarget&) = delete;
  DrawTarget& operator=(const DrawTarget&) = delete;

  // RGBA per pixel, GL order (row 0 at the bottom).
  std::vector<float> read() const {
    std::vector<float> rgba(static_cast<std::size_t>(width_ * height_ * 4));
    glGetTextureImage(texture_, 0, GL_RGBA, GL_FLOAT, static_cast<GLsizei>(rgba.size() * sizeof(float)), rgba.data());
    return rgba;
  }

 private:
  int width_, height_;
  GLuint texture_ = 0, framebuffer_ = 0;
};

class GlTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto& c = headless_context();
    ASSERT_TRUE(c.ok()) << "no headless GL 4.5 context: " << c.error().message;
    logged_errors().clear();
  }
  // Any GL error reported through debug output fails the test.
  void TearDown() override {
    std::string all;
    for (const std::string& e : logged_errors()) all += e + "\n";
    EXPECT_TRUE(logged_errors().empty()) << all;
    logged_errors().clear();
  }

  // A renderer; fails the test when creation fails.
  static std::unique_ptr<gl::Renderer> make_renderer(const gl::RendererDesc& desc = {}) {
    auto r = gl::Renderer::create(desc);
    EXPECT_TRUE(r.ok()) << r.error().message;
    return r ? std::move(*r) : nullptr;
  }
};

}  // namespace octaray::test
