// GPU hits equal CPU hits: the same shared traversal on both sides, so every
// pixel's hit flag, payload, node, level, t (exactly) and iteration count
// must agree, at branching 8, 64 and 512, depths up to 10, with and without
// LOD, on random cameras. Colours agree within float shading tolerance.
#include <functional>

#include "gl_test.hpp"
#include "hit_compare.hpp"
#include "octaray/builder.hpp"
#include "octaray/procgen/scenes.hpp"
#include "test_generators.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace octaray::test {
namespace {

struct SceneCase {
  const char* name;
  std::function<std::unique_ptr<Generator>()> make;
  int depth;
  Branching branching;
  bool dag = false;
};

// Names the case in test listings (instead of its bytes).
void PrintTo(const SceneCase& c, std::ostream* os) { *os << c.name; }

std::unique_ptr<Generator> scene(const char* name, const procgen::Params& params = {}) {
  auto g = procgen::make_scene(name, params);
  return g ? std::move(*g) : nullptr;
}

// A ball of radius 0.12 off the centre: a small tree even at depth 10.
std::unique_ptr<Generator> ball() {
  return scene("sphere", {{"radius", glm::vec3(0.12f)}, {"center_x", glm::vec3(0.42f)}, {"center_y", glm::vec3(0.55f)}});
}

// Small trees (a few MB): well inside llvmpipe's 128 MiB SSBO limit and
// quick to build in a sanitizer build. Depth 10 comes from a small ball,
// whose tree stays small at any branching.
const SceneCase k_cases[] = {
    {"boxes_d6_b8", [] { return std::make_unique<BoxesGenerator>(11u, 6, 12, 5); }, 6, Branching::b8},
    {"boxes_d8_b64", [] { return std::make_unique<BoxesGenerator>(12u, 8, 8, 5); }, 8, Branching::b64},
    {"boxes_d7_b512", [] { return std::make_unique<BoxesGenerator>(13u, 7, 8, 5); }, 7, Branching::b512},
    {"noise_d5_b8", [] { return std::make_unique<NoiseGenerator>(14u, 0.3f, 4); }, 5, Branching::b8},
    {"noise_d6_b64", [] { return std::make_unique<NoiseGenerator>(15u, 0.05f, 4); }, 6, Branching::b64},
    {"blobs_d7_b512", [] { return std::make_unique<BlobGenerator>(16u, 7); }, 7, Branching::b512},
    {"ball_d10_b8", [] { return ball(); }, 10, Branching::b8},
    {"ball_d10_b64", [] { return ball(); }, 10, Branching::b64},
    {"ball_d10_b512", [] { return ball(); }, 10, Branching::b512},
    {"sphere_d7_b8_dag", [] { return scene("sphere"); }, 7, Branching::b8, true},
    {"csg_d7_b64", [] { return scene("csg"); }, 7, Branching::b64},
    {"terrain_d6_b8", [] { return scene("terrain"); }, 6, Branching::b8},
    {"menger_d6_b64", [] { return scene("menger"); }, 6, Branching::b64},
};

class GpuMatchesCpu : public GlTest, public ::testing::WithParamInterface<SceneCase> {};

struct View {
  Camera camera;
  RenderSettings settings;
  VolumeTransform transform;
  int width, height;
};

// Each camera with LOD off, default and coarse, in shaded mode with and
// without shadows; one view through a rotated, scaled volume; one close up;
// odd sizes exercise partial workgroups.
std::vector<View> views(std::uint32_t seed) {
  std::vector<View> out;
  std::vector<Camera> cameras = random_cameras(seed, 6);
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    View v{cameras[i], {}, {}, 64, 64};
    v.settings.lod_bias = i % 3 == 0 ? 0.0f : i % 3 == 1 ? 1.0f : 3.0f;
    v.settings.shadows = i % 2 == 0;
    v.settings.beam = i % 4 != 3;       // the beam pre-pass on both sides, and off
    v.settings.reprojection = false;    // the CPU casts every pixel
    if (i == 2) v.width = 63, v.height = 47;
    out.push_back(v);
  }
  View turned{look_at({1.6f, 1.2f, 2.0f}, {0.5f, 0.4f, 0.5f}), {.reprojection = false}, {}, 64, 64};
  turned.transform.world_from_volume = glm::rotate(glm::scale(glm::mat4(1.0f), glm::vec3(1.3f)), 0.5f, glm::vec3(0.2f, 1.0f, 0.1f));
  out.push_back(turned);
  // Close up from inside the volume, towards the small ball's centre.
  out.push_back(View{look_at({0.46f, 0.63f, 0.74f}, {0.42f, 0.55f, 0.5f}), {.reprojection = false}, {}, 64, 64});
  return out;
}

