// `octaray bench`: the benchmark protocol. Prints a table per scene and
// writes everything as JSON.
//
// Protocol (fixed; README "Benchmark"):
//   scenes   sphere (depth 12), csg (11), terrain (11), menger (10, as a
//            DAG: a tree would be 675 MiB), mandelbulb (9), and the
//            Stanford dragon mesh (10) when ../shared/models is there;
//            --depth N builds every scene at N.
//   build    branching 8 built from the scene, 64 and 512 rebranched from
//            it (the bytes a build would write, without sampling again):
//            wall time, peak heap, process peak RSS so far, nodes, bytes,
//            bytes per leaf and surface voxel, version 1's bytes, shared
//            blocks; with --dag every tree is a DAG (the same images and
//            counts, less memory). The generator's cost: ns per sample()
//            and classify() call and their share of the builder's time, from
//            a build two levels coarser with every call timed.
//   render   per backend (cpu; gpu where a GL 4.5 context exists), per
//            branching, LOD off (bias 0) / on (bias 1), beam off/on: the
//            fixed view of the golden images, --width x --height (default
//            640x360), shadows on, no reprojection. Wall time and Mrays/s
//            are medians of --runs runs (CPU: wall clock; GPU: timer
//            queries of the beam and raycast passes); rays and iterations
//            are exact counts.
//   reproject  GPU, branching 8, LOD and beam on: --frames frames (default
//            30) along a 20-degree orbit towards the scene, reused surfaces
//            confirmed by a short ray, then trusted without one
//            (reprojection_verify off); per frame the fraction of pixels
//            cast in full and the PSNR of the image against a full render of
//            the same camera (the path's full renders are made once, first,
//            for both); means and worst.
//   header   CPU threads and the GPU (GL_RENDERER, version, EGL platform);
//            the protocol's total time at the end.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <tbb/task_arena.h>

#include "cli_support.hpp"
#include "commands.hpp"
#include "octaray/atomic_file.hpp"
#include "octaray/builder.hpp"
#include "octaray/camera_path.hpp"
#include "octaray/gl/headless_context.hpp"
#include "octaray/gl/renderer.hpp"
#include "octaray/render.hpp"
#include "scene_source.hpp"
#include "stream_bench.hpp"

