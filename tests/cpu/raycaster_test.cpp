// The traversal against an independent reference: a plain voxel DDA
// (Amanatides-Woo) over a dense grid filled from the generator.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>
#include <vector>

#include "cpu_shader.hpp"
#include "octaray/builder.hpp"
#include "octaray/render.hpp"
#include "octaray/procgen/scenes.hpp"
#include "test_generators.hpp"

namespace octaray {
namespace {

using shader::TraceHit;
using shader::TraceRay;

constexpr Branching k_branchings[] = {Branching::b8, Branching::b64, Branching::b512};

shader::SvoInfo info_of(const Svo& svo) {
  return {svo.root().payload, svo.root().child, svo.header().interior, svo.levels(), svo.bits(), svo.depth()};
}

TraceHit trace(const Svo& svo, const TraceRay& ray) {
  shader::NodeBuf buf{svo.words().data(), static_cast<std::uint32_t>(svo.words().size())};
  return shader::svo_trace(buf, info_of(svo), ray);
}

TraceRay make_ray(glm::vec3 o, glm::vec3 d, float t_min = 0.0f, float t_max = 3.0e38f) {
  TraceRay r;
  r.origin = o, r.dir = d, r.t_min = t_min, r.t_max = t_max, r.lod_cone = 0.0f, r.max_iterations = 1 << 20;
  return r;
}

struct DdaHit {
  bool hit = false;
  float t = 0.0f;
  glm::ivec3 cell{0};
};

// The reference: one voxel at a time. The conventions it shares with the
// octree are only those that define the answer: a plane is crossed at
// t = (plane - o) / d (with 1/d of a zero component taken as 1e20), and at
// equal t the lower axis steps first.
class Dda {
 public:
  Dda(const Generator& gen, int depth) : n_(1 << depth), solid_(static_cast<std::size_t>(n_) * n_ * n_) {
    for (int z = 0; z < n_; ++z)
      for (int y = 0; y < n_; ++y)
        for (int x = 0; x < n_; ++x) solid_[index({x, y, z})] = gen.sample({x, y, z}, depth) != k_empty;
  }

  DdaHit trace(const TraceRay& r) const {
    glm::vec3 inv;
    for (int a = 0; a < 3; ++a) inv[a] = (r.dir[a] < 0.0f ? -1.0f : 1.0f) / std::max(std::abs(r.dir[a]), 1e-20f);
    auto t_of = [&](int a, int plane) { return (static_cast<float>(plane) - r.origin[a]) * inv[a]; };
    float t_enter = -3.0e38f, t_exit = 3.0e38f;
    int entry = -1;
    for (int a = 0; a < 3; ++a) {
      float t0 = t_of(a, 0), t1 = t_of(a, n_);
      if (std::min(t0, t1) > t_enter) t_enter = std::min(t0, t1), entry = a;
      t_exit = std::min(t_exit, std::max(t0, t1));
    }
    if (t_enter < r.t_min) t_enter = r.t_min, entry = -1;
    float t_end = std::min(t_exit, r.t_max);
    DdaHit h;
    if (t_enter > t_end) return h;
    // Start cell: count the planes crossed by t_enter on each axis.
    glm::ivec3 cell;
    for (int a = 0; a < 3; ++a) {
      int first = entry < 0 ? 3 : entry;
      int crossed = 0;
      for (int k = 1; k < n_; ++k) {
        float t = t_of(a, k);
        crossed += (a != entry) && (t < t_enter || (t == t_enter && a < first));
      }
      cell[a] = inv[a] > 0.0f ? (a == entry ? 0 : crossed) : (a == entry ? n_ - 1 : n_ - 1 - crossed);
    }
    float t = t_enter;
    while (true) {
      if (solid_[index(cell)]) return {true, t, cell};
      int axis = 0;
      float t_next = 3.0e38f;
      for (int a = 0; a < 3; ++a) {
        float tp = t_of(a, inv[a] > 0.0f ? cell[a] + 1 : cell[a]);
        if (tp < t_next) t_next = tp, axis = a;
      }
      if (t_next > t_end) return h;
      cell[axis] += inv[axis] > 0.0f ? 1 : -1;
      if (cell[axis] < 0 || cell[axis] >= n_) return h;
      t = std::max(t, t_next);
    }
  }