TEST_P(GpuMatchesCpu, EveryPixelHitsTheSameNode) {
  const SceneCase& c = GetParam();
  auto generator = c.make();
  ASSERT_NE(generator, nullptr);
  auto svo = build(*generator, build_desc(c.depth, c.branching, c.dag));
  ASSERT_TRUE(svo.ok()) << svo.error().message;
  auto renderer = make_renderer({.color_format = gl::ColorFormat::rgba32f});
  ASSERT_NE(renderer, nullptr);
  Status uploaded = renderer->upload(*svo);
  ASSERT_TRUE(uploaded.ok()) << uploaded.error().message;

  HitDiff diff;
  std::size_t solid = 0;
  for (const View& v : views(static_cast<std::uint32_t>(c.depth * 131 + static_cast<int>(c.branching)))) {
    auto cpu = render_cpu(*svo, v.camera, v.settings, {.width = v.width, .height = v.height}, v.transform);
    ASSERT_TRUE(cpu.ok()) << cpu.error().message;
    ASSERT_TRUE(renderer->render(v.camera, v.settings, v.width, v.height, v.transform).ok());
    auto hits = renderer->read_hits();
    auto color = renderer->read_color();
    ASSERT_TRUE(hits.ok() && color.ok());
    compare_hits(*cpu, *hits, diff);
    compare_colors(*cpu, *color, diff);
    for (const PixelHit& h : cpu->hits) solid += h.hit ? 1 : 0;
  }
  std::printf("[ HITS     ] %s (%.1f MB): %zu pixels compared (%zu hits), %zu differ; max colour error %.3g\n",
              c.name, static_cast<double>(svo->byte_size()) / 1e6, diff.compared, solid, diff.differing,
              diff.max_color_error);
  EXPECT_EQ(diff.differing, 0u) << diff.first;
  EXPECT_GT(solid, 0u) << "no camera saw the scene: the test proves little";
  // Shading runs the same code; only libm vs driver pow/normalize rounding differs.
  EXPECT_LT(diff.max_color_error, 1e-4f);
}

INSTANTIATE_TEST_SUITE_P(Scenes, GpuMatchesCpu, ::testing::ValuesIn(k_cases),
                         [](const ::testing::TestParamInfo<SceneCase>& i) { return std::string(i.param.name); });

// Every render mode shades the same hits the same way.
TEST_F(GlTest, EveryRenderModeMatchesTheCpuImage) {
  BoxesGenerator generator(21u, 7, 10, 6);
  auto svo = build(generator, build_desc(7, Branching::b64));
  ASSERT_TRUE(svo.ok());
  auto renderer = make_renderer({.color_format = gl::ColorFormat::rgba32f});
  ASSERT_NE(renderer, nullptr);
  ASSERT_TRUE(renderer->upload(*svo).ok());
  Camera camera = look_at({1.7f, 1.3f, 1.9f}, {0.5f, 0.45f, 0.5f});
  for (RenderMode mode : {RenderMode::shaded, RenderMode::normals, RenderMode::iterations, RenderMode::depth, RenderMode::lod}) {
    RenderSettings settings;
    settings.mode = mode;
    settings.shadows = true;
    auto cpu = render_cpu(*svo, camera, settings, {.width = 48, .height = 40});
    ASSERT_TRUE(cpu.ok());
    ASSERT_TRUE(renderer->render(camera, settings, 48, 40).ok());
    HitDiff diff;
    compare_hits(*cpu, *renderer->read_hits(), diff);
    compare_colors(*cpu, *renderer->read_color(), diff);
    EXPECT_EQ(diff.differing, 0u) << to_string(mode) << ": " << diff.first;
    EXPECT_LT(diff.max_color_error, 1e-4f) << to_string(mode);
  }
}