namespace octaray::cli {
namespace {

struct BenchOptions {
  std::vector<std::string> scenes;  // empty: the protocol's list
  int depth = 0;                    // 0: each scene's protocol depth
  int width = 640, height = 360;
  int runs = 3;
  int frames = 30;
  std::string backend = "all";  // all, cpu, gpu
  std::string json = "octaray-bench.json";
  std::string models = "../shared/models";
  bool quick = false;
  bool dag = false;        // build (and render) DAGs
  bool streaming = false;  // run the streaming fly-through instead
  StreamBenchOptions stream;
};

struct BenchScene {
  std::string name;  // built-in name or mesh path
  int depth;
  bool dag = false;  // built as a DAG (identical blocks shared)
};

std::vector<BenchScene> protocol_scenes(const BenchOptions& opt) {
  std::vector<BenchScene> out{{"sphere", 12}, {"csg", 11}, {"terrain", 11}, {"menger", 10, true}, {"mandelbulb", 9}};
  std::filesystem::path dragon = std::filesystem::path(opt.models) / "stanford-dragon" / "dragon_vrip_res2.glb";
  std::error_code ec;
  if (std::filesystem::exists(dragon, ec)) out.push_back({dragon.string(), 10});
  if (!opt.scenes.empty()) {
    std::vector<BenchScene> chosen;
    for (const std::string& s : opt.scenes) {
      auto it = std::find_if(out.begin(), out.end(), [&](const BenchScene& b) {
        // The protocol's mesh may be named by its file's stem ("dragon_vrip_res2").
        return b.name == s || (editor::is_mesh_path(b.name) && std::filesystem::path(b.name).stem() == s);
      });
      chosen.push_back(it != out.end() ? *it : BenchScene{s, 10});
    }
    out = chosen;
  }
  for (BenchScene& s : out) {
    if (opt.depth > 0) s.depth = opt.depth;
    if (opt.quick) s.depth = std::min(s.depth, 7);
    s.dag = s.dag || opt.dag;
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// PSNR in dB of display-encoded (sRGB, clamped) colours; 99 when equal.
double psnr(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  auto encode = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  };
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      double d = encode(a[i][c]) - encode(b[i][c]);
      sum += d * d;
    }
  }
  double mse = sum / static_cast<double>(3 * std::max<std::size_t>(a.size(), 1));
  return mse == 0.0 ? 99.0 : std::min(99.0, 10.0 * std::log10(1.0 / mse));
}

Camera bench_camera(bool mesh) {
  return mesh ? look_at({1.55f, 1.15f, 1.85f}, glm::vec3(0.5f)) : look_at({1.45f, 1.05f, 1.75f}, {0.5f, 0.35f, 0.5f});
}

// A 20-degree orbit, closing in by 10%, around what bench_camera() looks at.
CameraPath bench_path(bool mesh) {
  Camera start = bench_camera(mesh);
  glm::vec3 target = mesh ? glm::vec3(0.5f) : glm::vec3(0.5f, 0.35f, 0.5f);
  glm::vec3 offset = start.position - target;
  CameraPath path;
  path.duration = 1.0;
  for (int k = 0; k < 4; ++k) {
    float a = glm::radians(20.0f) * static_cast<float>(k) / 3.0f;
    float s = 1.0f - 0.1f * static_cast<float>(k) / 3.0f;
    glm::vec3 o{offset.x * std::cos(a) - offset.z * std::sin(a), offset.y, offset.x * std::sin(a) + offset.z * std::cos(a)};
    path.keys.push_back({target + o * s, target, 50.0f, static_cast<double>(k) / 3.0});
  }
  return path;
}

struct RenderRow {
  std::string backend;
  int branching = 8;
  bool lod = false, beam = false;
  double ms = 0.0, mrays = 0.0, mean_iterations = 0.0, beam_steps_per_pixel = 0.0;
  std::uint64_t rays = 0, primary = 0, iterations = 0;
};

struct Gpu {
  std::unique_ptr<gl::HeadlessContext> context;
  std::unique_ptr<gl::Renderer> renderer;
  std::string error;
};

Gpu make_gpu() {
  Gpu g;
  auto context = gl::HeadlessContext::create();
  if (!context) {
    g.error = context.error().message;
    return g;
  }
  auto r = gl::Renderer::create({.color_format = gl::ColorFormat::rgba32f});
  if (!r) {
    g.error = r.error().message;
    return g;
  }
  g.context = std::move(*context);
  g.renderer = std::move(*r);
  return g;
}

// One configuration, `runs` times; figures of the median run.
Result<RenderRow> measure(const BenchOptions& opt, const Svo& svo, Gpu* gpu, const Camera& camera, RenderSettings s) {
  RenderRow row;
  row.backend = gpu ? "gpu" : "cpu";
  row.branching = static_cast<int>(svo.branching());
  row.lod = s.lod_bias > 0.0f;
  row.beam = s.beam;
  s.reprojection = false;
  std::vector<double> ms, mrays;
  FrameStats last;
  for (int run = 0; run < opt.runs; ++run) {
    if (gpu) {
      if (Status st = gpu->renderer->render(camera, s, opt.width, opt.height); !st) return st.error();
      gpu->renderer->finish();
      gl::RendererStats g = gpu->renderer->stats();
      last = g.frame;
    } else {
      auto f = render_cpu(svo, camera, s, {.width = opt.width, .height = opt.height});
      if (!f) return f.error();
      last = f->stats;
    }
    ms.push_back(last.wall_ms);
    mrays.push_back(last.mrays_per_s);
  }
  row.ms = median(ms);
  row.mrays = median(mrays);
  row.rays = last.rays_cast;
  row.primary = last.primary_rays;
  row.iterations = last.total_iterations;
  double pixels = static_cast<double>(opt.width) * static_cast<double>(opt.height);
  row.mean_iterations = static_cast<double>(last.total_iterations) / pixels;  // per pixel: beam-proven misses count 0
  row.beam_steps_per_pixel = static_cast<double>(last.beam_steps) / pixels;
  return row;
}

struct ReprojectRow {
  double mean_recast = 0.0, mean_verified = 0.0, mean_psnr = 0.0, worst_psnr = 99.0;
  double iterations_ratio = 0.0;  // traversal iterations with reprojection / without, summed over the frames
  double rays_ratio = 0.0;        // rays cast likewise
  double ms_ratio = 0.0;          // GPU time likewise
};

// Settings of the reprojection runs and of the full renders they are
// compared with (the same, less the reuse).
RenderSettings path_settings(bool reprojection, bool verify) {
  RenderSettings s{.lod_bias = 1.0f, .shadows = true};
  s.reprojection = reprojection;
  s.reprojection_verify = verify;
  return s;
}

// Full renders of the path's frames: the reference of both reprojection
// runs, made once.
struct PathFrames {
  std::vector<FrameStats> stats;
  std::vector<std::vector<glm::vec3>> color;
};

Result<PathFrames> render_full_path(const BenchOptions& opt, gl::Renderer& renderer, const std::vector<Camera>& cameras) {
  PathFrames full;
  for (const Camera& camera : cameras) {
    if (Status st = renderer.render(camera, path_settings(false, true), opt.width, opt.height); !st) return st.error();
    renderer.finish();
    full.stats.push_back(renderer.stats().frame);
    auto color = renderer.read_color();
    if (!color) return color.error();
    full.color.push_back(std::move(*color));
  }
  return full;
}

Result<ReprojectRow> measure_reprojection(const BenchOptions& opt, gl::Renderer& renderer, const std::vector<Camera>& cameras,
                                          const PathFrames& full, bool verify) {
  ReprojectRow row;
  RenderSettings s = path_settings(true, verify);
  double it_on = 0, it_off = 0, rays_on = 0, rays_off = 0, ms_on = 0, ms_off = 0;
  double pixels = static_cast<double>(opt.width) * static_cast<double>(opt.height);
  renderer.invalidate_history();
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    if (Status st = renderer.render(cameras[i], s, opt.width, opt.height); !st) return st.error();
    renderer.finish();
    FrameStats a = renderer.stats().frame;
    const FrameStats& b = full.stats[i];
    auto color = renderer.read_color();
    if (!color) return color.error();
    if (i == 0) continue;  // the first frame has nothing to reuse
    double db = psnr(*color, full.color[i]);
    row.mean_recast += a.recast_fraction;
    row.mean_verified += static_cast<double>(a.verified_rays) / pixels;
    row.mean_psnr += db;
    row.worst_psnr = std::min(row.worst_psnr, db);
    it_on += static_cast<double>(a.total_iterations);
    it_off += static_cast<double>(b.total_iterations);
    rays_on += static_cast<double>(a.rays_cast);
    rays_off += static_cast<double>(b.rays_cast);
    ms_on += a.wall_ms;
    ms_off += b.wall_ms;
  }
  double n = std::max<double>(static_cast<double>(cameras.size()) - 1.0, 1.0);
  row.mean_recast /= n;
  row.mean_verified /= n;
  row.mean_psnr /= n;
  row.iterations_ratio = it_off > 0 ? it_on / it_off : 0.0;
  row.rays_ratio = rays_off > 0 ? rays_on / rays_off : 0.0;
  row.ms_ratio = ms_off > 0 ? ms_on / ms_off : 0.0;
  return row;
}