 private:
  std::size_t index(glm::ivec3 v) const {
    return (static_cast<std::size_t>(v.z) * n_ + static_cast<std::size_t>(v.y)) * n_ + static_cast<std::size_t>(v.x);
  }
  int n_;
  std::vector<char> solid_;
};

// Random rays of every awkward kind: general, axis-aligned, along voxel
// edges, through corners, starting inside, and missing the grid.
std::vector<TraceRay> awkward_rays(std::mt19937& rng, int depth, int count) {
  float n = std::ldexp(1.0f, depth);
  std::uniform_real_distribution<float> in(0.0f, n), around(-0.5f * n, 1.5f * n), unit(-1.0f, 1.0f);
  std::uniform_int_distribution<int> cell(0, static_cast<int>(n)), axis(0, 2), kind(0, 5);
  std::vector<TraceRay> rays;
  for (int i = 0; i < count; ++i) {
    glm::vec3 o(around(rng), around(rng), around(rng));
    glm::vec3 target(in(rng), in(rng), in(rng));
    glm::vec3 d = target - o;
    switch (kind(rng)) {
      case 0: break;  // general
      case 1: {       // axis-aligned, from outside, through voxel centres or planes
        int a = axis(rng);
        d = glm::vec3(0.0f);
        d[a] = unit(rng) < 0.0f ? -1.0f : 1.0f;
        o = glm::vec3(static_cast<float>(cell(rng)) + (kind(rng) < 3 ? 0.5f : 0.0f), static_cast<float>(cell(rng)),
                      static_cast<float>(cell(rng)) + 0.5f);
        o[a] = d[a] > 0.0f ? -3.0f : n + 3.0f;
        break;
      }
      case 2: {  // along an edge: two integer coordinates, moving on the third
        int a = axis(rng);
        o = glm::vec3(static_cast<float>(cell(rng)), static_cast<float>(cell(rng)), static_cast<float>(cell(rng)));
        d = glm::vec3(0.0f);
        d[a] = 1.0f;
        d[(a + 1) % 3] = kind(rng) < 3 ? 0.0f : 0.5f;
        o[a] = -2.0f;
        break;
      }
      case 3: {  // through corners: diagonal from an integer point
        o = glm::vec3(static_cast<float>(cell(rng)), static_cast<float>(cell(rng)), static_cast<float>(cell(rng)));
        d = glm::vec3(unit(rng) < 0 ? -1.0f : 1.0f, unit(rng) < 0 ? -1.0f : 1.0f, unit(rng) < 0 ? -1.0f : 1.0f);
        o -= d * 4.0f;
        break;
      }
      case 4:  // starts inside the grid
        o = glm::vec3(in(rng), in(rng), in(rng));
        d = glm::vec3(unit(rng), unit(rng), unit(rng));
        break;
      default:  // likely misses
        d = glm::vec3(unit(rng), unit(rng), unit(rng));
        break;
    }
    rays.push_back(make_ray(o, d));
  }
  return rays;
}

TEST(Raycaster, MatchesDenseDdaOnRandomScenes) {
  std::mt19937 rng(2024);
  int compared = 0, hits = 0;
  for (int depth = 2; depth <= 7; ++depth) {
    std::vector<std::unique_ptr<Generator>> gens;
    gens.push_back(std::make_unique<test::BoxesGenerator>(depth * 7, depth, 8, 3));
    gens.push_back(std::make_unique<test::NoiseGenerator>(depth, 0.08f, 2));
    gens.push_back(std::make_unique<test::BlobGenerator>(depth * 3, depth));
    for (auto& gen : gens) {
      Dda dda(*gen, depth);
      std::vector<TraceRay> rays = awkward_rays(rng, depth, 1500);
      for (Branching br : k_branchings) {
        auto svo = build(*gen, {.depth = depth, .branching = br, .threads = 1});
        ASSERT_TRUE(svo.ok());
        for (const TraceRay& ray : rays) {
          DdaHit expected = dda.trace(ray);
          TraceHit got = trace(*svo, ray);
          ASSERT_EQ(got.hit, expected.hit) << "depth " << depth << " o " << ray.origin.x << "," << ray.origin.y << ","
                                           << ray.origin.z << " d " << ray.dir.x << "," << ray.dir.y << "," << ray.dir.z;
          ++compared;
          if (!got.hit) continue;
          ++hits;
          ASSERT_EQ(got.t, expected.t);
          // The DDA's voxel lies inside the reported node, and is where the ray entered it.
          int log2 = (svo->levels() - got.level) * svo->bits();
          glm::ivec3 origin = got.cell & glm::ivec3(~((1 << log2) - 1));
          ASSERT_TRUE(glm::all(glm::greaterThanEqual(expected.cell, origin)) &&
                      glm::all(glm::lessThan(expected.cell, origin + (1 << log2))));
          ASSERT_EQ(got.cell, expected.cell);
          ASSERT_EQ(got.payload, svo->payload_at(expected.cell));
        }
      }
    }
  }
  EXPECT_GT(hits, compared / 5);
  std::printf("%d rays compared with the DDA, %d hits\n", compared, hits);
}

// A closed solid of radius r voxels at an unaligned spot of a deep grid,
// with exact integer classify().
class SmallBall : public Generator {
 public:
  SmallBall(glm::dvec3 centre, double radius) : c_(centre), r_(radius) {}
  Payload sample(glm::ivec3 v, int) const override {
    glm::dvec3 d = glm::dvec3(v) + 0.5 - c_;
    return glm::dot(d, d) <= r_ * r_ ? make_payload({0.8f, 0.7f, 0.6f}, glm::vec3(d)) : k_empty;
  }
  Classification classify(VoxelBox box, int) const override {
    glm::dvec3 lo = glm::dvec3(box.origin) + 0.5, hi = lo + std::ldexp(1.0, box.log2_size) - 1.0;
    glm::dvec3 nearest = glm::clamp(c_, lo, hi) - c_;
    if (glm::dot(nearest, nearest) > r_ * r_) return {Coverage::empty, k_empty};
    return {};
  }

