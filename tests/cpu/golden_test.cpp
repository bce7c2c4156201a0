// Golden images: every built-in scene in every render mode, 128x128, CPU.
// Regenerate after an intended change of look with
//   OCTARAY_UPDATE_GOLDEN=1 build/release/tests/octaray_cpu_tests --gtest_filter='*Golden*'
// and review the PNGs in tests/golden/ before committing them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "octaray/builder.hpp"
#include "octaray/image_io.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/render.hpp"

namespace octaray {
namespace {

constexpr int k_size = 128;
constexpr int k_depth = 7;

std::filesystem::path golden_path(std::string_view scene, RenderMode mode) {
  return std::filesystem::path(OCTARAY_SOURCE_DIR) / "tests" / "golden" /
         (std::string(scene) + "_" + std::string(to_string(mode)) + ".png");
}

// 8-bit sRGB value of a linear channel, as the PNG holds it.
int encoded(float linear) { return static_cast<int>(std::lround(linear_to_srgb(linear) * 255.0f)); }

class Golden : public ::testing::TestWithParam<std::string> {};

TEST_P(Golden, EveryModeMatchesItsImage) {
  const std::string& name = GetParam();
  auto scene = procgen::make_scene(name);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  auto svo = build(**scene, {.depth = k_depth});
  ASSERT_TRUE(svo.ok());
  Camera camera = look_at({1.45f, 1.05f, 1.75f}, {0.5f, 0.35f, 0.5f});
  bool update = std::getenv("OCTARAY_UPDATE_GOLDEN") != nullptr;
  for (RenderMode mode : {RenderMode::shaded, RenderMode::normals, RenderMode::iterations, RenderMode::depth, RenderMode::lod}) {
    SCOPED_TRACE(std::string(to_string(mode)));
    // Beam off: the iteration heat map shows the full traversal (beam on
    // gives the same image in every other mode: beam_test.cpp).
    RenderSettings settings{.mode = mode, .shadows = true, .beam = false};
    auto frame = render_cpu(*svo, camera, settings, {.width = k_size, .height = k_size});
    ASSERT_TRUE(frame.ok());
    auto path = golden_path(name, mode);
    if (update) {
      std::filesystem::create_directories(path.parent_path());
      ASSERT_TRUE(save_image(path, k_size, k_size, frame->color).ok());
      continue;
    }
    auto golden = load_image(path);
    ASSERT_TRUE(golden.ok()) << golden.error().message << " (regenerate: see golden_test.cpp)";
    ASSERT_EQ(golden->width, k_size);
    ASSERT_EQ(golden->height, k_size);
    // Tolerance: other compilers' pow/tan may move a channel by a step or
    // two; a real change of look moves many pixels by much more.
    int off = 0;
    double total = 0.0;
    for (std::size_t i = 0; i < frame->color.size(); ++i) {
      for (int c = 0; c < 3; ++c) {
        int d = std::abs(encoded(frame->color[i][c]) - encoded(golden->rgb[i][c]));
        total += d;
        off += d > 3;
      }
    }
    EXPECT_LE(off, static_cast<int>(frame->color.size() * 3 / 200)) << "channels off by more than 3/255";
    EXPECT_LT(total / static_cast<double>(frame->color.size() * 3), 0.5) << "mean difference in 1/255 steps";
  }
}

INSTANTIATE_TEST_SUITE_P(BuiltinScenes, Golden, ::testing::Values("sphere", "menger", "terrain", "mandelbulb", "csg"));

}  // namespace
}  // namespace octaray