std::string on_off(bool b) { return b ? "on" : "off"; }

// The renders of one tree: per backend (CPU where `cpu`, the GPU where
// `gpu` is given, with the tree uploaded), LOD off/on, beam off/on.
Status measure_renders(const BenchOptions& opt, const Svo& svo, Gpu* gpu, bool cpu, bool mesh, Table& renders,
                       Json& scene_json) {
  for (int backend = 0; backend < 2; ++backend) {
    if ((backend == 0 && !cpu) || (backend == 1 && !gpu)) continue;
    for (bool lod : {false, true}) {
      for (bool beam : {false, true}) {
        RenderSettings s{.lod_bias = lod ? 1.0f : 0.0f, .shadows = true, .beam = beam};
        auto row = measure(opt, svo, backend == 1 ? gpu : nullptr, bench_camera(mesh), s);
        if (!row) return row.error();
        renders.rows.push_back({row->backend, std::to_string(row->branching), on_off(lod), on_off(beam), fixed(row->ms, 1),
                                fixed(row->mrays, 2), std::to_string(row->rays), fixed(row->mean_iterations, 2),
                                fixed(row->beam_steps_per_pixel, 3)});
        scene_json["renders"].push_back({{"backend", row->backend}, {"branching", row->branching}, {"lod", lod},
                                         {"beam", beam}, {"ms", row->ms}, {"mrays_per_s", row->mrays},
                                         {"rays", row->rays}, {"primary_rays", row->primary},
                                         {"iterations", row->iterations}, {"iterations_per_pixel", row->mean_iterations},
                                         {"beam_steps_per_pixel", row->beam_steps_per_pixel}});
      }
    }
  }
  return {};
}

