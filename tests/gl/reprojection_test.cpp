// Reprojection on the GPU raycaster: a static view casts nothing after its
// first frame and shows the same image; a smooth flight re-casts few pixels
// and stays close to full renders; moving, editing or re-uploading the
// volume (or changing how it is shaded) re-casts every pixel, so no stale
// pixel survives (checked against the CPU reference, hit for hit).
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "gl_test.hpp"
#include "hit_compare.hpp"
#include "octaray/builder.hpp"
#include "octaray/camera_path.hpp"
#include "octaray/procgen/scenes.hpp"

#include <glm/gtc/matrix_transform.hpp>

namespace octaray::test {
namespace {

constexpr int k_size = 96;

Svo build_scene(const char* name, int depth, Branching branching = Branching::b8) {
  auto generator = procgen::make_scene(name);
  EXPECT_TRUE(generator.ok());
  auto svo = build(**generator, build_desc(depth, branching));
  EXPECT_TRUE(svo.ok());
  return std::move(*svo);
}

// The newest frame's figures, once the GPU has finished it.
gl::RendererStats finished_stats(gl::Renderer& renderer) {
  glFinish();
  return renderer.stats();
}

// PSNR in dB of display-encoded (sRGB, clamped) colours; +inf when equal.
double psnr(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  auto encode = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  };
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      double d = encode(a[i][c]) - encode(b[i][c]);
      sum += d * d;
    }
  }
  double mse = sum / static_cast<double>(3 * a.size());
  return mse == 0.0 ? INFINITY : 10.0 * std::log10(1.0 / mse);
}

RenderSettings reprojecting() {
  RenderSettings s;
  s.shadows = true;
  s.reprojection = true;
  s.refresh_period = 60;
  return s;
}

// One frame of a flight: the reprojecting renderer's figures, the full
// render's, and the PSNR of the reused image against the full one.
struct FlightFrame {
  gl::RendererStats reused, full;
  double psnr = 0.0;
};

// Flies `cameras` with a reprojecting renderer beside one that casts every
// pixel (the reference), the tree uploaded to both; reused surfaces
// confirmed (`verify`) or trusted. Empty if a renderer failed.
std::vector<FlightFrame> fly(std::unique_ptr<gl::Renderer> reusing, std::unique_ptr<gl::Renderer> full, const Svo& svo,
                             const std::vector<Camera>& cameras, int size, bool verify) {
  std::vector<FlightFrame> frames;
  if (!reusing || !full || !reusing->upload(svo).ok() || !full->upload(svo).ok()) return frames;
  RenderSettings settings = reprojecting();
  settings.reprojection_verify = verify;
  RenderSettings cast_all = settings;
  cast_all.reprojection = false;
  for (const Camera& camera : cameras) {
    FlightFrame f;
    if (!reusing->render(camera, settings, size, size).ok()) return {};
    f.reused = finished_stats(*reusing);
    if (!full->render(camera, cast_all, size, size).ok()) return {};
    f.full = finished_stats(*full);
    auto reused = reusing->read_color();
    auto truth = full->read_color();
    if (!reused.ok() || !truth.ok()) return {};
    f.psnr = psnr(*reused, *truth);
    frames.push_back(f);
  }
  return frames;
}

