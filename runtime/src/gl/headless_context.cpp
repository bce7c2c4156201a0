#include "octaray/gl/headless_context.hpp"

// libepoxy: gl.h before egl.h, never the system EGL headers.
#include <epoxy/gl.h>
#include <epoxy/egl.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <mutex>
#include <string_view>
#include <vector>

#include "gl/debug_output.hpp"

namespace octaray::gl {
namespace {

bool has_extension(const char* list, std::string_view name) {
  std::string_view all = list ? list : "";
  for (std::size_t at = all.find(name); at != std::string_view::npos; at = all.find(name, at + 1)) {
    bool starts = at == 0 || all[at - 1] == ' ';
    bool ends = at + name.size() == all.size() || all[at + name.size()] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

std::string egl_error(const char* what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(eglGetError()));
  return std::string(what) + " failed (EGL error " + code + ")";
}

std::string gl_string(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s ? reinterpret_cast<const char*>(s) : "";
}

// EGL displays are per-platform singletons and eglInitialize does not count:
// terminate a display only when its last HeadlessContext goes.
class DisplayUsers {
 public:
  bool acquire(EGLDisplay d) {
    std::lock_guard lock(mutex_);
    if (users_[d] == 0 && !eglInitialize(d, nullptr, nullptr)) {
      users_.erase(d);
      return false;
    }
    users_[d] += 1;
    return true;
  }
  void release(EGLDisplay d) {
    std::lock_guard lock(mutex_);
    if (--users_[d] == 0) {
      users_.erase(d);
      eglTerminate(d);
    }
  }

 private:
  std::mutex mutex_;
  std::map<EGLDisplay, int> users_;
};

DisplayUsers& display_users() {
  static DisplayUsers users;
  return users;
}

struct Candidate {
  EGLDisplay display;
  std::string platform;
};

void add_devices(const char* client, std::vector<Candidate>& out, std::string& tried) {
  if (!has_extension(client, "EGL_EXT_platform_device") || !has_extension(client, "EGL_EXT_device_enumeration")) {
    tried += "\n  EGL device platform: not supported (EGL_EXT_platform_device)";
    return;
  }
  EGLint count = 0;
  eglQueryDevicesEXT(0, nullptr, &count);
  std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(std::max(count, 0)));
  if (count > 0) eglQueryDevicesEXT(count, devices.data(), &count);
  if (count <= 0) tried += "\n  EGL device platform: no devices";
  for (EGLint i = 0; i < count; ++i) {
    EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[static_cast<std::size_t>(i)], nullptr);
    if (d != EGL_NO_DISPLAY) out.push_back({d, "EGL device " + std::to_string(i)});
  }
}

void add_surfaceless(const char* client, std::vector<Candidate>& out, std::string& tried) {
  if (!has_extension(client, "EGL_MESA_platform_surfaceless")) {
    tried += "\n  surfaceless: not supported (EGL_MESA_platform_surfaceless)";
    return;
  }
  EGLDisplay d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d != EGL_NO_DISPLAY) out.push_back({d, "surfaceless"});
}

// Every EGL device first (NVIDIA's headless path), then Mesa surfaceless.
std::vector<Candidate> candidate_displays(HeadlessPlatform platform, std::string& tried) {
  std::vector<Candidate> out;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (platform != HeadlessPlatform::surfaceless) add_devices(client, out, tried);
  if (platform != HeadlessPlatform::device) add_surfaceless(client, out, tried);
  return out;
}

// A context with no config where allowed (EGL_KHR_no_config_context), else any GL config.
Result<EGLConfig> pick_config(EGLDisplay d) {
  if (has_extension(eglQueryString(d, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) return EGL_NO_CONFIG_KHR;
  const EGLint attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  if (!eglChooseConfig(d, attribs, &config, 1, &n) || n < 1) return Error{"no OpenGL EGL config"};
  return config;
}

// A current GL 4.5 core context on `d` (initialised), or why not.
Result<EGLContext> make_context(EGLDisplay d, bool debug) {
  const char* exts = eglQueryString(d, EGL_EXTENSIONS);
  if (!has_extension(exts, "EGL_KHR_surfaceless_context")) return Error{"no EGL_KHR_surfaceless_context"};
  if (!has_extension(exts, "EGL_KHR_create_context")) return Error{"no EGL_KHR_create_context"};
  if (!eglBindAPI(EGL_OPENGL_API)) return Error{egl_error("eglBindAPI(EGL_OPENGL_API)")};
  auto config = pick_config(d);
  if (!config) return config.error();
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION_KHR, 4, EGL_CONTEXT_MINOR_VERSION_KHR, 5,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK_KHR, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT_KHR,
                            EGL_CONTEXT_FLAGS_KHR, debug ? EGL_CONTEXT_OPENGL_DEBUG_BIT_KHR : 0, EGL_NONE};
  EGLContext c = eglCreateContext(d, *config, EGL_NO_CONTEXT, attribs);
  if (c == EGL_NO_CONTEXT) return Error{egl_error("eglCreateContext(GL 4.5 core)")};
  if (!eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, c)) {
    std::string why = egl_error("eglMakeCurrent(surfaceless)");
    eglDestroyContext(d, c);
    return Error{why};
  }
  if (epoxy_gl_version() < 45) {
    std::string why = "GL " + std::to_string(epoxy_gl_version() / 10) + "." + std::to_string(epoxy_gl_version() % 10) +
                      " < 4.5 (" + gl_string(GL_RENDERER) + ")";
    eglMakeCurrent(d, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(d, c);
    return Error{why};
  }
  return c;
}

}  // namespace

Result<std::unique_ptr<HeadlessContext>> HeadlessContext::create(const HeadlessContextDesc& desc) {
  std::string tried;
  for (const Candidate& candidate : candidate_displays(desc.platform, tried)) {
    if (!display_users().acquire(candidate.display)) {
      tried += "\n  " + candidate.platform + ": " + egl_error("eglInitialize");
      continue;
    }
    auto context = make_context(candidate.display, desc.debug_output);
    if (!context) {
      tried += "\n  " + candidate.platform + ": " + context.error().message;
      display_users().release(candidate.display);
      continue;
    }
    std::unique_ptr<HeadlessContext> out(new HeadlessContext());
    out->display_ = candidate.display;
    out->context_ = *context;
    out->platform_ = candidate.platform;
    out->renderer_ = gl_string(GL_RENDERER);
    out->version_ = gl_string(GL_VERSION);
    if (desc.debug_output) forward_debug_output();
    return out;
  }
  return Error{"no headless OpenGL 4.5 core context:" + tried};
}

HeadlessContext::~HeadlessContext() {
  if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  display_users().release(display_);
}

Status HeadlessContext::make_current() {
  if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) return Error{egl_error("eglMakeCurrent")};
  return {};
}

}  // namespace octaray::gl