// Uploads a tree for the GPU rows; false (printed) where it does not fit.
bool upload_for_rows(Gpu& gpu, const Svo& svo, Json& build_json) {
  int b = static_cast<int>(svo.branching());
  if (Status up = gpu.renderer->upload(svo); !up) {
    std::printf("  gpu: b%d not measured: %s\n", b, up.error().message.c_str());
    return false;
  }
  gl::RendererStats g = gpu.renderer->stats();
  std::string store = g.node_pages <= 1 ? "one buffer"
                                        : std::to_string(g.node_pages) + (g.node_textures ? " buffer textures" : " storage pages");
  if (g.node_pages > 1) std::printf("  gpu: b%d tree in %s\n", b, store.c_str());
  build_json["gpu_nodes"] = store;
  return true;
}

// The goal figure: branching 64 + beam + LOD against plain branching 8.
void report_goal(Json& scene_json, const std::string& backend) {
  auto figure = [&](const char* key, int branching, bool lod, bool beam) -> double {
    for (const auto& r : scene_json["renders"]) {
      if (r["backend"] == backend && r["branching"] == branching && r["lod"] == lod && r["beam"] == beam) {
        return r[key].get<double>();
      }
    }
    return 0.0;
  };
  double plain = figure("iterations_per_pixel", 8, false, false), best = figure("iterations_per_pixel", 64, true, true);
  if (best > 0.0) {
    // The beam's own steps beside: the pre-pass's work, one walk per tile.
    double with_beam = best + figure("beam_steps_per_pixel", 64, true, true);
    std::printf("iterations per pixel, b64 + LOD + beam vs plain b8: %.2f vs %.2f (%.2fx fewer); "
                "with the beam's steps %.2f (%.2fx)\n", best, plain, plain / best, with_beam, plain / with_beam);
    scene_json["b64_lod_beam_vs_b8"] = plain / best;
    scene_json["b64_lod_beam_steps_vs_b8"] = plain / with_beam;
  }
}