// Past the refresh period too: a still view reuses every sample on its own
// ray, which is exact, so the refresh never has anything to renew.
TEST_F(GlTest, StaticViewCastsNothingAfterTheFirstFrame) {
  Svo svo = build_scene("terrain", 8);
  auto renderer = make_renderer({.color_format = gl::ColorFormat::rgba32f});
  ASSERT_NE(renderer, nullptr);
  ASSERT_TRUE(renderer->upload(svo).ok());
  Camera camera = look_at({1.45f, 1.05f, 1.75f}, {0.5f, 0.35f, 0.5f});
  RenderSettings settings = reprojecting();
  settings.refresh_period = 3;
  ASSERT_TRUE(renderer->render(camera, settings, k_size, k_size).ok());
  gl::RendererStats first = finished_stats(*renderer);
  // Every pixel cast but those the beam pre-pass proved misses: as on the CPU.
  auto cpu = render_cpu(svo, camera, reprojecting(), {.width = k_size, .height = k_size});
  ASSERT_TRUE(cpu.ok());
  EXPECT_EQ(first.frame.primary_rays, cpu->stats.primary_rays);
  EXPECT_GT(first.frame.primary_rays, static_cast<std::uint64_t>(k_size * k_size / 4));
  auto color = renderer->read_color();
  auto hits = renderer->read_hits();
  ASSERT_TRUE(color.ok() && hits.ok());
  for (int frame = 2; frame <= 8; ++frame) {
    ASSERT_TRUE(renderer->render(camera, settings, k_size, k_size).ok());
    gl::RendererStats s = finished_stats(*renderer);
    EXPECT_EQ(s.frame.primary_rays, 0u) << "frame " << frame;
    EXPECT_EQ(s.frame.rays_cast, 0u) << "frame " << frame;
    EXPECT_EQ(s.frame.recast_fraction, 0.0);
    auto again = renderer->read_color();
    auto again_hits = renderer->read_hits();
    ASSERT_TRUE(again.ok() && again_hits.ok());
    EXPECT_EQ(*again, *color) << "frame " << frame;
    std::size_t off = 0;
    for (std::size_t i = 0; i < hits->size(); ++i) {
      const PixelHit& a = (*hits)[i];
      const PixelHit& b = (*again_hits)[i];
      bool same = a.hit == b.hit && a.payload == b.payload && a.node_origin == b.node_origin && a.level == b.level &&
                  (!a.hit || std::abs(a.t - b.t) <= 1e-5f * a.t) && b.iterations == 0;
      off += same ? 0 : 1;
    }
    EXPECT_EQ(off, 0u) << "frame " << frame;
  }
}

// A camera that only translates (a strafe: every ray keeps its direction)
// brings the sphere in from beside the view: the pixels it enters, sky the
// frame before, show it. A sample counts as on its own ray only from the
// same origin; before, a miss with the same direction was kept.
TEST_F(GlTest, StrafingCameraShowsWhatComesIntoView) {
  const int size = 128;
  Svo svo = build_scene("sphere", 7);
  CameraPath path;
  path.duration = 1.0;
  path.keys.push_back({{-1.5f, 0.5f, 3.0f}, {-1.5f, 0.5f, 0.5f}, 20.0f, 0.0});
  path.keys.push_back({{0.5f, 0.5f, 3.0f}, {0.5f, 0.5f, 0.5f}, 20.0f, 1.0});
  ASSERT_TRUE(check_camera_path(path).ok());
  std::vector<Camera> cameras = sample_camera_path(path, 30);
  for (bool verify : {true, false}) {
    SCOPED_TRACE(verify ? "confirmed" : "trusted");
    auto frames = fly(make_renderer({.color_format = gl::ColorFormat::rgba32f}),
                      make_renderer({.color_format = gl::ColorFormat::rgba32f}), svo, cameras, size, verify);
    ASSERT_EQ(frames.size(), cameras.size());
    double worst = INFINITY;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      worst = std::min(worst, frames[i].psnr);
      EXPECT_GE(frames[i].psnr, 40.0) << "frame " << i;
    }
    std::printf("[ REPROJ   ] strafe, %s: worst PSNR %.1f dB\n", verify ? "confirmed" : "trusted", worst);
  }
}