// One frame of `svo` on the CPU reference and on a float-colour renderer:
// the CPU frame, and the GPU's colours (empty if the GPU failed).
struct TwoFrames {
  CpuFrame cpu;
  std::vector<glm::vec3> gpu;
};

TwoFrames render_both(const Svo& svo, const Camera& camera, const RenderSettings& settings, int width, int height) {
  TwoFrames f;
  auto cpu = render_cpu(svo, camera, settings, {.width = width, .height = height});
  auto renderer = gl::Renderer::create({.color_format = gl::ColorFormat::rgba32f});
  if (!cpu || !renderer || !(*renderer)->upload(svo).ok() || !(*renderer)->render(camera, settings, width, height).ok()) {
    return f;
  }
  f.cpu = std::move(*cpu);
  if (auto color = (*renderer)->read_color()) f.gpu = std::move(*color);
  return f;
}

// Straight away from the sun (it stands behind the camera) the half vector
// is the view direction, and dot(v, h) rounds above 1 for some pixels: the
// GPU's pow() of that negative base gave NaN, drawn black.
TEST_F(GlTest, PixelsFacingAwayFromTheSunAreFiniteAndMatchTheCpu) {
  BoxesGenerator generator(8u, 6, 0, 1);
  generator.boxes.push_back({{0, 0, 0}, {63, 63, 39}, make_payload({0.7f, 0.6f, 0.5f}, {0.0f, 0.0f, 1.0f})});  // facing +z
  auto svo = build(generator, build_desc(6, Branching::b8));
  ASSERT_TRUE(svo.ok());
  Camera camera = look_at({0.5f, 0.5f, 3.0f}, {0.5f, 0.5f, 0.5f}, 1.0f);  // 65 pixels within a degree
  RenderSettings settings;
  settings.sun_direction = {0.0f, 0.0f, 1.0f};
  TwoFrames f = render_both(*svo, camera, settings, 65, 65);
  ASSERT_EQ(f.gpu.size(), 65u * 65u);
  std::size_t not_finite = 0;
  for (const glm::vec3& c : f.gpu) not_finite += std::isfinite(c.x + c.y + c.z) ? 0 : 1;
  EXPECT_EQ(not_finite, 0u);
  HitDiff diff;
  compare_colors(f.cpu, f.gpu, diff);
  EXPECT_LT(diff.max_color_error, 1e-4f);
}

// read_color() reads a frame in bands of rows (4 MiB of float RGBA each, for
// GL's 32-bit sizes): a frame of two bands, the second partial, is read whole.
TEST_F(GlTest, ColourOfAFrameOfSeveralReadBandsMatchesTheCpuImage) {
  BoxesGenerator generator(33u, 7, 10, 6);
  auto svo = build(generator, build_desc(7, Branching::b8));
  ASSERT_TRUE(svo.ok());
  constexpr int k_width = 512, k_height = 600;  // 512 x 16 bytes a row: bands of 512 rows
  Camera camera = look_at({1.7f, 1.3f, 1.9f}, {0.5f, 0.45f, 0.5f});
  RenderSettings settings;  // shaded: the sky's colour differs from row to row
  TwoFrames f = render_both(*svo, camera, settings, k_width, k_height);
  ASSERT_EQ(f.gpu.size(), static_cast<std::size_t>(k_width * k_height));
  HitDiff diff;
  compare_colors(f.cpu, f.gpu, diff);
  EXPECT_LT(diff.max_color_error, 1e-4f);
}

}  // namespace
}  // namespace octaray::test
