// 01_embed_glfw: a host program that owns its GLFW window, its GL context and
// its own drawing, and lets octaray raycast into its frame. Public API only.
//   build/release/samples/01_embed_glfw [--frames N]
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <cstring>
#include <string>

#include <epoxy/gl.h>
#include <GLFW/glfw3.h>

#include <octaray/builder.hpp>
#include <octaray/gl/renderer.hpp>
#include <octaray/procgen/scenes.hpp>

int main(int argc, char** argv) {
  int frames = argc > 2 && std::strcmp(argv[1], "--frames") == 0 ? std::atoi(argv[2]) : -1;
  if (!glfwInit()) return std::fprintf(stderr, "01_embed_glfw: no display\n"), 1;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  GLFWwindow* window = glfwCreateWindow(960, 540, "octaray in a host loop", nullptr, nullptr);
  if (!window) return std::fprintf(stderr, "01_embed_glfw: no OpenGL 4.5 window\n"), glfwTerminate(), 1;
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);

  auto fail = [&](const std::string& message) {
    std::fprintf(stderr, "01_embed_glfw: %s\n", message.c_str());
    glfwDestroyWindow(window);
    glfwTerminate();
    return 1;
  };
  auto scene = octaray::procgen::make_scene("sphere");
  if (!scene) return fail(scene.error().message);
  auto svo = octaray::build(**scene, {.depth = 8});
  if (!svo) return fail(svo.error().message);
  auto renderer = octaray::gl::Renderer::create({});
  if (!renderer) return fail(renderer.error().message);
  if (octaray::Status up = (*renderer)->upload(*svo); !up) return fail(up.error().message);

  for (int frame = 0; !glfwWindowShouldClose(window) && frame != frames; ++frame) {
    int w, h;
    glfwGetFramebufferSize(window, &w, &h);
    // The host's own state and drawing: octaray saves and restores what it touches.
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, w, h);
    glClearColor(0.1f, 0.1f, 0.12f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);

    // octaray draws into the right two thirds of the window, orbiting.
    float angle = static_cast<float>(glfwGetTime()) * 0.4f;
    octaray::Camera camera = octaray::look_at({0.5f + 1.4f * std::sin(angle), 0.9f, 0.5f + 1.4f * std::cos(angle)}, glm::vec3(0.5f));
    int view_w = w * 2 / 3;
    if (view_w > 0 && h > 0 && (*renderer)->render(camera, {}, view_w, h)) (*renderer)->present(w - view_w, 0, view_w, h);

    glfwSwapBuffers(window);
    glfwPollEvents();
  }
  renderer->reset();  // GL objects go before the context does
  glfwDestroyWindow(window);
  glfwTerminate();
  return 0;
}
