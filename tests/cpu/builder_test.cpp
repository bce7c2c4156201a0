// Builder against brute force (DESIGN section 3): every voxel's looked-up
// payload equals sample(), the tree is canonical, and every way of building
// (branching, threads, DAG) describes the same grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>

#include "octaray/builder.hpp"
#include "octaray/svo_file.hpp"
#include "octaray/procgen/scenes.hpp"
#include "test_generators.hpp"

namespace octaray {
namespace {

constexpr Branching k_branchings[] = {Branching::b8, Branching::b64, Branching::b512};

Svo build_ok(const Generator& gen, BuildDesc desc, BuildStats* stats = nullptr) {
  auto svo = build(gen, desc, stats);
  EXPECT_TRUE(svo.ok()) << (svo.ok() ? "" : svo.error().message);
  return svo.ok() ? std::move(*svo) : Svo{};
}

void expect_matches_generator(const Svo& svo, const Generator& gen, int depth) {
  int n = 1 << depth;
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        glm::ivec3 v(x, y, z);
        ASSERT_EQ(svo.payload_at(v), gen.sample(v, depth)) << "voxel " << x << "," << y << "," << z;
      }
  EXPECT_EQ(svo.payload_at({-1, 0, 0}), k_empty);
  EXPECT_EQ(svo.payload_at({n, 0, 0}), k_empty);
}

// Walks every block: no W equal childless siblings (they would have merged),
// and every inner payload is the average of its children.
void expect_canonical(const Svo& svo) {
  int b = svo.bits();
  std::uint32_t width = 1u << (3 * b);
  std::vector<Node> todo;
  if (!svo.root().is_leaf()) todo.push_back(svo.root());
  while (!todo.empty()) {
    Node node = todo.back();
    todo.pop_back();
    std::vector<Payload> kids;
    bool all_equal_leaves = true;
    for (std::uint32_t s = 0; s < width; ++s) {
      Node c = svo.child(node, s);
      all_equal_leaves = all_equal_leaves && c.is_leaf() && c.payload == svo.child(node, 0).payload;
      if (c.payload == k_empty) continue;
      kids.push_back(c.payload);
      if (!c.is_leaf()) todo.push_back(c);
    }
    ASSERT_FALSE(all_equal_leaves) << "unmerged siblings under block " << node.child;
    ASSERT_FALSE(kids.empty());
    ASSERT_EQ(node.payload, average_payloads(kids.data(), static_cast<int>(kids.size())));
  }
}

std::vector<std::unique_ptr<Generator>> random_generators(std::uint32_t seed, int depth) {
  std::vector<std::unique_ptr<Generator>> gens;
  gens.push_back(std::make_unique<test::BoxesGenerator>(seed, depth, 6, 3));
  gens.push_back(std::make_unique<test::BoxesGenerator>(seed + 1, depth, 20, 1));
  gens.push_back(std::make_unique<test::NoiseGenerator>(seed, 0.3f, 2));
  gens.push_back(std::make_unique<test::NoiseGenerator>(seed, 0.97f, 1));
  gens.push_back(std::make_unique<test::BlobGenerator>(seed, depth));
  return gens;
}

TEST(Builder, MatchesBruteForceAndIsCanonical) {
  for (int depth = 1; depth <= 7; ++depth) {
    // Three seeds per depth; one at depth 7, where a check visits 2M voxels.
    for (std::uint32_t seed = 1; seed <= (depth < 7 ? 3u : 1u); ++seed) {
      for (auto& gen : random_generators(seed * 31 + depth, depth)) {
        for (Branching br : k_branchings) {
          SCOPED_TRACE("depth " + std::to_string(depth) + " seed " + std::to_string(seed) + " branching " +
                       std::to_string(static_cast<int>(br)));
          Svo svo = build_ok(*gen, {.depth = depth, .branching = br, .threads = 1});
          expect_matches_generator(svo, *gen, depth);
          expect_canonical(svo);
          EXPECT_TRUE(validate_svo(svo.header(), svo.words()).ok());
        }
      }
    }
  }
}

// surface_voxels() (tiles of 32^3 filled from the tree) against a
// voxel-by-voxel count of solid voxels with an empty or outside face
// neighbour: depths below, at and above one tile, every branching, DAGs.
TEST(Builder, SurfaceVoxelsIsTheVoxelByVoxelCount) {
  for (int depth : {1, 4, 5, 6}) {
    for (auto& gen : random_generators(3 + depth, depth)) {
      for (Branching br : k_branchings) {
        for (bool dag : {false, true}) {
          Svo svo = build_ok(*gen, {.depth = depth, .branching = br, .dag = dag});
          const int n = 1 << depth;
          std::vector<bool> solid(static_cast<std::size_t>(n) * n * n);
          auto at = [&](int x, int y, int z) {
            return x >= 0 && y >= 0 && z >= 0 && x < n && y < n && z < n && solid[(static_cast<std::size_t>(z) * n + y) * n + x];
          };
          for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
              for (int x = 0; x < n; ++x) solid[(static_cast<std::size_t>(z) * n + y) * n + x] = svo.payload_at({x, y, z}) != k_empty;
          std::uint64_t count = 0;
          for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
              for (int x = 0; x < n; ++x) {
                count += at(x, y, z) && !(at(x - 1, y, z) && at(x + 1, y, z) && at(x, y - 1, z) && at(x, y + 1, z) &&
                                          at(x, y, z - 1) && at(x, y, z + 1));
              }
          EXPECT_EQ(surface_voxels(svo), std::optional<std::uint64_t>(count)) << "depth " << depth << " branching " << static_cast<int>(br) << " dag " << dag;
        }
      }
    }
  }
  auto sphere = procgen::make_scene("sphere");
  ASSERT_TRUE(sphere.ok());
  EXPECT_GT(surface_voxels(build_ok(**sphere, {.depth = 7})).value_or(0), 0u);
  // A budget of tiles too small gives no count, not a wrong one.
  EXPECT_EQ(surface_voxels(build_ok(**sphere, {.depth = 7}), 2), std::nullopt);
}

// The compact format's size is its arithmetic (layout.h): counted through
// Svo::child only, a sphere at depth 7 takes at branching 8 one payload
// word per inner node and per leaf whose payload is not the interior one,
// one child word per inner node below the root and the root's own (no far
// words in a tree this small); at 64 and 512 also each block's header. Its
// bytes per surface voxel follow, and are what version 1 needed at most.
TEST(Builder, CompactBytesAreTheFormatsArithmetic) {
  auto sphere = procgen::make_scene("sphere");
  ASSERT_TRUE(sphere.ok());
  for (Branching br : k_branchings) {
    Svo svo = build_ok(**sphere, {.depth = 7, .branching = br});
    const std::uint32_t width = 1u << (3 * svo.bits());
    std::uint64_t inner = 0, stored_leaves = 0, hidden = 0, blocks = 0, nodes = 1;
    auto walk = [&](auto&& self, const Node& node) -> void {
      ++blocks;
      for (std::uint32_t s = 0; s < width; ++s) {
        const Node c = svo.child(node, s);
        if (c.payload == k_empty) continue;
        ++nodes;
        if (!c.is_leaf()) {
          ++inner;
          self(self, c);
        } else if (c.payload == svo.header().interior) {
          ++hidden;
        } else {
          ++stored_leaves;
        }
      }
    };
    ASSERT_FALSE(svo.root().is_leaf());
    walk(walk, svo.root());
    ASSERT_NE(svo.header().interior, k_empty);  // the scene names its interior payload
    EXPECT_GT(hidden, 0u);
    const std::uint64_t header = OCTARAY_BLOCK_HEADER_WORDS(svo.bits());
    const std::uint64_t words = inner + stored_leaves + inner + blocks * header + (br == Branching::b8 ? 1 : 0);
    EXPECT_EQ(svo.byte_size(), 4 * words) << static_cast<int>(br);
    EXPECT_EQ(svo.node_count(), nodes);
    const std::uint64_t v1_header = br == Branching::b512 ? 24 : br == Branching::b64 ? 2 : 1;
    const std::uint64_t v1_bytes = 4 * (blocks * v1_header + 2 * (nodes - 1));
    const double per_surface = static_cast<double>(svo.byte_size()) / static_cast<double>(surface_voxels(svo).value_or(0));
    std::printf("[ COMPACT  ] sphere d7 b%d: %llu bytes (version 1 %llu, %.2fx), %.2f bytes per surface voxel\n",
                static_cast<int>(br), static_cast<unsigned long long>(svo.byte_size()), static_cast<unsigned long long>(v1_bytes),
                static_cast<double>(v1_bytes) / static_cast<double>(svo.byte_size()), per_surface);
    EXPECT_LT(svo.byte_size() * 2, v1_bytes);
  }
}

// solid_voxels() (a sum over leaves for a tree, over shared blocks for a
// DAG) against a voxel-by-voxel count, at odd depths too (partial top levels).
TEST(Builder, SolidVoxelsIsTheVoxelByVoxelCount) {
  for (int depth : {1, 4, 5}) {
    for (auto& gen : random_generators(7 + depth, depth)) {
      for (Branching br : k_branchings) {
        for (bool dag : {false, true}) {
          Svo svo = build_ok(*gen, {.depth = depth, .branching = br, .dag = dag});
          const int n = 1 << depth;
          std::uint64_t count = 0;
          for (int z = 0; z < n; ++z)
            for (int y = 0; y < n; ++y)
              for (int x = 0; x < n; ++x) count += svo.payload_at({x, y, z}) != k_empty;
          EXPECT_EQ(svo.solid_voxels(), count) << "depth " << depth << " branching " << static_cast<int>(br) << " dag " << dag;
        }
      }
    }
  }
}

TEST(Builder, BranchingsAgreeOnEveryLevelCount) {
  test::BlobGenerator gen(5, 6);
  std::uint64_t solid = 0;
  for (Branching br : k_branchings) {
    Svo svo = build_ok(gen, {.depth = 6, .branching = br});
    if (br == Branching::b8) solid = svo.solid_voxels();
    EXPECT_EQ(svo.solid_voxels(), solid);
    EXPECT_EQ(svo.levels(), levels_for(6, br));
  }
  EXPECT_GT(solid, 0u);
}

TEST(Builder, ParallelIsByteIdenticalToSerial) {
  for (Branching br : k_branchings) {
    for (auto& gen : random_generators(99, 7)) {
      for (bool dag : {false, true}) {
        std::vector<std::uint8_t> serial = serialize_svo(build_ok(*gen, {.depth = 7, .branching = br, .dag = dag, .threads = 1}));
        for (int threads : {2, 3}) {
          Svo parallel = build_ok(*gen, {.depth = 7, .branching = br, .dag = dag, .threads = threads});
          EXPECT_EQ(serialize_svo(parallel), serial)
              << "threads " << threads << " dag " << dag << " branching " << static_cast<int>(br);
        }
      }
    }
  }
}

TEST(Builder, DagLookupsEqualTreeLookups) {
  auto scene = procgen::make_scene("menger");
  ASSERT_TRUE(scene.ok());
  for (Branching br : k_branchings) {
    BuildStats tree_stats, dag_stats;
    Svo tree = build_ok(**scene, {.depth = 6, .branching = br}, &tree_stats);
    Svo dag = build_ok(**scene, {.depth = 6, .branching = br, .dag = true}, &dag_stats);
    EXPECT_TRUE(validate_svo(dag.header(), dag.words()).ok());
    EXPECT_LT(dag.byte_size(), tree.byte_size());
    EXPECT_GT(dag_stats.shared_blocks, 0u);
    EXPECT_EQ(dag.solid_voxels(), tree.solid_voxels());
    int n = 1 << 6;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          for (int level : {-1, 1, 2}) ASSERT_EQ(dag.payload_at({x, y, z}, level), tree.payload_at({x, y, z}, level));
        }
  }
}