// A smooth flight over the terrain (a slow orbit and descent, the view
// tilted down), 24 frames, reprojected both ways. Stated bounds, on these
// 128x128 frames: every frame at 40 dB PSNR or better against the full render
// of the same camera, and on average under 15% of the pixels cast in full
// after the first frame.
//  - Confirmed (reprojection_verify on): reprojected pixels are confirmed by
//    a short ray (counted apart: verified_rays) and shaded again, so the
//    error comes only from a surface never seen that lies more than two
//    nodes in front, and from sun visibility carried over within a quarter
//    voxel.
//  - Trusted (off): a pixel whose ray enters the nearest of its 3x3
//    neighbourhood's sample nodes through the face that sample's ray
//    entered, with no hole or miss around it, takes that node without a ray;
//    fewer rays are traced than when confirming (pixels whose ray enters no
//    sampled node, about a quarter here where nodes are under a pixel wide,
//    are still confirmed by a short ray).
TEST_F(GlTest, SmoothFlightReusesMostPixelsCloseToFullRenders) {
  const int size = 128;
  Svo svo = build_scene("terrain", 9);
  CameraPath path;
  path.duration = 1.0;
  for (int k = 0; k < 4; ++k) {
    float a = 0.55f + 0.1f * static_cast<float>(k);
    float r = 0.95f - 0.04f * static_cast<float>(k);
    path.keys.push_back({{0.5f + r * std::cos(a), 1.05f - 0.03f * static_cast<float>(k), 0.5f + r * std::sin(a)},
                         {0.5f, 0.2f, 0.5f}, 50.0f, static_cast<double>(k) / 3.0});
  }
  ASSERT_TRUE(check_camera_path(path).ok());
  std::vector<Camera> cameras = sample_camera_path(path, 24);
  std::uint64_t rays[2] = {0, 0};
  for (bool verify : {true, false}) {
    SCOPED_TRACE(verify ? "confirmed" : "trusted");
    auto frames = fly(make_renderer({.color_format = gl::ColorFormat::rgba32f}),
                      make_renderer({.color_format = gl::ColorFormat::rgba32f}), svo, cameras, size, verify);
    ASSERT_EQ(frames.size(), cameras.size());
    double recast = 0.0, verified = 0.0, worst = INFINITY, mean_psnr = 0.0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const gl::RendererStats &s = frames[i].reused, &f = frames[i].full;
      double db = frames[i].psnr;
      if (i == 0) {
        EXPECT_EQ(s.frame.primary_rays, f.frame.primary_rays);
        EXPECT_EQ(db, INFINITY);
        continue;
      }
      rays[verify ? 0 : 1] += s.frame.rays_cast;
      recast += s.frame.recast_fraction;
      verified += static_cast<double>(s.frame.verified_rays) / static_cast<double>(size * size);
      worst = std::min(worst, db);
      mean_psnr += std::min(db, 99.0);
      EXPECT_GE(db, 40.0) << "frame " << i;
    }
    double n = static_cast<double>(cameras.size() - 1);
    std::printf("[ REPROJ   ] %s, %zu frames %dx%d: mean %.1f%% cast in full, %.1f%% verified, %llu rays; PSNR mean %.1f dB, "
                "worst %.1f dB\n",
                verify ? "confirmed" : "trusted", cameras.size(), size, size, 100.0 * recast / n, 100.0 * verified / n,
                static_cast<unsigned long long>(rays[verify ? 0 : 1]), mean_psnr / n, worst);
    EXPECT_LT(recast / n, 0.15);
    EXPECT_GT(verified / n, 0.0);  // the flight moved: reused surfaces were confirmed
  }
  EXPECT_LT(rays[1], rays[0]);
}

// The rolling refresh, along a slow flight with a short refresh period P:
// a pixel is cast in full again once every P frames, by tiles that take
// turns, so no frame re-casts most of the image at once (as it would if
// every sample expired at the same age), and with reused surfaces trusted
// (no confirming ray) no pixel that shows a surface goes P frames without
// a ray of its own.
TEST_F(GlTest, RollingRefreshSpreadsOverThePeriod) {
  constexpr int k_period = 6;
  constexpr int k_frames = 4 * k_period + 1;
  Svo svo = build_scene("terrain", 8);
  CameraPath path;
  path.duration = 1.0;
  path.keys.push_back({{1.45f, 1.05f, 1.75f}, {0.5f, 0.35f, 0.5f}, 50.0f, 0.0});
  path.keys.push_back({{1.38f, 1.03f, 1.79f}, {0.5f, 0.33f, 0.5f}, 50.0f, 1.0});
  ASSERT_TRUE(check_camera_path(path).ok());
  std::vector<Camera> cameras = sample_camera_path(path, k_frames);
  for (bool verify : {true, false}) {
    SCOPED_TRACE(verify ? "confirmed" : "trusted");
    auto renderer = make_renderer({.color_format = gl::ColorFormat::rgba32f});
    ASSERT_NE(renderer, nullptr);
    ASSERT_TRUE(renderer->upload(svo).ok());
    RenderSettings settings = reprojecting();
    settings.refresh_period = k_period;
    settings.reprojection_verify = verify;
    std::vector<int> unseen(static_cast<std::size_t>(k_size * k_size), 0);  // frames since the pixel's last ray
    std::uint64_t first = 0, most = 0, total = 0;
    int stale = 0;
    for (int i = 0; i < k_frames; ++i) {
      ASSERT_TRUE(renderer->render(cameras[static_cast<std::size_t>(i)], settings, k_size, k_size).ok());
      std::uint64_t cast = finished_stats(*renderer).frame.primary_rays;
      auto hits = renderer->read_hits();
      ASSERT_TRUE(hits.ok());
      for (std::size_t p = 0; p < hits->size(); ++p) {
        const PixelHit& h = (*hits)[p];
        unseen[p] = h.iterations > 0 || !h.hit ? 0 : unseen[p] + 1;
        if (unseen[p] >= k_period) stale += 1;
      }
      if (i == 0) {
        first = cast;
        continue;
      }
      most = std::max(most, cast);
      total += cast;
    }
    std::printf("[ REFRESH  ] %s, period %d: first frame %llu rays in full, then at most %llu, mean %.1f\n",
                verify ? "confirmed" : "trusted", k_period, static_cast<unsigned long long>(first),
                static_cast<unsigned long long>(most), static_cast<double>(total) / (k_frames - 1));
    // Each frame renews about 1/P of the image plus what came into view.
    EXPECT_LT(most, first / 2);
    EXPECT_GT(total, first * (k_frames - 1) / (2 * k_period));  // the refresh ran
    EXPECT_EQ(stale, 0);
  }
}

