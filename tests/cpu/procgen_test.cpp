// procgen: scene parameters, determinism, the exact sphere, hidden voxels,
// the Sdf API, and the conservativeness of every scene's classify().
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>
#include <glm/geometric.hpp>

#include "octaray/builder.hpp"
#include "octaray/payload.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/procgen/sdf.hpp"

namespace octaray::procgen {
namespace {

std::unique_ptr<Generator> make(std::string_view name, const Params& params = {}) {
  auto made = make_scene(name, params);
  EXPECT_TRUE(made) << name << ": " << (made ? "" : made.error().message);
  return made ? std::move(*made) : nullptr;
}

// Every voxel of one grid, sampled at most once (classify checks overlap).
class SampleCache {
 public:
  SampleCache(const Generator& gen, int depth)
      : gen_(gen),
        depth_(depth),
        n_(1 << depth),
        cache_(static_cast<std::size_t>(n_) * n_ * n_, k_unset) {}

  int size() const { return n_; }
  bool inside(glm::ivec3 v) const {
    return glm::all(glm::greaterThanEqual(v, glm::ivec3(0))) &&
           glm::all(glm::lessThan(v, glm::ivec3(n_)));
  }
  Payload at(glm::ivec3 v) {
    std::uint64_t& slot = cache_[(static_cast<std::size_t>(v.z) * n_ + v.y) * n_ + v.x];
    if (slot == k_unset) slot = gen_.sample(v, depth_);
    return static_cast<Payload>(slot);
  }