// The distinct subtrees of a tree, by brute force through Svo::child only:
// each inner node named by its children's payloads and names in slot order.
std::size_t distinct_subtrees(const Svo& tree) {
  std::map<std::vector<std::uint32_t>, std::uint32_t> names;
  const std::uint32_t width = 1u << (3 * tree.bits());
  auto name = [&](auto&& self, const Node& node) -> std::uint32_t {
    std::vector<std::uint32_t> key;
    for (std::uint32_t s = 0; s < width; ++s) {
      Node c = tree.child(node, s);
      key.push_back(c.payload);
      key.push_back(c.is_leaf() ? UINT32_MAX : self(self, c));
    }
    return names.emplace(std::move(key), static_cast<std::uint32_t>(names.size())).first->second;
  };
  if (!tree.root().is_leaf()) name(name, tree.root());
  return names.size();
}

// The stored blocks' words (with their masks at branching 8).
std::vector<std::vector<std::uint32_t>> block_words(const Svo& svo) {
  std::vector<std::vector<std::uint32_t>> blocks;
  for (StoredBlock& b : stored_blocks(svo)) blocks.push_back(std::move(b.words));
  return blocks;
}

// DAG mode shares every repeated block, whichever thread built it: no two
// stored blocks are equal, word for word (all blocks sorted, neighbours
// compared), and there are as many blocks as the tree has distinct subtrees.
TEST(Builder, DagStoresEveryBlockOnce) {
  auto scene = procgen::make_scene("menger");
  ASSERT_TRUE(scene.ok());
  for (Branching br : k_branchings) {
    std::size_t distinct = distinct_subtrees(build_ok(**scene, {.depth = 7, .branching = br, .threads = 1}));
    for (int threads : {1, 2}) {
      Svo dag = build_ok(**scene, {.depth = 7, .branching = br, .dag = true, .threads = threads});
      std::vector<std::vector<std::uint32_t>> blocks = block_words(dag);
      EXPECT_EQ(blocks.size(), distinct) << "branching " << static_cast<int>(br) << " threads " << threads;
      std::sort(blocks.begin(), blocks.end());
      EXPECT_EQ(std::adjacent_find(blocks.begin(), blocks.end()), blocks.end())
          << "branching " << static_cast<int>(br) << " threads " << threads;
      EXPECT_GT(blocks.size(), 1u);
    }
  }
}