 private:
  glm::dvec3 c_;
  double r_;
};

TEST(Raycaster, ClosedSolidsNeverLeakAtAnyDepth) {
  std::mt19937 rng(16);
  for (int depth = 10; depth <= 16; ++depth) {
    double n = std::ldexp(1.0, depth);
    glm::dvec3 centre(n * 0.5123 + 0.37, n * 0.3217 + 0.81, n * 0.6789 + 0.13);
    double radius = 12.3 + depth;
    SmallBall ball(centre, radius);
    for (Branching br : {Branching::b8, Branching::b64}) {
      auto svo = build(ball, {.depth = depth, .branching = br});
      ASSERT_TRUE(svo.ok());
      std::uniform_real_distribution<double> unit(-1.0, 1.0), dist(radius * 2.0, n * 0.45);
      for (int i = 0; i < 400; ++i) {
        glm::dvec3 dir = glm::normalize(glm::dvec3(unit(rng), unit(rng), unit(rng)));
        glm::dvec3 target = centre + glm::dvec3(unit(rng), unit(rng), unit(rng)) * (radius * 0.5);
        glm::dvec3 origin = target - dir * dist(rng);
        TraceHit h = trace(*svo, make_ray(glm::vec3(origin), glm::vec3(target - origin)));
        ASSERT_TRUE(h.hit) << "depth " << depth << " ray " << i << " leaked";
        ASSERT_LT(h.t, 1.0f) << "hit beyond the target point inside the ball";
        ASSERT_NE(svo->payload_at(h.cell), k_empty);
      }
    }
  }
}

TEST(Raycaster, BranchingsGiveIdenticalHits) {
  auto scene = procgen::make_scene("csg");
  ASSERT_TRUE(scene.ok());
  std::vector<CpuFrame> frames;
  for (Branching br : k_branchings) {
    auto svo = build(**scene, {.depth = 6, .branching = br});
    ASSERT_TRUE(svo.ok());
    auto frame = render_cpu(*svo, look_at({1.4f, 1.1f, 1.6f}, {0.5f, 0.4f, 0.5f}), {.lod_bias = 0.0f}, {.width = 96, .height = 96});
    ASSERT_TRUE(frame.ok());
    frames.push_back(std::move(*frame));
  }
  int hits = 0;
  for (std::size_t i = 0; i < frames[0].hits.size(); ++i) {
    for (std::size_t f = 1; f < frames.size(); ++f) {
      const PixelHit &a = frames[0].hits[i], &b = frames[f].hits[i];
      ASSERT_EQ(a.hit, b.hit) << "pixel " << i;
      if (!a.hit) continue;
      ASSERT_EQ(a.t, b.t);
      ASSERT_EQ(a.payload, b.payload);
    }
    hits += frames[0].hits[i].hit;
  }
  EXPECT_GT(hits, 1000);
}

// A 64- or 512-wide node leaves empty space in octree-sized steps (its
// child mask read as octree levels) and descends several octree levels per
// step, so at a depth all three branchings divide (6), with LOD off, no ray
// takes more steps than it does through the octree: a deterministic count,
// per pixel, against the b8 traversal.
TEST(Raycaster, WideNodesNeverStepMoreThanTheOctree) {
  for (const char* name : {"csg", "terrain", "menger", "mandelbulb"}) {
    auto scene = procgen::make_scene(name);
    ASSERT_TRUE(scene.ok()) << name;
    std::vector<CpuFrame> frames;
    for (Branching br : k_branchings) {
      auto svo = build(**scene, {.depth = 6, .branching = br});
      ASSERT_TRUE(svo.ok());
      auto frame = render_cpu(*svo, look_at({1.5f, 1.2f, -0.4f}, {0.5f, 0.35f, 0.5f}),
                              {.lod_bias = 0.0f, .shadows = false, .beam = false}, {.width = 96, .height = 96});
      ASSERT_TRUE(frame.ok());
      frames.push_back(std::move(*frame));
    }
    std::uint64_t total[3] = {0, 0, 0};
    for (std::size_t i = 0; i < frames[0].hits.size(); ++i) {
      for (std::size_t f = 0; f < 3; ++f) total[f] += static_cast<std::uint64_t>(frames[f].hits[i].iterations);
      for (std::size_t f = 1; f < 3; ++f) {
        ASSERT_LE(frames[f].hits[i].iterations, frames[0].hits[i].iterations)
            << name << " b" << (f == 1 ? 64 : 512) << ", pixel " << i;
      }
    }
    std::printf("[ WIDE     ] %-8s iterations b8 %llu, b64 %llu, b512 %llu\n", name,
                static_cast<unsigned long long>(total[0]), static_cast<unsigned long long>(total[1]),
                static_cast<unsigned long long>(total[2]));
    EXPECT_LT(total[1], total[0]) << name;
    EXPECT_LT(total[2], total[1]) << name;
  }
}

TEST(Raycaster, ThreadCountDoesNotChangeAPixel) {
  auto scene = procgen::make_scene("terrain");
  ASSERT_TRUE(scene.ok());
  auto svo = build(**scene, {.depth = 7});
  ASSERT_TRUE(svo.ok());
  RenderSettings settings{.shadows = true};
  auto one = render_cpu(*svo, Camera{}, settings, {.width = 128, .height = 72, .threads = 1});
  auto many = render_cpu(*svo, Camera{}, settings, {.width = 128, .height = 72, .threads = 7});
  ASSERT_TRUE(one.ok() && many.ok());
  for (std::size_t i = 0; i < one->color.size(); ++i) {
    ASSERT_EQ(one->color[i], many->color[i]) << "pixel " << i;
    ASSERT_EQ(one->hits[i].iterations, many->hits[i].iterations);
  }
  EXPECT_EQ(one->stats.total_iterations, many->stats.total_iterations);
  EXPECT_EQ(one->stats.rays_cast, many->stats.rays_cast);
  for (int threads : {-1, 1025, 1000000}) {
    auto bad = render_cpu(*svo, Camera{}, settings, {.width = 8, .height = 8, .threads = threads});
    ASSERT_FALSE(bad.ok()) << threads;
    EXPECT_NE(bad.error().message.find("threads must be 0..1024"), std::string::npos) << bad.error().message;
  }
  // A NaN or zero orientation is named as such (it was reported as "the
  // camera in the volume's grid is not finite").
  for (glm::quat q : {glm::quat(std::nanf(""), 0.0f, 0.0f, 0.0f), glm::quat(0.0f, 0.0f, 0.0f, 0.0f)}) {
    Camera c;
    c.orientation = q;
    auto bad = render_cpu(*svo, c, settings, {.width = 8, .height = 8, .threads = 1});
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("camera orientation"), std::string::npos) << bad.error().message;
  }
}

TEST(Raycaster, LodCutsIterationsAndStaysClose) {
  auto scene = procgen::make_scene("csg");
  ASSERT_TRUE(scene.ok());
  auto svo = build(**scene, {.depth = 9});
  ASSERT_TRUE(svo.ok());
  Camera cam = look_at({1.6f, 1.2f, 1.9f}, {0.5f, 0.35f, 0.5f});
  auto full = render_cpu(*svo, cam, {.lod_bias = 0.0f}, {.width = 128, .height = 128});
  auto lod = render_cpu(*svo, cam, {.lod_bias = 1.0f}, {.width = 128, .height = 128});
  ASSERT_TRUE(full.ok() && lod.ok());
  EXPECT_LT(lod->stats.mean_iterations, full->stats.mean_iterations * 0.9);
  double err = 0.0;
  for (std::size_t i = 0; i < full->color.size(); ++i) {
    glm::vec3 d = glm::clamp(full->color[i], 0.0f, 1.0f) - glm::clamp(lod->color[i], 0.0f, 1.0f);
    err += glm::dot(d, d) / 3.0;
  }
  double psnr = 10.0 * std::log10(1.0 / std::max(err / static_cast<double>(full->color.size()), 1e-12));
  std::printf("LOD bias 1: mean iterations %.2f -> %.2f, PSNR %.1f dB\n", full->stats.mean_iterations,
              lod->stats.mean_iterations, psnr);
  // Nodes up to a pixel wide are shaded with their averages: edges thicken a
  // little, the picture stays the same (measured 24.4 dB at 128x128).
  EXPECT_GT(psnr, 22.0);
}

TEST(Raycaster, IterationBoundEndsEveryRay) {
  test::NoiseGenerator gen(4, 0.01f, 1);
  auto svo = build(gen, {.depth = 7});
  ASSERT_TRUE(svo.ok());
  TraceRay ray = make_ray({-1.0f, 3.3f, 4.1f}, {1.0f, 0.37f, 0.51f});
  ray.max_iterations = 5;
  TraceHit h = trace(*svo, ray);
  EXPECT_LE(h.iterations, 5);
  // A garbage node buffer: reads stay in range and the bound ends the ray.
  std::vector<std::uint32_t> junk(64, 0x00000001u);
  shader::NodeBuf buf{junk.data(), 64};
  shader::SvoInfo info{0x12345u, 0u, 0u, 16, 1, 16};
  ray = make_ray({-5.0f, 100.0f, 200.0f}, {1.0f, 0.01f, 0.02f});
  ray.max_iterations = 1000;
  h = shader::svo_trace(buf, info, ray);
  EXPECT_LE(h.iterations, 1000);
}

TEST(Raycaster, RaysStartingInsideASolidHitAtOnce) {
  test::BoxesGenerator gen(1, 1, 0, 1);
  gen.boxes.push_back({{10, 10, 10}, {40, 40, 40}, 7});
  auto svo = build(gen, {.depth = 6});
  ASSERT_TRUE(svo.ok());
  TraceHit h = trace(*svo, make_ray({20.5f, 20.5f, 20.5f}, {0.3f, -1.0f, 0.2f}));
  EXPECT_TRUE(h.hit);
  EXPECT_EQ(h.t, 0.0f);
  EXPECT_EQ(h.face, -1);
  EXPECT_LE(h.iterations, svo->levels() + 1);
}

// The shading is finite where its half vector degenerates: looking straight
// at the sun (l = -v, no half vector) and straight away from it (l = v,
// where dot(v, h) may round above 1 and pow() of a negative base is NaN).
TEST(Raycaster, ShadingIsFiniteFacingTheSunAndAwayFromIt) {
  shader::FrameParams f{};
  f.sun_color = {2.6f, 2.45f, 2.2f, 1.0f};
  f.ambient = {0.32f, 0.36f, 0.42f, 0.0f};
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    glm::vec3 v = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.0f, 0.0f, 1e-3f));
    glm::vec3 n = glm::normalize(v + 0.3f * glm::vec3(u(rng), u(rng), u(rng)));
    for (float side : {-1.0f, 1.0f}) {
      glm::vec3 l = side * v;
      f.sun_dir = {l.x, l.y, l.z, 0.05f + 0.95f * (static_cast<float>(i % 20) / 19.0f)};
      glm::vec3 c = shader::shade_cook_torrance(glm::vec3(0.8f, 0.5f, 0.3f), n, v, f, 1.0f);
      ASSERT_TRUE(std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z))
          << "sun " << (side < 0.0f ? "ahead" : "behind") << ", view " << v.x << "," << v.y << "," << v.z;
    }
  }
}