 private:
  static constexpr std::uint64_t k_unset = ~std::uint64_t{0};
  const Generator& gen_;
  int depth_;
  int n_;
  std::vector<std::uint64_t> cache_;
};

template <class Fn>
void for_each_voxel(glm::ivec3 lo, glm::ivec3 hi, Fn&& fn) {  // hi exclusive
  for (int z = lo.z; z < hi.z; ++z)
    for (int y = lo.y; y < hi.y; ++y)
      for (int x = lo.x; x < hi.x; ++x) fn(glm::ivec3(x, y, z));
}

struct ClassifyCounts {
  int boxes = 0;
  int empty = 0;
  int uniform = 0;
  double decided() const { return boxes == 0 ? 0.0 : double(empty + uniform) / boxes; }
};

// Random boxes of edge 2^1..2^5 (fewer big ones, as each is checked voxel
// by voxel), half aligned the way the builder asks, half anywhere, some
// hanging over the border or wholly outside. Every empty or uniform answer
// must hold for every voxel of the box inside the grid.
ClassifyCounts check_classify(const Generator& gen, int depth, std::uint32_t seed) {
  constexpr int k_boxes_per_log2[] = {0, 500, 350, 180, 50, 12};
  SampleCache cache(gen, depth);
  const int n = cache.size();
  std::mt19937 rng(seed);
  ClassifyCounts counts;
  for (int log2 = 1; log2 <= 5; ++log2) {
    const int s = 1 << log2;
    for (int i = 0; i < k_boxes_per_log2[log2]; ++i) {
      glm::ivec3 origin;
      const bool aligned = rng() % 2 == 0;
      for (int a = 0; a < 3; ++a) {
        origin[a] = aligned ? s * static_cast<int>(rng() % (n / s + 1))
                            : static_cast<int>(rng() % (n + s)) - s + 1;
      }
      const Classification c = gen.classify({origin, log2}, depth);
      ++counts.boxes;
      if (c.coverage == Coverage::mixed) continue;
      const bool uniform = c.coverage == Coverage::uniform;
      (uniform ? counts.uniform : counts.empty)++;
      if (uniform) {
        EXPECT_NE(c.payload, k_empty);
        EXPECT_TRUE(cache.inside(origin) && cache.inside(origin + s - 1))
            << "uniform over the border";
      }
      const Payload expected = uniform ? c.payload : k_empty;
      const glm::ivec3 lo = glm::clamp(origin, 0, n), hi = glm::clamp(origin + s, 0, n);
      int wrong = 0;
      for_each_voxel(lo, hi, [&](glm::ivec3 v) { wrong += cache.at(v) != expected; });
      if (wrong > 0) {
        ADD_FAILURE() << (uniform ? "uniform" : "empty") << " box at " << origin.x << ","
                      << origin.y << "," << origin.z << " size " << s << " depth " << depth << ": "
                      << wrong << " voxels differ";
        return counts;
      }
    }
  }
  return counts;
}

struct SceneCase {
  const char* scene;
  Params params;
  int depth;
  bool expect_uniform;  // interiors big enough for uniform boxes at this depth
};

std::vector<SceneCase> scene_cases() {
  return {
      {"sphere", {}, 7, true},
      {"sphere", {{"radius", glm::vec3(0.6f)}, {"center_y", glm::vec3(0.3f)}}, 6, true},
      {"menger", {{"iterations", glm::vec3(2.0f)}}, 7, true},
      {"menger", {{"iterations", glm::vec3(3.0f)}, {"size", glm::vec3(1.0f)}}, 6, false},
      {"terrain", {}, 6, true},
      {"terrain",
       {{"seed", glm::vec3(7.0f)}, {"ridged", glm::vec3(1.0f)}, {"caves", glm::vec3(1.0f)}},
       7,
       true},
      {"terrain",
       {{"seed", glm::vec3(123.0f)}, {"octaves", glm::vec3(12.0f)}, {"height", glm::vec3(0.5f)}},
       6,
       true},
      {"mandelbulb", {{"iterations", glm::vec3(6.0f)}}, 5, false},
      {"mandelbulb", {{"power", glm::vec3(3.0f)}, {"iterations", glm::vec3(5.0f)}}, 5, false},
      {"csg", {}, 7, true},
      {"csg", {{"blend", glm::vec3(0.0f)}, {"hole", glm::vec3(0.21f)}}, 6, true},
  };
}

TEST(ProcgenClassify, IsConservativeForEveryScene) {
  std::uint32_t seed = 1;
  for (const SceneCase& sc : scene_cases()) {
    SCOPED_TRACE(std::string(sc.scene) + " depth " + std::to_string(sc.depth));
    const auto gen = make(sc.scene, sc.params);
    ASSERT_TRUE(gen);
    const ClassifyCounts counts = check_classify(*gen, sc.depth, seed++);
    EXPECT_GT(counts.empty, 0);
    if (sc.expect_uniform) {
      EXPECT_GT(counts.uniform, 0);
    }
    // Not trivially mixed: random boxes are decided often enough to matter.
    EXPECT_GT(counts.decided(), 0.15)
        << counts.empty << " empty, " << counts.uniform << " uniform of " << counts.boxes;
  }
}

TEST(ProcgenClassify, SphereFarOutsideIsEmptyAndCentreIsUniform) {
  const auto gen = make("sphere");
  ASSERT_TRUE(gen);
  EXPECT_EQ(gen->classify({{0, 0, 0}, 4}, 7).coverage, Coverage::empty);
  EXPECT_EQ(gen->classify({{128, 0, 0}, 5}, 7).coverage, Coverage::empty);  // outside the grid
  EXPECT_EQ(gen->classify({{-32, 0, 0}, 5}, 7).coverage, Coverage::empty);
  const Classification centre = gen->classify({{48, 48, 48}, 5}, 7);
  EXPECT_EQ(centre.coverage, Coverage::uniform);
  EXPECT_FALSE(payload_has_normal(centre.payload));
  EXPECT_EQ(centre.payload, gen->sample({64, 64, 64}, 7));
  EXPECT_EQ(gen->classify({{0, 0, 0}, 7}, 7).coverage, Coverage::mixed);
}

TEST(ProcgenSphere, MatchesTheExactDefinitionAtDepth6) {
  const auto gen = make("sphere");
  ASSERT_TRUE(gen);
  // |(v + 0.5) / 64 - 0.5| <= 0.375  <=>  sum (2v + 1 - 64)^2 <= 48^2, in integers.
  int solid = 0;
  for_each_voxel(glm::ivec3(0), glm::ivec3(64), [&](glm::ivec3 v) {
    const glm::ivec3 d = 2 * v + 1 - 64;
    const bool inside = d.x * d.x + d.y * d.y + d.z * d.z <= 48 * 48;
    const Payload p = gen->sample(v, 6);
    ASSERT_EQ(p != k_empty, inside) << v.x << "," << v.y << "," << v.z;
    solid += inside;
    if (inside && payload_has_normal(p)) {
      const glm::vec3 radial = glm::normalize(glm::vec3(d));
      EXPECT_GT(glm::dot(payload_normal(p), radial), 0.99f);
    }
  });
  EXPECT_GT(solid, 50000);
}

// Hidden <=> every face neighbour is solid, with the outside counted as
// open (a solid cut by the border shows its cut face).
TEST(ProcgenHidden, InteriorPayloadsExactlyWhereNoFaceIsOpen) {
  for (const SceneCase& sc : scene_cases()) {
    SCOPED_TRACE(sc.scene);
    const auto gen = make(sc.scene, sc.params);
    ASSERT_TRUE(gen);
    SampleCache cache(*gen, 5);
    int hidden = 0, mismatches = 0;
    for_each_voxel(glm::ivec3(0), glm::ivec3(32), [&](glm::ivec3 v) {
      const Payload p = cache.at(v);
      if (p == k_empty) return;
      bool open = false;
      for (int a = 0; a < 3; ++a) {
        for (int sign : {-1, 1}) {
          glm::ivec3 w = v;
          w[a] += sign;
          open = open || !cache.inside(w) || cache.at(w) == k_empty;
        }
      }
      hidden += !open;
      mismatches += payload_has_normal(p) != open;
    });
    EXPECT_EQ(mismatches, 0);
    if (sc.expect_uniform) {
      EXPECT_GT(hidden, 0);
    }
  }
}

TEST(ProcgenDeterminism, SameParamsGiveSamePayloads) {
  for (const SceneCase& sc : scene_cases()) {
    SCOPED_TRACE(sc.scene);
    const auto a = make(sc.scene, sc.params), b = make(sc.scene, sc.params);
    ASSERT_TRUE(a && b);
    int solid = 0;
    for_each_voxel(glm::ivec3(0), glm::ivec3(32), [&](glm::ivec3 v) {
      const Payload p = a->sample(v, 5);
      ASSERT_EQ(p, b->sample(v, 5));
      solid += p != k_empty;
    });
    EXPECT_GT(solid, 0);
  }
}

int count_differences(const Generator& a, const Generator& b, int depth) {
  int differ = 0;
  const int n = 1 << depth;
  for_each_voxel(glm::ivec3(0), glm::ivec3(n),
                 [&](glm::ivec3 v) { differ += a.sample(v, depth) != b.sample(v, depth); });
  return differ;
}

TEST(ProcgenDeterminism, SeedAndShapeParamsChangeTheTerrain) {
  const auto one = make("terrain", {{"seed", glm::vec3(1.0f)}});
  const auto two = make("terrain", {{"seed", glm::vec3(2.0f)}});
  const auto ridged = make("terrain", {{"seed", glm::vec3(1.0f)}, {"ridged", glm::vec3(1.0f)}});
  ASSERT_TRUE(one && two && ridged);
  EXPECT_GT(count_differences(*one, *two, 5), 1000);
  EXPECT_GT(count_differences(*one, *ridged, 5), 1000);
}

TEST(ProcgenDeterminism, ConcurrentSamplingMatchesSerial) {
  const auto gen = make("terrain");
  ASSERT_TRUE(gen);
  constexpr int k_depth = 6, k_n = 1 << k_depth, k_threads = 4;
  auto slice = [&](int z, std::vector<Payload>& out) {
    for (int y = 0; y < k_n; ++y)
      for (int x = 0; x < k_n; ++x) out.push_back(gen->sample({x, y, z}, k_depth));
  };
  std::vector<std::vector<Payload>> serial(k_threads), parallel(k_threads);
  for (int t = 0; t < k_threads; ++t) slice(t * 9, serial[t]);
  std::vector<std::thread> threads;
  for (int t = 0; t < k_threads; ++t) threads.emplace_back([&, t] { slice(t * 9, parallel[t]); });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(serial, parallel);
}

// Generators keep recent field samples per thread. A voxel's payload must
// not depend on what was sampled before it on the same thread: other
// generators (another scene, or the same scene with other parameters),
// other depths, voxels whose low coordinate bits are the same. The
// reference samples each voxel on a thread of its own, which has kept
// nothing.
TEST(ProcgenDeterminism, PayloadsDoNotDependOnWhatWasSampledBefore) {
  std::vector<SceneCase> cases = scene_cases();
  std::vector<std::unique_ptr<Generator>> gens;
  for (const SceneCase& sc : cases) gens.push_back(make(sc.scene, sc.params));
  ASSERT_TRUE(std::all_of(gens.begin(), gens.end(), [](const auto& g) { return g != nullptr; }));
  struct Probe {
    std::size_t gen;
    glm::ivec3 voxel;
    int depth;
  };
  std::mt19937 rng(11);
  std::vector<Probe> probes;
  for (int i = 0; i < 1500; ++i) {
    Probe p{rng() % gens.size(), {}, cases[0].depth};
    p.depth = std::max(cases[p.gen].depth - static_cast<int>(rng() % 2), 3);
    const int n = 1 << p.depth;
    // Near a voxel kept earlier, 32 voxels away, or anywhere.
    const glm::ivec3 step[] = {{32, 0, 0}, {0, 16, 0}, {0, 0, 16}, {1, 0, 0}, {0, 1, 0}};
    if (!probes.empty() && rng() % 2 == 0) {
      const Probe& before = probes[rng() % probes.size()];
      p.voxel = glm::clamp(before.voxel + step[rng() % 5], glm::ivec3(0), glm::ivec3(n - 1));
    } else {
      for (int a = 0; a < 3; ++a) p.voxel[a] = static_cast<int>(rng() % static_cast<unsigned>(n));
    }
    probes.push_back(p);
  }
  std::vector<Payload> fresh(probes.size());
  for (std::size_t i = 0; i < probes.size(); i += 64) {  // a thread per voxel, 64 at a time
    std::vector<std::thread> threads;
    for (std::size_t j = i; j < std::min(i + 64, probes.size()); ++j) {
      threads.emplace_back([&, j] { fresh[j] = gens[probes[j].gen]->sample(probes[j].voxel, probes[j].depth); });
    }
    for (std::thread& t : threads) t.join();
  }
  int solid = 0;
  for (int pass = 0; pass < 2; ++pass) {  // the second pass finds everything kept
    for (std::size_t i = 0; i < probes.size(); ++i) {
      const Probe& p = probes[i];
      ASSERT_EQ(gens[p.gen]->sample(p.voxel, p.depth), fresh[i])
          << cases[p.gen].scene << " voxel " << p.voxel.x << "," << p.voxel.y << "," << p.voxel.z
          << " depth " << p.depth << " pass " << pass;
      solid += pass == 0 && fresh[i] != k_empty;
    }
  }
  std::printf("%zu probes over %zu generators, %d solid\n", probes.size(), gens.size(), solid);
  EXPECT_GT(solid, 100);
}

TEST(ProcgenScenes, ListsTheBuiltInScenes) {
  std::set<std::string> names;
  for (const SceneDesc& s : scenes()) names.insert(s.name);
  EXPECT_EQ(names, (std::set<std::string>{"sphere", "menger", "terrain", "mandelbulb", "csg"}));
  ASSERT_NE(find_scene(default_scene()), nullptr);
  EXPECT_EQ(find_scene("nope"), nullptr);
}

TEST(ProcgenScenes, ParameterDescriptionsAreComplete) {
  for (const SceneDesc& scene : scenes()) {
    SCOPED_TRACE(scene.name);
    EXPECT_FALSE(scene.help.empty());
    EXPECT_FALSE(scene.params.empty());
    std::set<std::string> names;
    for (const ParamDesc& p : scene.params) {
      SCOPED_TRACE(p.name);
      EXPECT_FALSE(p.name.empty());
      EXPECT_FALSE(p.help.empty());
      EXPECT_TRUE(names.insert(p.name).second) << "duplicate name";
      EXPECT_LE(p.min, p.max);
      const int components = p.type == ParamType::color ? 3 : 1;
      for (int i = 0; i < components; ++i) {
        EXPECT_LE(p.min, p.default_value[i]);
        EXPECT_LE(p.default_value[i], p.max);
      }
      if (p.type == ParamType::integer || p.type == ParamType::boolean) {
        EXPECT_EQ(p.default_value.x, std::round(p.default_value.x));
        EXPECT_EQ(p.min, std::round(p.min));
        EXPECT_EQ(p.max, std::round(p.max));
      }
    }
    EXPECT_TRUE(check_params(scene, default_params(scene)));
    EXPECT_TRUE(make_scene(scene.name));
    EXPECT_TRUE(make_scene(scene.name, default_params(scene)));
  }
}

void expect_error(std::string_view scene, const Params& params,
                  std::initializer_list<std::string> words) {
  const auto made = make_scene(scene, params);
  ASSERT_FALSE(made) << scene;
  for (const std::string& w : words)
    EXPECT_NE(made.error().message.find(w), std::string::npos) << made.error().message;
}

TEST(ProcgenScenes, BadParametersGiveErrorsNamingSceneAndParameter) {
  constexpr float k_nan = std::numeric_limits<float>::quiet_NaN();
  constexpr float k_inf = std::numeric_limits<float>::infinity();
  expect_error("no_such_scene", {}, {"no_such_scene", "terrain"});
  expect_error("sphere", {{"radiu", glm::vec3(0.3f)}}, {"sphere", "radiu"});
  expect_error("sphere", {{"color", glm::vec3(0.5f, 1.5f, 0.5f)}}, {"sphere", "color", "range"});
  for (const SceneDesc& scene : scenes()) {
    for (const ParamDesc& p : scene.params) {
      expect_error(scene.name, {{p.name, glm::vec3(p.max + 1.0f)}}, {scene.name, p.name, "range"});
      expect_error(scene.name, {{p.name, glm::vec3(p.min - 1.0f)}}, {scene.name, p.name, "range"});
      expect_error(scene.name, {{p.name, glm::vec3(k_nan)}}, {scene.name, p.name, "finite"});
      expect_error(scene.name, {{p.name, glm::vec3(k_inf)}}, {scene.name, p.name, "finite"});
    }
  }
}

TEST(ProcgenScenes, FractalsHaveTheirKnownShape) {
  const auto menger = make("menger", {{"iterations", glm::vec3(1.0f)}, {"size", glm::vec3(1.0f)}});
  const auto cube = make("menger", {{"iterations", glm::vec3(0.0f)}, {"size", glm::vec3(1.0f)}});
  const auto bulb = make("mandelbulb");
  ASSERT_TRUE(menger && cube && bulb);
  EXPECT_EQ(menger->sample({32, 32, 32}, 6), k_empty);  // the removed middle
  EXPECT_EQ(menger->sample({32, 32, 1}, 6), k_empty);   // the face tunnel
  EXPECT_NE(menger->sample({1, 1, 1}, 6), k_empty);     // a corner cube
  EXPECT_NE(cube->sample({32, 32, 32}, 6), k_empty);
  EXPECT_NE(bulb->sample({32, 32, 32}, 6), k_empty);  // c = 0 never escapes
  EXPECT_EQ(bulb->sample({0, 0, 0}, 6), k_empty);
  EXPECT_EQ(bulb->classify({{0, 0, 0}, 3}, 6).coverage, Coverage::empty);
}

TEST(ProcgenSdf, PrimitivesAreExactDistances) {
  const glm::dvec3 o(0.5);
  EXPECT_DOUBLE_EQ(Sdf::sphere(glm::vec3(0.5f), 0.25f).distance({0.5, 0.5, 1.0}), 0.25);
  const Sdf box = Sdf::box(glm::vec3(0.5f), glm::vec3(0.25f));
  EXPECT_DOUBLE_EQ(box.distance({0.5, 0.5, 1.0}), 0.25);
  EXPECT_DOUBLE_EQ(box.distance(o), -0.25);
  EXPECT_NEAR(box.distance({1.0, 1.0, 0.5}), std::sqrt(2.0) * 0.25, 1e-12);
  EXPECT_NEAR(Sdf::plane({0.0f, 2.0f, 0.0f}, 0.5f).distance({0.3, 0.75, 0.1}), 0.5, 1e-7);
  EXPECT_NEAR(Sdf::torus(glm::vec3(0.5f), 0.25f, 0.05f).distance({0.75, 0.5, 0.5}), -0.05, 1e-7);
  EXPECT_NEAR(Sdf::capsule({0.2f, 0.5f, 0.5f}, {0.8f, 0.5f, 0.5f}, 0.1f).distance({0.5, 0.8, 0.5}),
              0.2, 1e-7);
}

TEST(ProcgenSdf, CombinatorsPickMaterialsAndStayLipschitz) {
  const Sdf a = Sdf::sphere({0.3f, 0.5f, 0.5f}, 0.2f, 0);
  const Sdf b = Sdf::sphere({0.7f, 0.5f, 0.5f}, 0.2f, 1);
  EXPECT_EQ(unite(a, b).material({0.2, 0.5, 0.5}), 0);
  EXPECT_EQ(unite(a, b).material({0.8, 0.5, 0.5}), 1);
  EXPECT_EQ(subtract(a, b).material({0.45, 0.5, 0.5}), 0);
  EXPECT_LT(smooth_unite(a, b, 0.1f).distance({0.5, 0.5, 0.5}),
            unite(a, b).distance({0.5, 0.5, 0.5}));
  const Sdf shape =
      smooth_subtract(smooth_unite(a, b, 0.1f), Sdf::box(glm::vec3(0.5f), glm::vec3(0.1f)), 0.05f);
  const Sdf blob = smooth_intersect(shape, Sdf::plane({0.3f, 1.0f, 0.0f}, 0.6f), 0.08f);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const glm::dvec3 p(u(rng), u(rng), u(rng)),
        q = p + 0.05 * (glm::dvec3(u(rng), u(rng), u(rng)) - 0.5);
    EXPECT_LE(std::abs(blob.distance(p) - blob.distance(q)), glm::distance(p, q) * (1.0 + 1e-9));
  }
}

// The many-shape union is the chain of pairwise unions, value and material,
// and the generator takes it the same; no shapes is empty everywhere.
TEST(ProcgenSdf, UnionOfManyIsTheChainOfPairs) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<Sdf> shapes;
  for (int i = 0; i < 300; ++i) {
    const glm::vec3 c(u(rng), u(rng), u(rng));
    const int material = i % 3;
    shapes.push_back(i % 2 ? Sdf::sphere(c, 0.02f + 0.05f * u(rng), material)
                           : subtract(Sdf::box(c, glm::vec3(0.04f), 0.01f, material), Sdf::sphere(c, 0.03f)));
  }
  Sdf chain = shapes[0];
  for (std::size_t i = 1; i < shapes.size(); ++i) chain = unite(chain, shapes[i]);
  const Sdf many = unite(shapes);
  for (int i = 0; i < 2000; ++i) {
    const glm::dvec3 p(u(rng), u(rng), u(rng));
    ASSERT_EQ(many.distance(p), chain.distance(p));
    ASSERT_EQ(many.material(p), chain.material(p));
  }
  EXPECT_EQ(unite(std::span<const Sdf>(shapes.data(), 1)).distance({0.3, 0.4, 0.5}), shapes[0].distance({0.3, 0.4, 0.5}));
  const Sdf none = unite(std::span<const Sdf>{});
  EXPECT_GT(none.distance(glm::dvec3(0.5)), 1e29);
  auto gen = make_sdf_generator(none, {SdfMaterial{}});
  ASSERT_TRUE(gen);
  auto svo = build(**gen, {.depth = 4});
  ASSERT_TRUE(svo);
  EXPECT_EQ(svo->root().payload, k_empty);
  EXPECT_TRUE(svo->words().empty());
}