// Hash-consing while building: a DAG build never holds the whole tree, so
// on a self-similar scene its peak stays far below the tree's size (the
// peak counts buffer capacities, so it is deterministic).
TEST(Builder, DagBuildPeakStaysBelowTheTree) {
  auto scene = procgen::make_scene("menger");
  ASSERT_TRUE(scene.ok());
  // Depth 9: at 8 the compact tree (14 MB) is only 6x its DAG, whose
  // peak holds the DAG about three times (a doubled buffer and its copy).
  BuildStats tree_stats;
  build_ok(**scene, {.depth = 9, .threads = 2}, &tree_stats);
  for (int threads : {1, 2}) {
    BuildStats dag_stats;
    build_ok(**scene, {.depth = 9, .dag = true, .threads = threads}, &dag_stats);
    EXPECT_LT(dag_stats.peak_builder_bytes, tree_stats.bytes / 4)
        << "threads " << threads << ": tree " << tree_stats.bytes << " bytes, DAG " << dag_stats.bytes;
  }
}

TEST(Builder, LookupStopsAtMaxLevelWithAverages) {
  test::NoiseGenerator gen(3, 0.5f, 3);
  Svo svo = build_ok(gen, {.depth = 4});
  EXPECT_EQ(svo.payload_at({0, 0, 0}, 0), svo.root().payload);
  // At level L-1 a voxel reads its parent's payload: the average of the
  // parent's 8 children.
  for (int i = 0; i < 16; ++i) {
    glm::ivec3 parent(i & 7, (i * 3) & 7, (i * 5) & 7);
    std::vector<Payload> kids;
    for (int c = 0; c < 8; ++c) {
      Payload p = gen.sample(parent * 2 + glm::ivec3(c & 1, (c >> 1) & 1, c >> 2), 4);
      if (p != k_empty) kids.push_back(p);
    }
    Payload expected = kids.empty() ? k_empty
                       : std::all_of(kids.begin(), kids.end(), [&](Payload p) { return p == kids[0]; }) && kids.size() == 8
                           ? kids[0]
                           : average_payloads(kids.data(), static_cast<int>(kids.size()));
    EXPECT_EQ(svo.payload_at(parent * 2, 3), expected);
  }
}

