// The beam pre-pass is conservative: with it on, every pixel's colour and hit
// (payload, node, level, t) are bit for bit those of the full traversal; only
// the iteration counts drop. Checked on the built-in scenes and random
// generators, every branching, LOD on and off, random cameras.
#include <cstdio>
#include <functional>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "hit_compare.hpp"
#include "octaray/builder.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/render.hpp"
#include "test_generators.hpp"

namespace octaray::test {
namespace {

struct BeamCase {
  std::string name;
  std::function<std::unique_ptr<Generator>()> make;
  int depth;
};

std::unique_ptr<Generator> builtin(const char* name) {
  auto g = procgen::make_scene(name);
  return g ? std::move(*g) : nullptr;
}

std::vector<BeamCase> cases() {
  return {
      {"sphere", [] { return builtin("sphere"); }, 8},
      {"menger", [] { return builtin("menger"); }, 7},
      {"terrain", [] { return builtin("terrain"); }, 7},
      {"mandelbulb", [] { return builtin("mandelbulb"); }, 7},
      {"csg", [] { return builtin("csg"); }, 8},
      {"boxes", [] { return std::make_unique<BoxesGenerator>(31u, 8, 14, 5); }, 8},
      {"noise", [] { return std::make_unique<NoiseGenerator>(32u, 0.2f, 4); }, 6},
  };
}

// Everything of a hit but the iteration count.
bool same_but_iterations(PixelHit a, PixelHit b) {
  a.iterations = b.iterations = 0;
  return same_hit(a, b);
}

class BeamTest : public ::testing::TestWithParam<int> {};  // branching

TEST_P(BeamTest, SameImageAndHitsInFewerIterations) {
  Branching branching = static_cast<Branching>(GetParam());
  for (const BeamCase& c : cases()) {
    SCOPED_TRACE(c.name);
    auto generator = c.make();
    ASSERT_NE(generator, nullptr);
    auto svo = build(*generator, {.depth = c.depth, .branching = branching});
    ASSERT_TRUE(svo.ok()) << svo.error().message;
    std::uint64_t off_iterations = 0, on_iterations = 0, beam_steps = 0, pixels = 0, hits = 0;
    std::size_t differing = 0;
    std::string first;
    std::vector<Camera> cameras = random_cameras(static_cast<std::uint32_t>(c.depth * 7 + GetParam()), 6);
    cameras.push_back(look_at({1.45f, 1.05f, 1.75f}, {0.5f, 0.35f, 0.5f}));  // the golden view
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      RenderSettings off{.lod_bias = i % 2 == 0 ? 1.0f : 0.0f, .shadows = true, .beam = false};
      RenderSettings on = off;
      on.beam = true;
      on.beam_tile = i == 3 ? 1 : i == 4 ? 16 : 8;
      auto a = render_cpu(*svo, cameras[i], off, {.width = 72, .height = 56});
      auto b = render_cpu(*svo, cameras[i], on, {.width = 72, .height = 56});
      ASSERT_TRUE(a.ok() && b.ok());
      for (std::size_t p = 0; p < a->hits.size(); ++p) {
        bool same = same_but_iterations(a->hits[p], b->hits[p]) && a->color[p] == b->color[p];
        if (!same && differing++ == 0) {
          first = "camera " + std::to_string(i) + " pixel " + std::to_string(p) + ": off " + describe(a->hits[p]) +
                  " | on " + describe(b->hits[p]);
        }
        EXPECT_LE(b->hits[p].iterations, a->hits[p].iterations);
        hits += a->hits[p].hit ? 1 : 0;
      }
      off_iterations += a->stats.total_iterations;
      on_iterations += b->stats.total_iterations;
      beam_steps += b->stats.beam_steps;
      pixels += a->hits.size();
      EXPECT_EQ(a->stats.beam_steps, 0u);
      EXPECT_GT(b->stats.beam_steps, 0u);
    }
    std::printf("[ BEAM     ] %-10s b%-3d %llu pixels (%llu hits): iterations/ray %.2f off, %.2f on (+%.2f beam steps/pixel)\n",
                c.name.c_str(), GetParam(), static_cast<unsigned long long>(pixels), static_cast<unsigned long long>(hits),
                static_cast<double>(off_iterations) / static_cast<double>(pixels),
                static_cast<double>(on_iterations) / static_cast<double>(pixels),
                static_cast<double>(beam_steps) / static_cast<double>(pixels));
    EXPECT_EQ(differing, 0u) << first;
    EXPECT_GT(hits, 0u);
    EXPECT_LT(on_iterations, off_iterations);
  }
}

INSTANTIATE_TEST_SUITE_P(Branchings, BeamTest, ::testing::Values(8, 64, 512),
                         [](const ::testing::TestParamInfo<int>& i) {
                           std::string name(1, 'b');  // built in place: GCC 12 warns (-Wrestrict) on "b" + std::string
                           return name.append(std::to_string(i.param));
                         });

TEST(Beam, BadTileSizesAreErrors) {
  RenderSettings s;
  s.beam_tile = 0;
  EXPECT_FALSE(check_settings(s));
  s.beam_tile = 65;
  EXPECT_FALSE(check_settings(s));
  s.beam_tile = 64;
  EXPECT_TRUE(check_settings(s));
}

}  // namespace
}  // namespace octaray::test
