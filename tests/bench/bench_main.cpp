// Google Benchmark: builder, CPU raycaster and streaming timings (never asserted).
//   build/release/tests/bench/octaray_bench --benchmark_filter=Build
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>

#include "octaray/builder.hpp"
#include "octaray/procgen/scenes.hpp"
#include "octaray/procgen/sdf.hpp"
#include "octaray/procgen/world_terrain.hpp"
#include "octaray/render.hpp"
#include "octaray/streaming.hpp"
#include "octaray/world.hpp"

namespace octaray {
namespace {

const char* const k_scenes[] = {"sphere", "terrain", "csg", "menger", "mandelbulb"};

const Generator& scene_generator(int index) {
  static std::map<int, std::unique_ptr<Generator>> cache;
  auto& g = cache[index];
  if (!g) g = std::move(*procgen::make_scene(k_scenes[index]));
  return *g;
}

Branching branching_arg(std::int64_t b) { return b == 64 ? Branching::b64 : b == 512 ? Branching::b512 : Branching::b8; }

// Args: scene index, depth, branching, threads, DAG (0/1).
void BM_Build(benchmark::State& state) {
  const Generator& gen = scene_generator(static_cast<int>(state.range(0)));
  BuildDesc desc{.depth = static_cast<int>(state.range(1)), .branching = branching_arg(state.range(2)),
                 .dag = state.range(4) != 0, .threads = static_cast<int>(state.range(3))};
  BuildStats stats;
  for (auto _ : state) {
    auto svo = build(gen, desc, &stats);
    benchmark::DoNotOptimize(svo);
  }
  state.SetLabel(std::string(k_scenes[state.range(0)]) + (desc.dag ? " dag" : ""));
  state.counters["nodes"] = static_cast<double>(stats.nodes);
  state.counters["MiB"] = static_cast<double>(stats.bytes) / (1024.0 * 1024.0);
  state.counters["peak MiB"] = static_cast<double>(stats.peak_builder_bytes) / (1024.0 * 1024.0);
  state.counters["samples"] = static_cast<double>(stats.sample_calls);
}
BENCHMARK(BM_Build)
    ->ArgsProduct({{0, 1, 2}, {9, 10}, {8, 64}, {1, 2}, {0}})
    ->ArgsProduct({{3, 4}, {9}, {8, 64}, {2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

// Args: scene index, branching, lod bias x10, threads. 640x360 at depth 10.
void BM_RenderCpu(benchmark::State& state) {
  static std::map<std::pair<int, int>, Svo> trees;
  auto key = std::pair{static_cast<int>(state.range(0)), static_cast<int>(state.range(1))};
  if (!trees.count(key)) {
    trees[key] = *build(scene_generator(key.first), {.depth = 10, .branching = branching_arg(key.second)});
  }
  RenderSettings settings{.lod_bias = static_cast<float>(state.range(2)) / 10.0f};
  CpuRenderDesc desc{.width = 640, .height = 360, .threads = static_cast<int>(state.range(3))};
  FrameStats stats;
  for (auto _ : state) {
    auto frame = render_cpu(trees[key], Camera{}, settings, desc);
    stats = frame->stats;
    benchmark::DoNotOptimize(frame);
  }
  state.SetLabel(k_scenes[state.range(0)]);
  state.counters["Mrays/s"] = benchmark::Counter(static_cast<double>(stats.rays_cast) * static_cast<double>(state.iterations()) / 1e6,
                                                 benchmark::Counter::kIsRate);
  state.counters["iter/ray"] = stats.mean_iterations;
}
BENCHMARK(BM_RenderCpu)
    ->ArgsProduct({{0, 1}, {8, 64, 512}, {0, 10}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A streaming setup over the small test terrain: 32^3-voxel chunks of one
// world unit, `rows` chunk rows streamed vertically from -rows/2.
StreamingDesc bench_stream_desc(int rows) {
  procgen::WorldTerrainDesc terrain;
  terrain.feature = 128.0;
  terrain.height = 24.0;
  StreamingDesc desc;
  desc.field = std::shared_ptr<const WorldField>(std::move(*procgen::make_world_terrain(terrain)));
  desc.chunk_log2 = 5;
  desc.voxel_size = 1.0f / 32.0f;
  desc.chunk_y_min = -rows / 2, desc.chunk_y_max = rows - rows / 2;
  desc.near_radius = 1.5f, desc.ring_width = 1.0f, desc.far_radius = 3.0f;
  desc.threads = 1;
  return desc;
}

// A camera that moves by 1/100 chunk on each update and back on the next:
// update() walks the keys every time, and nothing new is built.
glm::vec3 swaying(glm::vec3 camera, std::int64_t update) {
  return camera + glm::vec3(0.01f * static_cast<float>(update & 1), 0.0f, 0.0f);
}

// Arg: chunk rows. One update() of a moving camera once everything is built
// (what a game pays per frame): only rows within far_radius are visited.
void BM_StreamUpdate(benchmark::State& state) {
  World world;
  auto streamer = std::move(*ChunkStreamer::create(world, bench_stream_desc(static_cast<int>(state.range(0)))));
  const glm::vec3 camera{0.5f, 0.2f, 0.5f};
  streamer->drain(camera);
  std::int64_t n = 0;
  for (auto _ : state) streamer->update(swaying(camera, ++n));
  state.counters["resident"] = static_cast<double>(streamer->stats().resident);
}
BENCHMARK(BM_StreamUpdate)->Arg(3)->Arg(4096)->Unit(benchmark::kMicrosecond);

// Arg: moving (0: a still camera, 1: swaying()). One update() once a
// far_radius of 48 chunks (about 29000 keys in 4 rows) is built: a still
// camera must not walk the keys again, a moving one walks only those within
// far_radius.
void BM_StreamUpdateFar(benchmark::State& state) {
  World world;
  StreamingDesc desc = bench_stream_desc(4);
  desc.far_radius = 48.0f;
  desc.threads = 2;
  auto streamer = std::move(*ChunkStreamer::create(world, desc));
  const glm::vec3 camera{0.5f, 0.2f, 0.5f};
  streamer->drain(camera);
  std::int64_t n = 0;
  for (auto _ : state) streamer->update(state.range(0) != 0 ? swaying(camera, ++n) : camera);
  state.counters["resident"] = static_cast<double>(streamer->stats().resident);
}
BENCHMARK(BM_StreamUpdateFar)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Arg: edits made far away first. One carve near the camera, then the
// rebuild of the chunks it touches (a long editing session must not slow
// the chunks its old edits never reached).
void BM_StreamEdit(benchmark::State& state) {
  World world;
  auto streamer = std::move(*ChunkStreamer::create(world, bench_stream_desc(2)));
  const glm::vec3 camera{0.5f, 0.2f, 0.5f};
  streamer->drain(camera);
  Brush far;
  far.half_extent = glm::vec3(0.05f);
  for (std::int64_t i = 0; i < state.range(0); ++i) {
    far.center = {100.0f + 0.01f * static_cast<float>(i), 0.0f, 100.0f};
    (void)streamer->carve(far);
  }
  Brush near;
  near.center = {0.9f, 0.0f, 0.6f};
  near.half_extent = glm::vec3(0.3f);
  std::uint64_t rebuilt = 0;
  for (auto _ : state) {
    std::uint64_t before = streamer->stats().rebuilt_for_edits;
    (void)streamer->carve(near);
    streamer->drain(camera);
    rebuilt = streamer->stats().rebuilt_for_edits - before;
  }
  state.counters["chunks rebuilt"] = static_cast<double>(rebuilt);
}
BENCHMARK(BM_StreamEdit)->Arg(0)->Arg(10000)->Unit(benchmark::kMillisecond)->UseRealTime();

// Arg: shapes. A union of that many balls, built by a loop of pairwise
// unite() (0) or by unite(span) (1): the loop copies the program each time.
void BM_SdfUnion(benchmark::State& state) {
  std::vector<procgen::Sdf> balls;
  for (std::int64_t i = 0; i < state.range(0); ++i) {
    balls.push_back(procgen::Sdf::sphere(glm::vec3(0.001f * static_cast<float>(i)), 0.01f));
  }
  for (auto _ : state) {
    procgen::Sdf shape = balls[0];
    if (state.range(1) == 0) {
      for (std::size_t i = 1; i < balls.size(); ++i) shape = procgen::unite(shape, balls[i]);
    } else {
      shape = procgen::unite(balls);
    }
    benchmark::DoNotOptimize(shape);
  }
}
BENCHMARK(BM_SdfUnion)->ArgsProduct({{1000, 10000}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace octaray

BENCHMARK_MAIN();