TEST(Builder, RegionSkippingSamplesOnlyNearTheSurface) {
  auto sphere = procgen::make_scene("sphere");
  ASSERT_TRUE(sphere.ok());
  BuildStats stats;
  Svo svo = build_ok(**sphere, {.depth = 10}, &stats);
  // Only cubes that classify() cannot decide are sampled: those within a few
  // voxels of the surface. Surface area of the r = 0.375 * 1024 sphere in
  // voxels, times 8 (a shell of a few voxels' thickness around it).
  double r = 0.375 * 1024.0;
  double area = 4.0 * 3.14159265358979 * r * r;
  EXPECT_LT(static_cast<double>(stats.sample_calls), 8.0 * area);
  EXPECT_LT(stats.sample_calls, 1ull << 30);
  EXPECT_GT(stats.classify_calls, 0u);
  std::printf("sphere depth 10: %llu sample() calls, %llu classify() calls, surface %.0f voxels\n",
              static_cast<unsigned long long>(stats.sample_calls),
              static_cast<unsigned long long>(stats.classify_calls), area);
}

// A 64- or 512-wide node's cube is classified as an octree before its
// children are built, so wide trees sample exactly the voxels the octree
// samples (before, a mixed 4^3 or 8^3 group was sampled voxel by voxel),
// and the trees still hold the same voxels.
TEST(Builder, WideNodesSampleExactlyTheVoxelsTheOctreeSamples) {
  struct Case {
    const char* name;
    int depth;
  };
  for (Case c : {Case{"sphere", 7}, Case{"terrain", 7}, Case{"csg", 7}, Case{"menger", 5}, Case{"mandelbulb", 5}}) {
    const char* name = c.name;
    auto gen = procgen::make_scene(name);
    ASSERT_TRUE(gen.ok());
    for (int threads : {1, 2}) {
      BuildStats b8, wide;
      Svo octree = build_ok(**gen, {.depth = c.depth, .branching = Branching::b8, .threads = threads}, &b8);
      for (Branching br : {Branching::b64, Branching::b512}) {
        Svo svo = build_ok(**gen, {.depth = c.depth, .branching = br, .threads = threads}, &wide);
        EXPECT_EQ(wide.sample_calls, b8.sample_calls) << name << " branching " << static_cast<int>(br);
        EXPECT_EQ(svo.solid_voxels(), octree.solid_voxels()) << name << " branching " << static_cast<int>(br);
        if (threads == 1) {
          std::printf("%s depth %d, b%d: %llu samples (b8 %llu), %llu classify calls (b8 %llu)\n", name,
                      c.depth, static_cast<int>(br), static_cast<unsigned long long>(wide.sample_calls),
                      static_cast<unsigned long long>(b8.sample_calls),
                      static_cast<unsigned long long>(wide.classify_calls),
                      static_cast<unsigned long long>(b8.classify_calls));
        }
      }
    }
  }
}

