// 00_headless_png: build a procedural scene, render one frame on the GPU in a
// headless OpenGL 4.5 context, and save it as a PNG. Public API only.
//   build/release/samples/00_headless_png [out.png]
#include <cstdio>

#include <octaray/builder.hpp>
#include <octaray/gl/headless_context.hpp>
#include <octaray/gl/renderer.hpp>
#include <octaray/image_io.hpp>
#include <octaray/procgen/scenes.hpp>

namespace {

int fail(const octaray::Error& error) {
  std::fprintf(stderr, "00_headless_png: %s\n", error.message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const char* output = argc > 1 ? argv[1] : "headless.png";
  constexpr int k_width = 640, k_height = 360;

  // 1. A generator and its tree: the csg scene at 256^3, branching 64.
  auto scene = octaray::procgen::make_scene("csg");
  if (!scene) return fail(scene.error());
  auto svo = octaray::build(**scene, {.depth = 8, .branching = octaray::Branching::b64});
  if (!svo) return fail(svo.error());

  // 2. A GL 4.5 context without a window (EGL device or Mesa surfaceless).
  auto context = octaray::gl::HeadlessContext::create();
  if (!context) return fail(context.error());

  // 3. The renderer lives in that context; the tree becomes a GPU buffer.
  auto renderer = octaray::gl::Renderer::create({});
  if (!renderer) return fail(renderer.error());
  if (auto s = (*renderer)->upload(*svo); !s) return fail(s.error());

  // 4. One frame from a look-at camera, with shadows.
  octaray::Camera camera = octaray::look_at({1.5f, 1.1f, 1.7f}, {0.5f, 0.35f, 0.5f}, 45.0f);
  octaray::RenderSettings settings{.shadows = true};
  if (auto s = (*renderer)->render(camera, settings, k_width, k_height); !s) return fail(s.error());

  // 5. Read it back (linear RGB, row 0 at the top) and save an sRGB PNG.
  auto color = (*renderer)->read_color();
  if (!color) return fail(color.error());
  if (auto s = octaray::save_image(output, k_width, k_height, *color); !s) return fail(s.error());
  std::printf("wrote %s (%dx%d) on %s\n", output, k_width, k_height, (*context)->renderer_name().c_str());
  return 0;
}