// The traversal's inline bit count (bit_count.hpp) against the standard
// library's, on every single-bit and all-but-one-bit word and random words.
TEST(Raycaster, BitCountIsThePopulationCount) {
  std::mt19937 rng(7);
  std::vector<std::uint32_t> words{0u, 0xFFFFFFFFu, 0x55555555u, 0xAAAAAAAAu};
  for (int b = 0; b < 32; ++b) words.insert(words.end(), {1u << b, ~(1u << b), (1u << b) - 1u});
  for (int i = 0; i < 100000; ++i) words.push_back(static_cast<std::uint32_t>(rng()));
  for (std::uint32_t w : words) ASSERT_EQ(shader::bitCount(w), std::popcount(w)) << std::hex << w;
}

// Frame sizes have one stated limit for every renderer, checked before any
// buffer is allocated: a 16384x16384 CPU frame ran for minutes and was
// killed at 14.5 GB.
TEST(RaycasterCpu, FramesPastTheStatedLimitsAreRefusedUpFront) {
  EXPECT_TRUE(check_frame_size(8192, 8192).ok());
  EXPECT_TRUE(check_frame_size(16384, 4096).ok());
  EXPECT_TRUE(check_frame_size(1, 1).ok());
  auto message = [](int w, int h) {
    Status s = check_frame_size(w, h);
    return s.ok() ? std::string("accepted") : s.error().message;
  };
  EXPECT_EQ(message(16384, 16384), "image size 16384x16384 has 268435456 pixels, over the limit of 67108864 (8192x8192)");
  EXPECT_EQ(message(8193, 8192), "image size 8193x8192 has 67117056 pixels, over the limit of 67108864 (8192x8192)");
  EXPECT_EQ(message(16385, 1), "image size 16385x1 is outside 1..16384");
  EXPECT_EQ(message(0, 10), "image size 0x10 is outside 1..16384");
  test::BlobGenerator gen(1, 3);
  auto svo = build(gen, {.depth = 3});
  ASSERT_TRUE(svo.ok());
  Camera camera = look_at(glm::vec3(2.0f), glm::vec3(0.5f));
  auto frame = render_cpu(*svo, camera, {}, {.width = 16384, .height = 16384});
  ASSERT_FALSE(frame.ok());
  EXPECT_EQ(frame.error().message, message(16384, 16384));
}

}  // namespace
}  // namespace octaray