TEST(Builder, ProgressReachesOneAndCancelStops) {
  test::NoiseGenerator gen(1, 0.5f, 2);
  double last = 0.0;
  int calls = 0;
  bool monotonic = true;
  BuildDesc desc{.depth = 6, .threads = 2};
  desc.on_progress = [&](double f) {
    monotonic = monotonic && f >= last;
    last = f, ++calls;
  };
  build_ok(gen, desc);
  EXPECT_TRUE(monotonic);
  EXPECT_DOUBLE_EQ(last, 1.0);
  EXPECT_GT(calls, 1);
  // Uniform cubes above the parallel split count once, not once per pass.
  auto sphere = procgen::make_scene("sphere");
  ASSERT_TRUE(sphere.ok());
  for (bool dag : {false, true}) {  // a DAG build runs in task batches even on one thread
    for (int threads : {1, 2}) {
      last = 0.0, monotonic = true;
      BuildDesc big{.depth = 8, .dag = dag, .threads = threads};
      big.on_progress = desc.on_progress;
      build_ok(**sphere, big);
      EXPECT_TRUE(monotonic);
      EXPECT_DOUBLE_EQ(last, 1.0) << "threads " << threads << " dag " << dag;
    }
  }

  // Every branching and depth ends at exactly 1, partial top levels (64 at
  // odd depths, 512 at depths not a multiple of 3) and trees of fewer
  // levels than the progress unit included.
  for (Branching br : k_branchings) {
    for (int depth = 1; depth <= 7; ++depth) {
      for (bool dag : {false, true}) {
        last = 0.0, monotonic = true, calls = 0;
        BuildDesc small{.depth = depth, .branching = br, .dag = dag, .threads = 2};
        small.on_progress = desc.on_progress;
        build_ok(gen, small);
        EXPECT_TRUE(monotonic);
        EXPECT_DOUBLE_EQ(last, 1.0) << "branching " << static_cast<int>(br) << " depth " << depth << " dag " << dag;
      }
    }
  }

  for (bool dag : {false, true}) {
    std::atomic<bool> cancel = false;
    double after = 0.0;  // the most progress reported after the cancel
    BuildDesc cancelled{.depth = 7, .dag = dag, .threads = 1, .cancel = &cancel};
    cancelled.on_progress = [&](double f) {
      if (cancel) after = std::max(after, f);
      if (f > 0.2) cancel = true;
    };
    auto result = build(gen, cancelled);
    ASSERT_FALSE(result.ok()) << "dag " << dag;
    EXPECT_NE(result.error().message.find("cancel"), std::string::npos);
    EXPECT_LT(after, 0.5) << "dag " << dag << ": the build went on after the cancel";
  }
}

// A checkerboard (no uniform cube anywhere) that sets `cancel` at its
// `cancel_at`-th sample and counts them all.
struct CheckerGenerator final : Generator {
  mutable std::atomic<std::uint64_t> samples{0};
  std::atomic<bool>* cancel = nullptr;
  std::uint64_t cancel_at = 0;
  Payload sample(glm::ivec3 v, int) const override {
    if (++samples == cancel_at && cancel) cancel->store(true);
    return ((v.x ^ v.y ^ v.z) & 1) ? make_payload({0.5f, 0.5f, 0.5f}, {0.0f, 1.0f, 0.0f}) : k_empty;
  }
};

// A cancel or the memory limit stops a build within a node's children at
// every branching (the walk checks at each inner node): at depth 9 a
// 512-wide tree has only 3 levels, and its grid 134M voxels.
TEST(Builder, CancelAndMemoryLimitStopWideBuildsSoon) {
  for (Branching br : k_branchings) {
    for (int threads : {1, 2}) {
      std::atomic<bool> cancel = false;
      CheckerGenerator gen;
      gen.cancel = &cancel, gen.cancel_at = 1000;
      auto cancelled = build(gen, {.depth = 9, .branching = br, .threads = threads, .cancel = &cancel});
      ASSERT_FALSE(cancelled.ok());
      EXPECT_NE(cancelled.error().message.find("cancel"), std::string::npos) << cancelled.error().message;
      EXPECT_LT(gen.samples.load(), 1000u + 4096u * static_cast<unsigned>(threads))
          << "branching " << static_cast<int>(br) << ", " << threads << " threads: samples after the cancel";

      CheckerGenerator big;
      auto limited = build(big, {.depth = 9, .branching = br, .threads = threads, .max_bytes = 1u << 20});
      ASSERT_FALSE(limited.ok());
      EXPECT_NE(limited.error().message.find("limit"), std::string::npos) << limited.error().message;
      EXPECT_LT(big.samples.load(), 4u << 20) << "branching " << static_cast<int>(br) << ": samples past a 1 MiB limit";
    }
  }
}