// Each kind of change, then the frame must be the CPU reference's, hit for hit.
TEST_F(GlTest, MovingEditingOrReshadingAVolumeRecastsItsPixels) {
  Svo svo = build_scene("csg", 7, Branching::b64);
  auto renderer = make_renderer({.color_format = gl::ColorFormat::rgba32f});
  ASSERT_NE(renderer, nullptr);
  ASSERT_TRUE(renderer->upload(svo).ok());
  Camera camera = look_at({1.5f, 1.1f, 1.8f}, {0.5f, 0.35f, 0.5f});
  RenderSettings settings = reprojecting();
  VolumeTransform placed;
  auto expect_full_frame = [&](const Svo& tree, const RenderSettings& s, const VolumeTransform& t, const char* what) {
    ASSERT_TRUE(renderer->render(camera, s, k_size, k_size, t).ok());
    gl::RendererStats stats = finished_stats(*renderer);
    RenderSettings reference = s;
    reference.reprojection = false;
    auto cpu = render_cpu(tree, camera, reference, {.width = k_size, .height = k_size}, t);
    ASSERT_TRUE(cpu.ok());
    EXPECT_EQ(stats.frame.primary_rays, cpu->stats.primary_rays) << what;
    EXPECT_EQ(stats.frame.rays_cast, cpu->stats.rays_cast) << what;
    HitDiff diff;
    compare_hits(*cpu, *renderer->read_hits(), diff);
    compare_colors(*cpu, *renderer->read_color(), diff);
    EXPECT_EQ(diff.differing, 0u) << what << ": " << diff.first;
    EXPECT_LT(diff.max_color_error, 1e-4f) << what;
  };
  ASSERT_TRUE(renderer->render(camera, settings, k_size, k_size).ok());
  ASSERT_TRUE(renderer->render(camera, settings, k_size, k_size).ok());
  EXPECT_EQ(finished_stats(*renderer).frame.primary_rays, 0u);

  placed.world_from_volume = glm::translate(glm::mat4(1.0f), glm::vec3(0.04f, 0.0f, -0.03f));
  expect_full_frame(svo, settings, placed, "moved");

  // An edit: the root's first child block keeps its shape, every payload of
  // its nodes turns red.
  Svo edited = svo;
  std::vector<std::uint32_t> words(edited.words().begin(), edited.words().end());
  const ChildBlock block = child_block(words, edited.header().root.child, edited.bits());
  const std::uint32_t first = block.offset + block.header_words(), children = block.payload_count();
  for (std::uint32_t c = 0; c < children; ++c) {
    std::uint32_t& payload = words[first + c];
    payload = (payload & OCTARAY_NORMAL_MASK) | (0xF800u << OCTARAY_COLOR_SHIFT);
  }
  const Svo rebuilt(edited.header(), std::move(words));
  ASSERT_TRUE(renderer->update_range(rebuilt, first, children).ok());
  expect_full_frame(rebuilt, settings, placed, "edited");

  RenderSettings turned = settings;
  turned.sun_direction = {-0.3f, 0.9f, 0.2f};
  expect_full_frame(rebuilt, turned, placed, "sun moved");

  ASSERT_TRUE(renderer->upload(svo).ok());
  expect_full_frame(svo, turned, placed, "re-uploaded");

  renderer->invalidate_history();
  expect_full_frame(svo, turned, placed, "invalidated");
}

}  // namespace
}  // namespace octaray::test