// Reprojection along the camera path on the branching-8 tree: reused
// surfaces confirmed by a short ray (the default), then trusted without one.
Status report_reprojection(const BenchOptions& opt, Gpu& gpu, const Svo& b8, bool mesh, Json& scene_json) {
  std::vector<Camera> cameras = sample_camera_path(bench_path(mesh), opt.frames);
  Status up = gpu.renderer->upload(b8);
  auto full = up ? render_full_path(opt, *gpu.renderer, cameras) : Result<PathFrames>(up.error());
  if (!full) {
    std::printf("  gpu: reprojection not measured: %s\n", full.error().message.c_str());
    return {};
  }
  for (bool verify : {true, false}) {
    auto rp = measure_reprojection(opt, *gpu.renderer, cameras, *full, verify);
    if (!rp) return rp.error();
    std::printf("reprojection (gpu, b8, %d frames, %s): %.1f%% of the pixels cast in full, %.1f%% by a short ray; "
                "PSNR mean %.1f dB, worst %.1f dB; rays %.2fx, iterations %.2fx, GPU ms %.2fx of full renders\n",
                opt.frames, verify ? "confirmed" : "trusted", 100.0 * rp->mean_recast, 100.0 * rp->mean_verified,
                rp->mean_psnr, rp->worst_psnr, rp->rays_ratio, rp->iterations_ratio, rp->ms_ratio);
    scene_json[verify ? "reprojection" : "reprojection_trusted"] = {
        {"frames", opt.frames},          {"mean_recast_fraction", rp->mean_recast},
        {"mean_verified_fraction", rp->mean_verified}, {"mean_psnr_db", rp->mean_psnr},
        {"worst_psnr_db", rp->worst_psnr}, {"rays_ratio", rp->rays_ratio},
        {"iterations_ratio", rp->iterations_ratio}, {"gpu_ms_ratio", rp->ms_ratio}};
  }
  return {};
}

// A generator whose sample() and classify() calls are timed (a steady
// clock read on each side, some 40 ns, counted in each call's cost).
class TimedGenerator final : public Generator {
 public:
  explicit TimedGenerator(const Generator& inner) : inner_(inner) {}
  Payload sample(glm::ivec3 v, int depth) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const Payload p = inner_.sample(v, depth);
    sample_ns_.fetch_add(elapsed_ns(t0), std::memory_order_relaxed);
    return p;
  }
  // The builder's finest voxels come eight at a time; they count as eight samples.
  void sample_octet(glm::ivec3 origin, int depth, Payload out[8]) const override {
    const auto t0 = std::chrono::steady_clock::now();
    inner_.sample_octet(origin, depth, out);
    sample_ns_.fetch_add(elapsed_ns(t0), std::memory_order_relaxed);
  }
  Classification classify(VoxelBox box, int depth) const override {
    const auto t0 = std::chrono::steady_clock::now();
    const Classification c = inner_.classify(box, depth);
    classify_ns_.fetch_add(elapsed_ns(t0), std::memory_order_relaxed);
    return c;
  }
  Payload interior_payload() const override { return inner_.interior_payload(); }
  std::uint64_t sample_ns() const { return sample_ns_.load(); }
  std::uint64_t classify_ns() const { return classify_ns_.load(); }

 private:
  static std::uint64_t elapsed_ns(std::chrono::steady_clock::time_point t0) {
    return static_cast<std::uint64_t>(std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0).count());
  }
  const Generator& inner_;
  mutable std::atomic<std::uint64_t> sample_ns_{0}, classify_ns_{0};
};