// The builder's memory is bounded: past BuildDesc::max_bytes the build
// stops with an error naming the limit (serial, parallel, tree and DAG); a
// limit above the build's peak changes nothing.
TEST(Builder, MemoryLimitStopsTheBuildAndNamesIt) {
  auto sphere = procgen::make_scene("sphere");
  ASSERT_TRUE(sphere.ok());
  for (bool dag : {false, true}) {
    for (int threads : {1, 2}) {
      BuildStats stats;
      BuildDesc desc{.depth = 8, .dag = dag, .threads = threads};
      auto full = build(**sphere, desc, &stats);
      ASSERT_TRUE(full.ok());
      std::printf("[ MEMORY   ] dag %d, %d threads: peak %llu bytes\n", dag, threads,
                  static_cast<unsigned long long>(stats.peak_builder_bytes));
      desc.max_bytes = stats.peak_builder_bytes / 4;
      auto stopped = build(**sphere, desc);
      ASSERT_FALSE(stopped.ok()) << "dag " << dag << " threads " << threads;
      EXPECT_NE(stopped.error().message.find("memory passed its limit of"), std::string::npos) << stopped.error().message;
      char limit[64];
      std::snprintf(limit, sizeof limit, "limit of %.1f MiB", static_cast<double>(desc.max_bytes) / 1048576.0);
      EXPECT_NE(stopped.error().message.find(limit), std::string::npos) << stopped.error().message;
      desc.max_bytes = stats.peak_builder_bytes * 4;
      auto within = build(**sphere, desc);
      ASSERT_TRUE(within.ok()) << within.error().message;
      EXPECT_TRUE(std::ranges::equal(within->words(), full->words()));
      // The reported peak is what the limit counts: a limit of exactly the peak
      // passes. (Not for a parallel DAG build, whose workers' tables come and
      // go in an order that varies from run to run.)
      if (!(dag && threads > 1)) {
        desc.max_bytes = stats.peak_builder_bytes;
        auto exact = build(**sphere, desc);
        EXPECT_TRUE(exact.ok()) << "dag " << dag << " threads " << threads << ": " << exact.error().message;
      }
    }
  }
  // An absurd depth ends at the limit instead of filling the machine.
  auto deep = build(**sphere, {.depth = OCTARAY_MAX_DEPTH, .threads = 2, .max_bytes = 16ull << 20});
  ASSERT_FALSE(deep.ok());
  EXPECT_NE(deep.error().message.find("limit of 16.0 MiB"), std::string::npos) << deep.error().message;
}

// A generator that throws (on a worker thread or the caller's) ends the
// build with an Error naming it; so does a throwing progress callback.
TEST(Builder, ThrowingGeneratorIsAnError) {
  struct Throwing : Generator {
    Payload sample(glm::ivec3 v, int) const override {
      if (v.x == 37 && v.y == 11) throw std::runtime_error("field out of range at 37,11");
      return v.y < 20 ? make_payload({0.5f, 0.5f, 0.5f}, {0.0f, 1.0f, 0.0f}, true) : k_empty;
    }
  } throwing;
  for (bool dag : {false, true}) {
    for (int threads : {1, 2}) {
      auto r = build(throwing, {.depth = 6, .dag = dag, .threads = threads});
      ASSERT_FALSE(r.ok()) << "dag " << dag << " threads " << threads;
      EXPECT_NE(r.error().message.find("field out of range at 37,11"), std::string::npos) << r.error().message;
    }
  }
  test::NoiseGenerator gen(1, 0.5f, 2);
  BuildDesc desc{.depth = 6, .threads = 2};
  desc.on_progress = [](double f) {
    if (f > 0.5) throw std::logic_error("progress bar gone");
  };
  auto r = build(gen, desc);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("progress bar gone"), std::string::npos) << r.error().message;
}

TEST(Builder, RejectsBadDesc) {
  test::NoiseGenerator gen(1, 0.5f, 2);
  for (int depth : {0, -3, OCTARAY_MAX_DEPTH + 1, 1000}) {
    auto r = build(gen, {.depth = depth});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("depth"), std::string::npos);
  }
  EXPECT_FALSE(build(gen, {.depth = 4, .threads = -1}).ok());
  auto many = build(gen, {.depth = 4, .threads = k_max_build_threads + 1});
  ASSERT_FALSE(many.ok());
  EXPECT_NE(many.error().message.find("threads must be 0..1024"), std::string::npos);
  EXPECT_TRUE(build(gen, {.depth = 4, .threads = k_max_build_threads}).ok());
  auto odd = build(gen, {.depth = 4, .branching = static_cast<Branching>(5)});
  ASSERT_FALSE(odd.ok());
  EXPECT_NE(odd.error().message.find("branching must be 8, 64 or 512 (got 5)"), std::string::npos);
}

TEST(Builder, DeepUniformVolumeIsOneLeaf) {
  test::BoxesGenerator gen(1, 1, 0, 1);
  gen.boxes.push_back({{0, 0, 0}, {(1 << 16) - 1, (1 << 16) - 1, (1 << 16) - 1}, 42});
  BuildStats stats;
  Svo svo = build_ok(gen, {.depth = 16}, &stats);
  EXPECT_TRUE(svo.root().is_leaf());
  EXPECT_EQ(svo.root().payload, 42u);
  EXPECT_EQ(stats.sample_calls, 0u);
  EXPECT_EQ(svo.solid_voxels(), 1ull << 48);
}

