// The streaming benchmark (protocol in the README's Benchmark section): a
// camera flies at 6 world units (chunk edges) per second of simulated time,
// 60 frames a second, at height 1.5 over the default world terrain (mean
// ground 0, relief +-1.5 units), gently weaving; each frame runs
// ChunkStreamer::update() and renders the World (GPU: render + finish, so
// the frame time includes the GPU's; CPU: render_cpu). The frames run back
// to back. Reports chunks built per second of wall time, frame times (mean,
// 99th percentile, worst), peak resident bytes against the budget, and the
// largest upload.
#include "stream_bench.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "cli_support.hpp"
#include "commands.hpp"
#include "octaray/atomic_file.hpp"
#include "octaray/gl/headless_context.hpp"
#include "octaray/gl/renderer.hpp"
#include "octaray/procgen/world_terrain.hpp"
#include "octaray/streaming.hpp"

namespace octaray::cli {
namespace {

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  std::size_t i = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
  return v[std::min(i, v.size() - 1)];
}

}  // namespace

int run_stream_bench(const StreamBenchOptions& opt) {
  constexpr std::string_view k_cmd = "bench --streaming";
  auto field = procgen::make_world_terrain({});
  if (!field) return fail(k_cmd, field.error().message, k_exit_error);
  StreamingDesc desc;
  desc.field = std::shared_ptr<const WorldField>(std::move(*field));
  desc.chunk_y_min = -2, desc.chunk_y_max = 2;
  desc.memory_budget_bytes = opt.budget_mib << 20;
  desc.threads = opt.threads;
  World world;
  auto streamer = ChunkStreamer::create(world, desc);
  if (!streamer) return fail(k_cmd, streamer.error().message, k_exit_error);

  std::unique_ptr<gl::HeadlessContext> context;
  std::unique_ptr<gl::Renderer> renderer;
  if (opt.backend != "cpu") {
    auto c = gl::HeadlessContext::create();
    auto r = c ? gl::Renderer::create({}) : Result<std::unique_ptr<gl::Renderer>>(c.error());
    if (c && r) {
      context = std::move(*c);
      renderer = std::move(*r);
    } else if (opt.backend == "gpu") {
      return fail(k_cmd, (c ? r.error() : c.error()).message, k_exit_error);
    }
  }
  const char* backend = renderer ? "gpu" : "cpu";
  std::printf("octaray bench --streaming: %d frames at 60 Hz, %dx%d on the %s%s, budget %s, %d streaming threads\n",
              opt.frames, opt.width, opt.height, backend, renderer ? (" (" + context->renderer_name() + ")").c_str() : "",
              human_bytes(desc.memory_budget_bytes).c_str(), opt.threads);

  RenderSettings settings;
  settings.shadows = false;
  std::vector<double> frame_ms;
  frame_ms.reserve(static_cast<std::size_t>(opt.frames));
  std::uint64_t max_upload = 0, peak_gpu = 0;
  double iterations = 0.0;  // per pixel, summed over frames
  auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < opt.frames; ++i) {
    float t = static_cast<float>(i) / 60.0f;
    glm::vec3 eye{6.0f * t, 1.5f, 3.0f * std::sin(0.25f * t)};
    Camera camera = look_at(eye, eye + glm::vec3(1.0f, -0.35f, 0.3f * std::cos(0.25f * t)));
    camera.far_plane = 40.0f;
    auto f0 = std::chrono::steady_clock::now();
    (*streamer)->update(eye);
    if (renderer) {
      if (Status s = renderer->render(world, camera, settings, opt.width, opt.height); !s) {
        return fail(k_cmd, s.error().message, k_exit_error);
      }
      renderer->finish();
      gl::RendererStats st = renderer->stats();
      max_upload = std::max(max_upload, st.upload_bytes);
      peak_gpu = std::max(peak_gpu, st.world_node_bytes);
      iterations += static_cast<double>(st.frame.total_iterations) / (static_cast<double>(opt.width) * opt.height);
    } else {
      auto frame = render_cpu(world, camera, settings, {.width = opt.width, .height = opt.height});
      if (!frame) return fail(k_cmd, frame.error().message, k_exit_error);
      iterations += static_cast<double>(frame->stats.total_iterations) / (static_cast<double>(opt.width) * opt.height);
    }
    frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - f0).count());
  }
  double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  StreamingStats st = (*streamer)->stats();
  double mean = 0.0;
  for (double ms : frame_ms) mean += ms / static_cast<double>(frame_ms.size());
  double p99 = percentile(frame_ms, 0.99), worst = percentile(frame_ms, 1.0);
  std::printf("chunks: %llu built in %.1f s of wall time (%.1f per second; %.0f ms of worker time), %u resident (%u drawn), "
              "%u building, %u queued at the end, %llu evicted, %llu refused\n",
              static_cast<unsigned long long>(st.built), wall_s, static_cast<double>(st.built) / wall_s, st.build_ms,
              st.resident, st.drawn, st.building, st.queued, static_cast<unsigned long long>(st.evicted),
              static_cast<unsigned long long>(st.refused));
  std::printf("frame ms: mean %.2f, 99th percentile %.2f, worst %.2f; %.1f iterations per pixel (all instances traced)\n",
              mean, p99, worst, iterations / static_cast<double>(opt.frames));
  std::printf("memory: peak resident %s of a %s budget", human_bytes(st.peak_resident_bytes).c_str(),
              human_bytes(desc.memory_budget_bytes).c_str());
  if (renderer) {
    std::printf("; GPU pool peak %s, largest upload in one frame %s", human_bytes(peak_gpu).c_str(),
                human_bytes(max_upload).c_str());
  }
  std::printf("\n");
  Json out{{"streaming",
            {{"backend", backend}, {"frames", opt.frames}, {"width", opt.width}, {"height", opt.height},
             {"threads", opt.threads}, {"budget_bytes", desc.memory_budget_bytes},
             {"wall_s", wall_s}, {"flight_s", static_cast<double>(opt.frames) / 60.0},
             {"chunks_built", st.built}, {"chunks_per_s", static_cast<double>(st.built) / wall_s},
             {"build_ms", st.build_ms}, {"resident", st.resident}, {"drawn", st.drawn}, {"evicted", st.evicted},
             {"refused", st.refused}, {"frame_ms_mean", mean}, {"frame_ms_p99", p99}, {"frame_ms_worst", worst},
             {"iterations_per_pixel", iterations / static_cast<double>(opt.frames)},
             {"peak_resident_bytes", st.peak_resident_bytes}, {"gpu_pool_peak_bytes", peak_gpu},
             {"max_upload_bytes", max_upload}}}};
  if (Status s = write_file_atomic(opt.json, json_text(out)); !s) return fail(k_cmd, s.error().message, k_exit_error);
  std::printf("wrote %s\n", opt.json.c_str());
  return k_exit_ok;
}

}  // namespace octaray::cli