// What a scene's generator costs: a build two levels coarser than the
// protocol's (its calls timed) gives ns per sample() and classify() call
// and the share of the builder's thread time spent in them (the rest is
// tree assembly).
Json generator_cost(const Generator& generator, int depth) {
  TimedGenerator timed(generator);
  const int coarser = std::max(1, depth - 2);
  BuildStats stats;
  auto svo = build(timed, {.depth = coarser}, &stats);
  if (!svo) return Json(nullptr);
  const double threads = tbb::this_task_arena::max_concurrency();
  const double per_sample = stats.sample_calls == 0 ? 0.0 : static_cast<double>(timed.sample_ns()) / static_cast<double>(stats.sample_calls);
  const double per_classify =
      stats.classify_calls == 0 ? 0.0 : static_cast<double>(timed.classify_ns()) / static_cast<double>(stats.classify_calls);
  const double share = static_cast<double>(timed.sample_ns() + timed.classify_ns()) / (stats.wall_ms * 1e6 * threads);
  std::printf("generator at depth %d: sample() %.0f ns a call (%llu calls), classify() %.0f ns (%llu calls); the calls take %.0f%% "
              "of the builder's thread time, tree assembly the rest\n",
              coarser, per_sample, static_cast<unsigned long long>(stats.sample_calls), per_classify,
              static_cast<unsigned long long>(stats.classify_calls), 100.0 * std::min(share, 1.0));
  return {{"depth", coarser}, {"sample_ns", per_sample}, {"classify_ns", per_classify}, {"sample_calls", stats.sample_calls},
          {"classify_calls", stats.classify_calls}, {"generator_share", share}, {"wall_ms", stats.wall_ms}};
}

// What the same tree took in format version 1 (two words a node; a block's
// header its mask words, at 512 also 8 prefix words), from its counts: the
// figure version 2 is measured against, side by side in one run.
std::uint64_t version1_bytes(const Svo& svo) {
  const LevelCounts counts = svo.level_counts();
  const std::uint64_t header = svo.bits() == 3 ? 24 : svo.bits() == 2 ? 2 : 1;
  std::uint64_t words = 0;
  for (std::size_t l = 1; l < counts.nodes.size(); ++l) words += counts.blocks[l] * header + 2 * counts.nodes[l];
  return 4 * words;
}

// One scene of the protocol, printed as it goes; its JSON record.
Result<Json> bench_scene(const BenchOptions& opt, const BenchScene& bs, Gpu& gpu, bool cpu) {
  bool mesh = editor::is_mesh_path(bs.name);
  auto t0 = std::chrono::steady_clock::now();
  auto source = editor::resolve_scene(bs.name, {});
  if (!source) return source.error();
  double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\n== %s, %u^3 (depth %d)%s%s\n", source->name.c_str(), 1u << bs.depth, bs.depth, bs.dag ? ", DAG" : "",
              mesh ? (", loaded in " + fixed(load_ms, 0) + " ms").c_str() : "");
  Json scene_json{{"scene", source->name}, {"depth", bs.depth}, {"dag", bs.dag}, {"load_ms", load_ms}, {"builds", Json::array()},
                  {"renders", Json::array()}};
  Table builds{{"branching", "made by", "ms", "peak heap", "peak RSS", "nodes", "bytes", "bytes/leaf", "bytes/surface", "v1 bytes",
                 "v1/v2", "shared blocks"},
               {}};
  std::uint64_t surface = 0;  // the same voxels at every branching: counted once (0: too many to count)
  Table renders{{"backend", "branching", "LOD", "beam", "ms", "Mrays/s", "rays", "iterations/pixel", "beam steps/pixel"}, {}};
  std::optional<Svo> b8;
  for (Branching b : {Branching::b8, Branching::b64, Branching::b512}) {
    // The generator builds branching 8; 64 and 512 are rebranched from
    // it (the bytes a build would write, without sampling again).
    BuildStats stats;
    bool built = b == Branching::b8;
    auto svo = built ? build(*source->generator, {.depth = bs.depth, .branching = b, .dag = bs.dag}, &stats)
                     : rebranch(*b8, {.branching = b, .dag = bs.dag}, &stats);
    if (!svo) return svo.error();
    const char* made_by = built ? "build" : "rebranch b8";
    if (built) surface = surface_voxels(*svo).value_or(0);
    std::uint64_t leaves = 0;
    for (std::uint64_t n : stats.leaves_per_level) leaves += n;
    const std::uint64_t v1 = version1_bytes(*svo);
    auto per = [&](std::uint64_t count) { return count == 0 ? 0.0 : static_cast<double>(stats.bytes) / static_cast<double>(count); };
    builds.rows.push_back({std::to_string(static_cast<int>(b)), made_by, fixed(stats.wall_ms, 0),
                           human_bytes(stats.peak_builder_bytes), human_bytes(stats.peak_rss_bytes),
                           std::to_string(stats.nodes), human_bytes(stats.bytes), fixed(per(leaves), 2), fixed(per(surface), 2),
                           human_bytes(v1), fixed(stats.bytes == 0 ? 0.0 : static_cast<double>(v1) / static_cast<double>(stats.bytes), 2),
                           std::to_string(stats.shared_blocks)});
    scene_json["builds"].push_back({{"branching", static_cast<int>(b)}, {"made_by", made_by}, {"wall_ms", stats.wall_ms},
                                    {"peak_builder_bytes", stats.peak_builder_bytes}, {"peak_rss_bytes", stats.peak_rss_bytes},
                                    {"nodes", stats.nodes}, {"bytes", stats.bytes}, {"leaves", leaves}, {"surface_voxels", surface},
                                    {"bytes_per_leaf", per(leaves)}, {"bytes_per_surface_voxel", per(surface)},
                                    {"version1_bytes", v1}, {"shared_blocks", stats.shared_blocks}});
    bool gpu_rows = gpu.renderer && upload_for_rows(gpu, *svo, scene_json["builds"].back());
    if (Status st = measure_renders(opt, *svo, gpu_rows ? &gpu : nullptr, cpu, mesh, renders, scene_json); !st) {
      return st.error();
    }
    if (built) b8 = std::move(*svo);
  }
  builds.print(stdout);
  scene_json["generator"] = generator_cost(*source->generator, bs.depth);
  std::printf("\n");
  renders.print(stdout);
  report_goal(scene_json, cpu ? "cpu" : "gpu");
  if (gpu.renderer && b8) {
    if (Status st = report_reprojection(opt, gpu, *b8, mesh, scene_json); !st) return st.error();
  }
  return scene_json;
}