// rebranch() against the builder: a tree converted to any branching is the
// bytes build() writes there, from a tree or a DAG, at even and odd depths
// (partial top levels), for the test generators and the built-in scenes.
TEST(Rebranch, TreeIsTheBytesBuildWrites) {
  std::vector<std::pair<std::unique_ptr<Generator>, int>> cases;  // generator, depth
  for (int depth = 1; depth <= 6; ++depth) {
    for (auto& gen : random_generators(depth * 17 + 3, depth)) cases.emplace_back(std::move(gen), depth);
  }
  for (const char* name : {"sphere", "csg", "terrain", "menger", "mandelbulb"}) {
    for (int depth : {5, 6}) {
      auto scene = procgen::make_scene(name);
      ASSERT_TRUE(scene.ok());
      cases.emplace_back(std::move(*scene), depth);
    }
  }
  for (const auto& [gen, depth] : cases) {
    std::map<Branching, std::vector<std::uint8_t>> bytes;
    std::map<Branching, Svo> trees, dags;
    for (Branching br : k_branchings) {
      trees[br] = build_ok(*gen, {.depth = depth, .branching = br});
      dags[br] = build_ok(*gen, {.depth = depth, .branching = br, .dag = true});
      bytes[br] = serialize_svo(trees[br]);
    }
    for (Branching from : k_branchings) {
      for (Branching to : k_branchings) {
        SCOPED_TRACE("depth " + std::to_string(depth) + ", " + std::to_string(static_cast<int>(from)) + " to " +
                     std::to_string(static_cast<int>(to)));
        for (int threads : {1, 3}) {  // serial, and split into subtrees
          BuildStats stats;
          auto tree = rebranch(trees[from], {.branching = to, .threads = threads}, &stats);
          ASSERT_TRUE(tree.ok()) << tree.error().message;
          EXPECT_EQ(serialize_svo(*tree), bytes[to]) << "threads " << threads;
          EXPECT_EQ(stats.nodes, tree->node_count());
          EXPECT_EQ(stats.bytes, tree->byte_size());
        }
        auto expanded = rebranch(dags[from], {.branching = to});
        ASSERT_TRUE(expanded.ok()) << expanded.error().message;
        EXPECT_EQ(serialize_svo(*expanded), bytes[to]);
      }
    }
  }
}

// A DAG output holds every distinct subtree once, as a DAG build does, and
// describes the same grid; from a DAG input it is the same, and each shared
// input block is converted once.
TEST(Rebranch, DagStoresEveryBlockOnce) {
  auto scene = procgen::make_scene("menger");
  ASSERT_TRUE(scene.ok());
  const int depth = 6, n = 1 << depth;
  Svo b8 = build_ok(**scene, {.depth = depth});
  Svo b8_dag = build_ok(**scene, {.depth = depth, .dag = true});
  for (Branching to : k_branchings) {
    SCOPED_TRACE("to " + std::to_string(static_cast<int>(to)));
    Svo tree = build_ok(**scene, {.depth = depth, .branching = to});
    BuildStats built_stats;
    Svo built_dag = build_ok(**scene, {.depth = depth, .branching = to, .dag = true}, &built_stats);
    for (const Svo* input : {&b8, &b8_dag}) {
      BuildStats stats;
      auto dag = rebranch(*input, {.branching = to, .dag = true}, &stats);
      ASSERT_TRUE(dag.ok()) << dag.error().message;
      EXPECT_TRUE(validate_svo(dag->header(), dag->words()).ok());
      EXPECT_EQ(dag->node_count(), built_dag.node_count());
      EXPECT_EQ(dag->byte_size(), built_dag.byte_size());
      std::vector<std::vector<std::uint32_t>> blocks = block_words(*dag);
      EXPECT_EQ(blocks.size(), distinct_subtrees(tree));
      std::sort(blocks.begin(), blocks.end());
      EXPECT_EQ(std::adjacent_find(blocks.begin(), blocks.end()), blocks.end());
      EXPECT_EQ(stats.shared_blocks, built_stats.shared_blocks);
      for (int z = 0; z < n; ++z)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x) {
            for (int level : {-1, 1, 2}) ASSERT_EQ(dag->payload_at({x, y, z}, level), tree.payload_at({x, y, z}, level));
          }
    }
  }
}

TEST(Rebranch, SharesBlocksTellsADagFromATree) {
  auto scene = procgen::make_scene("menger");
  ASSERT_TRUE(scene.ok());
  for (Branching br : k_branchings) {
    EXPECT_FALSE(build_ok(**scene, {.depth = 5, .branching = br}).shares_blocks());
    EXPECT_TRUE(build_ok(**scene, {.depth = 7, .branching = br, .dag = true}).shares_blocks()) << static_cast<int>(br);
  }
  EXPECT_FALSE(Svo{}.shares_blocks());
}