TEST(ProcgenSdf, GeneratorChecksItsInput) {
  const Sdf ball = Sdf::sphere(glm::vec3(0.5f), 0.3f, 1);
  EXPECT_FALSE(make_sdf_generator(ball, {SdfMaterial{}}));  // material 1 of 1
  EXPECT_TRUE(make_sdf_generator(ball, {SdfMaterial{}, SdfMaterial{}}));
  EXPECT_FALSE(make_sdf_generator(Sdf::sphere(glm::vec3(0.5f), -0.1f), {SdfMaterial{}}));
  EXPECT_FALSE(make_sdf_generator(Sdf::plane(glm::vec3(0.0f), 0.5f), {SdfMaterial{}}));
  EXPECT_FALSE(make_sdf_generator(Sdf::sphere(glm::vec3(std::nanf("")), 0.1f), {SdfMaterial{}}));
  // Chains grow the operand stack only when nested on the right.
  Sdf left = Sdf::sphere(glm::vec3(0.5f), 0.01f), right = left;
  for (int i = 1; i <= 70; ++i) {
    left = unite(left, Sdf::sphere(glm::vec3(0.5f), 0.005f * static_cast<float>(i)));
    right = unite(Sdf::sphere(glm::vec3(0.5f), 0.005f * static_cast<float>(i)), right);
  }
  EXPECT_TRUE(make_sdf_generator(left, {SdfMaterial{}}));
  const auto too_deep = make_sdf_generator(right, {SdfMaterial{}});
  ASSERT_FALSE(too_deep);
  EXPECT_NE(too_deep.error().message.find("operands"), std::string::npos);
  EXPECT_DOUBLE_EQ(right.distance(glm::dvec3(0.5)), left.distance(glm::dvec3(0.5)));
}

}  // namespace
}  // namespace octaray::procgen
