// octaray::gl: an OpenGL 4.5 core context without a window (EGL), for tests,
// the CLI and servers. On an NVIDIA (or any EGL device) machine it uses the
// EGL device platform; elsewhere Mesa's surfaceless platform, which is
// software rendering (llvmpipe) when there is no GPU.
//
//   auto ctx = octaray::gl::HeadlessContext::create();
//   if (!ctx) { print ctx.error().message; }   // says what was tried
//   auto renderer = octaray::gl::Renderer::create({});
//
// The context is current on the creating thread after create(). There is no
// default framebuffer: render into textures (Renderer does).
#pragma once

#include <memory>
#include <string>

#include "octaray/result.hpp"

namespace octaray::gl {

// Which EGL platform to use.
enum class HeadlessPlatform {
  any,          // every EGL device first, then surfaceless
  device,       // EGL_EXT_platform_device only (NVIDIA, Mesa's devices)
  surfaceless,  // EGL_MESA_platform_surfaceless only
};

struct HeadlessContextDesc {
  bool debug_output = true;                        // a debug context whose KHR_debug messages go to octaray::log
  HeadlessPlatform platform = HeadlessPlatform::any;
};

class HeadlessContext {
 public:
  // Tries every EGL device, then the surfaceless platform (as desc.platform
  // allows); the first that gives a GL 4.5 core context wins. The Error
  // lists each attempt's failure.
  static Result<std::unique_ptr<HeadlessContext>> create(const HeadlessContextDesc& desc = {});
  ~HeadlessContext();
  HeadlessContext(const HeadlessContext&) = delete;
  HeadlessContext& operator=(const HeadlessContext&) = delete;

  // Makes the context current on the calling thread (it must not be current
  // on another one).
  Status make_current();
  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  const std::string& renderer_name() const { return renderer_; }
  // GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6".
  const std::string& version() const { return version_; }
  // Which EGL platform made it: "EGL device 0", "surfaceless".
  const std::string& platform() const { return platform_; }

 private:
  HeadlessContext() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string platform_, renderer_, version_;
};

}  // namespace octaray::gl