TEST(Rebranch, KeepsTheBoundsAndRejectsBadInput) {
  test::BlobGenerator gen(3, 5);
  Svo built = build_ok(gen, {.depth = 5});
  SvoHeader header = built.header();
  header.bounds_min = {-2.0f, 0.0f, 1.0f};
  header.bounds_max = {2.0f, 3.0f, 1.5f};
  Svo placed(header, std::vector<std::uint32_t>(built.words().begin(), built.words().end()));
  auto wide = rebranch(placed, {.branching = Branching::b512});
  ASSERT_TRUE(wide.ok()) << wide.error().message;
  EXPECT_EQ(wide->header().bounds_min, header.bounds_min);
  EXPECT_EQ(wide->header().bounds_max, header.bounds_max);
  EXPECT_EQ(wide->depth(), 5);
  EXPECT_EQ(wide->levels(), 2);

  auto odd = rebranch(built, {.branching = static_cast<Branching>(16)});
  ASSERT_FALSE(odd.ok());
  EXPECT_NE(odd.error().message.find("branching must be 8, 64 or 512 (got 16)"), std::string::npos);
  auto none = rebranch(Svo{}, {.branching = Branching::b64});
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("depth 0"), std::string::npos);
  std::atomic<bool> cancel = true;
  for (int threads : {1, 2}) {
    auto cancelled = rebranch(build_ok(gen, {.depth = 7}), {.threads = threads, .cancel = &cancel});
    ASSERT_FALSE(cancelled.ok());
    EXPECT_EQ(cancelled.error().message, "rebranch cancelled");
  }
  for (int threads : {1, 2}) {
    auto limited = rebranch(build_ok(gen, {.depth = 7}), {.branching = Branching::b512, .threads = threads, .max_bytes = 4096});
    ASSERT_FALSE(limited.ok());
    EXPECT_NE(limited.error().message.find("memory passed its limit of 0.0 MiB"), std::string::npos) << limited.error().message;
    EXPECT_TRUE(rebranch(build_ok(gen, {.depth = 7}), {.branching = Branching::b512, .threads = threads, .max_bytes = 64 << 20}).ok());
  }
  auto threads = rebranch(built, {.threads = -1});
  ASSERT_FALSE(threads.ok());
  EXPECT_NE(threads.error().message.find("threads must be 0..1024 (got -1)"), std::string::npos);
}

// A DAG's tree form is counted without expanding it: the same count as the
// tree rebranch() expands it to.
TEST(Rebranch, ExpandedNodeCountIsTheExpandedTreesNodeCount) {
  auto scene = procgen::make_scene("menger");
  ASSERT_TRUE(scene.ok());
  for (Branching br : k_branchings) {
    Svo dag = build_ok(**scene, {.depth = 6, .branching = br, .dag = true});
    ASSERT_TRUE(dag.shares_blocks());
    auto tree = rebranch(dag, {.branching = br});
    ASSERT_TRUE(tree.ok()) << tree.error().message;
    EXPECT_LT(dag.node_count(), tree->node_count());
    EXPECT_EQ(expanded_node_count(dag), tree->node_count()) << static_cast<int>(br);
    EXPECT_EQ(expanded_node_count(*tree), tree->node_count());
  }
}

// A 2 KB DAG of depth 20 whose 20 shared full blocks stand for 2^60 solid
// voxels (their nodes merge again as they are written, so the walk's memory
// never grows): expanding it to a tree is refused at once, by its count,
// where the walk would never end; kept a DAG it rebranches.
TEST(Rebranch, ADagTooLargeToExpandIsRefusedBeforeTheWalk) {
  const Payload solid = 0x12340101u;
  std::vector<std::uint32_t> w;
  std::uint32_t below = OCTARAY_LEAF, masks = 0;
  for (int level = 0; level < 20; ++level) {  // each full block's children all point at the block below
    auto at = static_cast<std::uint32_t>(w.size());
    for (int c = 0; c < 8; ++c) w.push_back(solid);
    for (int c = 0; c < 8 && below != OCTARAY_LEAF; ++c) {
      w.push_back(masks | static_cast<std::uint32_t>(w.size() - below) << 16);  // a near link back
    }
    masks = below == OCTARAY_LEAF ? 0xFF00u : 0xFFFFu;  // finest children: leaves; above: inner
    below = at;
  }
  const auto root_word = static_cast<std::uint32_t>(w.size());
  w.push_back(masks | (root_word - below) << 16);
  SvoHeader h;
  h.branching = Branching::b8, h.depth = 20, h.levels = 20;
  h.root = {solid, root_word};
  h.node_count = 20 * 8 + 1;
  auto loaded = deserialize_svo(serialize_svo(Svo(h, w)), "fractal.svo");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  std::uint64_t expected = 0;
  for (int k = 0; k <= 20; ++k) expected += std::uint64_t{1} << (3 * k);
  EXPECT_EQ(expanded_node_count(*loaded), expected);
  for (int threads : {1, 2}) {
    auto tree = rebranch(*loaded, {.branching = Branching::b8, .threads = threads});
    ASSERT_FALSE(tree.ok());
    EXPECT_EQ(tree.error().message, "rebranch: expanding this DAG gives a tree of " + std::to_string(expected) +
                                        " nodes, more than a tree holds (4294967296); keep it a DAG (--dag)");
  }
  auto wide = rebranch(*loaded, {.branching = Branching::b64, .dag = true});
  ASSERT_TRUE(wide.ok()) << wide.error().message;
  EXPECT_EQ(wide->solid_voxels(), std::uint64_t{1} << 60);
}

}  // namespace
}  // namespace octaray
