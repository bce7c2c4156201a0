// A program outside the octaray tree, on the installed (or added) package:
// builds the sphere scene, renders it on the CPU at 64x64 and exits 0 only if
// some pixels hit and some miss. It uses every target: octaray::procgen and
// octaray::core for the frame, octaray::import to save it (when given a
// path), octaray::gl for a headless context (only with --gl; its result does
// not change the exit code, so no GL driver is needed).
//   package_consumer [out.png] [--gl]
#include <cstdio>
#include <string_view>

#include <octaray/builder.hpp>
#include <octaray/gl/headless_context.hpp>
#include <octaray/image_io.hpp>
#include <octaray/procgen/scenes.hpp>
#include <octaray/render.hpp>
#include <octaray/world.hpp>

namespace {

int fail(const octaray::Error& error) {
  std::fprintf(stderr, "package_consumer: %s\n", error.message.c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  constexpr int k_size = 64;
  const char* output = nullptr;
  bool try_gl = false;
  for (int i = 1; i < argc; ++i) {
    if (std::string_view(argv[i]) == "--gl") try_gl = true;
    else output = argv[i];
  }

  auto scene = octaray::procgen::make_scene("sphere");
  if (!scene) return fail(scene.error());
  auto svo = octaray::build(**scene, {.depth = 6});
  if (!svo) return fail(svo.error());
  octaray::World world;  // the README's designated initialisers, as a game writes them
  auto volume = world.add_volume(*svo, {.description = "sphere"});
  if (!volume) return fail(volume.error());
  if (auto instance = world.add_instance(*volume, {.world_from_volume = glm::mat4(1.0f)}); !instance) {
    return fail(instance.error());
  }

  const octaray::Camera camera = octaray::look_at({1.6f, 1.2f, 1.9f}, {0.5f, 0.5f, 0.5f}, 45.0f);
  auto frame = octaray::render_cpu(*svo, camera, {}, {.width = k_size, .height = k_size});
  if (!frame) return fail(frame.error());
  int hits = 0;
  for (const octaray::PixelHit& hit : frame->hits) hits += hit.hit ? 1 : 0;
  const int pixels = k_size * k_size;
  std::printf("%d of %d pixels hit\n", hits, pixels);

  if (output) {
    if (auto s = octaray::save_image(output, k_size, k_size, frame->color); !s) return fail(s.error());
    std::printf("wrote %s\n", output);
  }
  if (try_gl) {
    auto context = octaray::gl::HeadlessContext::create();
    std::printf("GL context: %s\n", context ? (*context)->renderer_name().c_str() : context.error().message.c_str());
  }
  return hits > 0 && hits < pixels ? 0 : 1;
}
