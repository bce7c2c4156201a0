// libFuzzer target for scene files: any text must give a scene or an Error,
// never a crash, undefined behaviour, a hang or a leak. A scene that parses
// and names a built-in generator is made with its parameters (any value the
// file holds: procgen's range checks are under test too), built at depth 5
// at most, and rendered (12x12, CPU) with the file's camera and render
// settings, so every field the file sets reaches the code that uses it.
//
// Build as for gltf_fuzz.cpp (see its top), but with -DOCTARAY_BUILD_APPS=ON
// (the scene parser lives in editor/common; only the target is built):
//   cmake --build build-fuzz --target octaray_scene_fuzz
//   build-fuzz/tests/fuzz/octaray_scene_fuzz build-fuzz/corpus-scene tests/fuzz/corpus \
//     -max_total_time=60 -max_len=4096 -dict=tests/fuzz/scene.dict
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "octaray/builder.hpp"
#include "octaray/log.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/render.hpp"
#include "scene_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] {  // warnings about bad files are expected by the thousand
    octaray::set_log_callback([](octaray::LogLevel, std::string_view) {});
    return true;
  }();
  (void)quiet;
  std::string text(reinterpret_cast<const char*>(data), size);
  auto scene = octaray::editor::parse_scene_json(text, "fuzz.json");
  if (!scene || scene->generator.empty()) return 0;
  auto generator = octaray::procgen::make_scene(scene->generator, scene->params);
  if (!generator) return 0;
  auto svo = octaray::build(**generator, {.depth = std::min(scene->depth, 5), .branching = scene->branching,
                                          .dag = scene->dag, .threads = 1});
  if (!svo) return 0;
  octaray::RenderSettings settings = scene->render;
  settings.max_iterations = std::min(settings.max_iterations, 512);
  auto frame = octaray::render_cpu(*svo, octaray::editor::scene_camera(*scene), settings,
                                   {.width = 12, .height = 12, .threads = 1});
  (void)frame;
  return 0;
}