int run_bench(const BenchOptions& opt) {
  constexpr std::string_view k_cmd = "bench";
  std::vector<BenchScene> scenes = protocol_scenes(opt);
  // What can fail is checked before minutes of measuring: the JSON file and every scene.
  if (Status s = check_outputs({{"--json", opt.json, {".json"}}}, {}); !s) return fail(k_cmd, s.error().message, k_exit_usage);
  for (const BenchScene& bs : scenes) {
    if (editor::is_mesh_path(bs.name)) {
      if (Status s = check_regular_file(bs.name); !s) return fail(k_cmd, s.error().message, k_exit_error);
    } else if (auto g = procgen::make_scene(bs.name); !g) {
      return fail(k_cmd, g.error().message, k_exit_error);  // an unknown scene: bad input, as for render and build
    }
  }
  Gpu gpu;
  if (opt.backend != "cpu") {
    gpu = make_gpu();
    if (!gpu.renderer) {
      if (opt.backend == "gpu") return fail(k_cmd, gpu.error, k_exit_error);
      std::fprintf(stderr, "octaray bench: no GPU backend (%s); CPU only\n", gpu.error.c_str());
    }
  }
  bool cpu = opt.backend != "gpu";
  auto started = std::chrono::steady_clock::now();
  int threads = static_cast<int>(std::thread::hardware_concurrency());
  std::printf("octaray bench: %dx%d, %d runs per figure (medians), %d path frames, %d CPU threads%s\n", opt.width,
              opt.height, opt.runs, opt.frames, threads, gpu.renderer ? "" : ", CPU only");
  Json out{{"width", opt.width}, {"height", opt.height}, {"runs", opt.runs}, {"frames", opt.frames},
           {"dag", opt.dag}, {"cpu_threads", threads}, {"scenes", Json::array()}};
  if (gpu.renderer) {
    // Timings compare only on the same GPU and driver.
    std::printf("gpu: %s, %s (%s)\n", gpu.context->renderer_name().c_str(), gpu.context->version().c_str(),
                gpu.context->platform().c_str());
    out["gpu"] = {{"renderer", gpu.context->renderer_name()}, {"version", gpu.context->version()},
                  {"platform", gpu.context->platform()}};
  }
  for (const BenchScene& bs : scenes) {
    auto scene = bench_scene(opt, bs, gpu, cpu);
    if (!scene) return fail(k_cmd, scene.error().message, k_exit_error);
    out["scenes"].push_back(std::move(*scene));
  }
  double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  out["total_s"] = total_s;
  if (Status s = write_file_atomic(opt.json, json_text(out)); !s) return fail(k_cmd, s.error().message, k_exit_error);
  std::printf("\nthe protocol took %.1f s; wrote %s\n", total_s, opt.json.c_str());
  return k_exit_ok;
}

}  // namespace

