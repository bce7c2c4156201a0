// GPU counters equal the CPU's (rays and iterations are deterministic),
// timer figures arrive from finished frames, and the counters compile out.
#include "gl_test.hpp"
#include "octaray/builder.hpp"
#include "octaray/procgen/scenes.hpp"

namespace octaray::test {
namespace {

class StatsTest : public GlTest {
 protected:
  void SetUp() override {
    GlTest::SetUp();
    // A scene with real normals, so that shadow rays are cast.
    auto generator = procgen::make_scene("csg");
    ASSERT_TRUE(generator.ok());
    auto svo = build(**generator, build_desc(7, Branching::b64));
    ASSERT_TRUE(svo.ok());
    svo_ = std::make_unique<Svo>(std::move(*svo));
  }
  std::unique_ptr<Svo> svo_;
  Camera camera_ = look_at({1.5f, 1.4f, 1.8f}, {0.5f, 0.4f, 0.5f});
};

TEST_F(StatsTest, CountersEqualTheCpuFigures) {
  auto renderer = make_renderer();
  ASSERT_NE(renderer, nullptr);
  ASSERT_TRUE(renderer->upload(*svo_).ok());
  for (bool shadows : {false, true}) {
    RenderSettings settings;
    settings.shadows = shadows;
    settings.reprojection = false;  // the CPU casts every frame in full
    auto cpu = render_cpu(*svo_, camera_, settings, {.width = 56, .height = 40});
    ASSERT_TRUE(cpu.ok());
    ASSERT_TRUE(renderer->render(camera_, settings, 56, 40).ok());
    glFinish();
    gl::RendererStats s = renderer->stats();
    ASSERT_TRUE(s.valid);
    EXPECT_EQ(s.frame.rays_cast, cpu->stats.rays_cast) << "shadows " << shadows;
    EXPECT_EQ(s.frame.total_iterations, cpu->stats.total_iterations);
    EXPECT_DOUBLE_EQ(s.frame.mean_iterations, cpu->stats.mean_iterations);
    EXPECT_EQ(s.frame.primary_rays, cpu->stats.primary_rays);
    EXPECT_EQ(s.frame.beam_steps, cpu->stats.beam_steps);
    EXPECT_GT(s.frame.beam_steps, 0u);
    if (shadows) {
      EXPECT_GT(s.frame.rays_cast, s.frame.primary_rays);
    }
  }
}

TEST_F(StatsTest, FiguresComeFromTheNewestFinishedFrame) {
  auto renderer = make_renderer();
  ASSERT_NE(renderer, nullptr);
  ASSERT_TRUE(renderer->upload(*svo_).ok());
  DrawTarget target(32, 32);
  for (int i = 0; i < 6; ++i) {
    ASSERT_TRUE(renderer->render(camera_, {}, 32, 32).ok());
    ASSERT_TRUE(renderer->present(0, 0, 32, 32).ok());
    gl::RendererStats s = renderer->stats();  // no wait: may lag behind
    if (s.valid) {
      EXPECT_LE(s.frame_index, static_cast<std::uint64_t>(i + 1));
    }
  }
  glFinish();
  gl::RendererStats s = renderer->stats();
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.frame_index, 6u);
  EXPECT_GT(s.raycast_ms, 0.0);
  EXPECT_GE(s.present_ms, 0.0);
  EXPECT_EQ(s.frame.wall_ms, s.beam_ms + s.reproject_ms + s.raycast_ms);
  EXPECT_GT(s.beam_ms, 0.0);
  EXPECT_EQ(s.node_buffer_bytes, svo_->byte_size());
  EXPECT_GE(s.frame_buffer_bytes, 32u * 32u * (8u + 32u));
  std::printf("[ STATS    ] raycast %.3f ms, present %.3f ms, %.2f Mrays/s, %llu rays\n", s.raycast_ms, s.present_ms,
              s.frame.mrays_per_s, static_cast<unsigned long long>(s.frame.rays_cast));
}

TEST_F(StatsTest, CountersOffCostNothingAndReadZero) {
  auto renderer = make_renderer({.gpu_stats = false, .gpu_timers = false});
  ASSERT_NE(renderer, nullptr);
  ASSERT_TRUE(renderer->upload(*svo_).ok());
  ASSERT_TRUE(renderer->render(camera_, {}, 32, 32).ok());
  glFinish();
  gl::RendererStats s = renderer->stats();
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.frame.rays_cast, 0u);
  EXPECT_EQ(s.raycast_ms, 0.0);
  // The hits are still right.
  auto cpu = render_cpu(*svo_, camera_, {}, {.width = 32, .height = 32});
  auto hits = renderer->read_hits();
  ASSERT_TRUE(hits.ok());
  for (std::size_t i = 0; i < hits->size(); ++i) EXPECT_EQ((*hits)[i].iterations, cpu->hits[i].iterations);
}

TEST_F(StatsTest, RendersIntoAHostTexture) {
  auto renderer = make_renderer();
  ASSERT_NE(renderer, nullptr);
  ASSERT_TRUE(renderer->upload(*svo_).ok());
  GLuint texture = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &texture);
  glTextureStorage2D(texture, 1, GL_RGBA8, 24, 20);
  ASSERT_TRUE(renderer->render_to_texture(texture, camera_, {}).ok());
  EXPECT_EQ(renderer->color_texture(), texture);
  EXPECT_EQ(renderer->width(), 24);
  auto color = renderer->read_color();
  ASSERT_TRUE(color.ok());
  auto cpu = render_cpu(*svo_, camera_, {}, {.width = 24, .height = 20});
  float worst = 0.0f;
  for (std::size_t i = 0; i < color->size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      worst = std::max(worst, std::abs((*color)[i][c] - std::clamp(cpu->color[i][c], 0.0f, 1.0f)));
    }
  }
  EXPECT_LE(worst, 0.5f / 255.0f + 1e-4f);  // rgba8 quantisation
  GLuint bad = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &bad);
  glTextureStorage2D(bad, 1, GL_R8, 4, 4);
  EXPECT_FALSE(renderer->render_to_texture(bad, camera_, {}).ok());
  glDeleteTextures(1, &bad);
  glDeleteTextures(1, &texture);
  // The host deleted the frame's texture: read_color and present say so
  // (they read a dead name, with a GL error).
  auto gone = renderer->read_color();
  ASSERT_FALSE(gone.ok());
  EXPECT_NE(gone.error().message.find("was deleted"), std::string::npos) << gone.error().message;
  DrawTarget target(24, 20);
  Status shown = renderer->present(0, 0, 24, 20);
  ASSERT_FALSE(shown.ok());
  EXPECT_NE(shown.error().message.find("was deleted"), std::string::npos) << shown.error().message;
}

}  // namespace
}  // namespace octaray::test