Command add_bench_command(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand("bench", "Run the benchmark protocol: builds, renders, reprojection; table and JSON");
  sub->add_option("scenes", opt->scenes, "Scenes to run (default: the protocol's list)");
  sub->add_option("--depth", opt->depth, "Build every scene at this depth instead of the protocol's")
      ->check(CLI::Range(1, OCTARAY_MAX_DEPTH));
  sub->add_option("--width", opt->width, "Image width")->check(CLI::Range(8, 8192))->capture_default_str();
  sub->add_option("--height", opt->height, "Image height")->check(CLI::Range(8, 8192))->capture_default_str();
  sub->add_option("--runs", opt->runs, "Runs per timing (the median is reported)")->check(CLI::Range(1, 100))->capture_default_str();
  sub->add_option("--frames", opt->frames, "Frames of the reprojection path")->check(CLI::Range(2, 10000))->capture_default_str();
  sub->add_option("--backend", opt->backend, "all, cpu or gpu")->check(CLI::IsMember({"all", "cpu", "gpu"}))->capture_default_str();
  sub->add_option("--json", opt->json, "Where to write the figures")->capture_default_str();
  sub->add_option("--models", opt->models, "Folder of the shared models (the dragon)")->capture_default_str();
  sub->add_flag("--quick", opt->quick, "Depth 7 at most: a smoke run of the protocol, not a measurement");
  sub->add_flag("--dag", opt->dag, "Build DAGs (identical blocks shared): the same renders in less memory");
  sub->add_flag("--streaming", opt->streaming, "Run the chunk-streaming fly-through instead (stream_bench.cpp)");
  sub->add_option("--stream-frames", opt->stream.frames, "Frames of the streaming flight (60 Hz)")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  sub->add_option("--budget-mib", opt->stream.budget_mib, "Streaming memory budget in MiB")
      ->check(CLI::Range(1, 1 << 20))->capture_default_str();
  sub->add_option("--stream-threads", opt->stream.threads, "Streaming worker threads")->check(CLI::Range(1, 64))->capture_default_str();
  sub->footer("Protocol: see the top of editor/cli/bench_command.cpp and the README's Benchmark section.");
  return {sub, [opt, sub] {
            if (!opt->streaming) return run_bench(*opt);
            for (const char* name : {"scenes", "--depth", "--runs", "--frames", "--models", "--quick", "--dag"}) {
              if (sub->count(name) > 0) {
                return fail("bench", std::string(name) + " is an option of the protocol, not of --streaming", k_exit_usage);
              }
            }
            if (Status s = check_outputs({{"--json", opt->json, {".json"}}}, {}); !s) {
              return fail("bench", s.error().message, k_exit_usage);
            }
            opt->stream.width = opt->width, opt->stream.height = opt->height;
            opt->stream.backend = opt->backend, opt->stream.json = opt->json;
            return run_stream_bench(opt->stream);
          }};
}

}  // namespace octaray::cli
