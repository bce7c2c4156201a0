// The CPU reference raycaster: the shared beam pre-pass (shaders/beam.glsl)
// and traversal (shaders/traverse.glsl) run over tiles on oneTBB workers. Each pixel depends only on its own
// ray, so the image is the same for any thread count.
#include <chrono>
#include <cmath>

#include "cpu_pixels.hpp"
#include "frame_params.hpp"
#include "octaray/render.hpp"
#include "physical_memory.hpp"

namespace octaray {
namespace {

}  // namespace

Result<RenderMode> render_mode_from_string(std::string_view name) {
  for (RenderMode m : {RenderMode::shaded, RenderMode::normals, RenderMode::iterations, RenderMode::depth, RenderMode::lod}) {
    if (name == to_string(m)) return m;
  }
  return Error{"unknown render mode '" + printable(name) + "' (shaded, normals, iterations, depth, lod)"};
}

std::string_view to_string(RenderMode mode) {
  switch (mode) {
    case RenderMode::shaded: return "shaded";
    case RenderMode::normals: return "normals";
    case RenderMode::iterations: return "iterations";
    case RenderMode::depth: return "depth";
    case RenderMode::lod: return "lod";
  }
  return "?";
}

Status check_settings(const RenderSettings& s) {
  auto finite3 = [](glm::vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
  if (!(s.lod_bias >= 0.0f && s.lod_bias <= 64.0f)) return Error{"lod_bias must be in 0..64"};
  if (s.max_iterations < 1 || s.max_iterations > (1 << 20)) return Error{"max_iterations must be in 1..1048576"};
  if (!finite3(s.sun_direction) || glm::dot(s.sun_direction, s.sun_direction) < 1e-12f) {
    return Error{"sun_direction must be a finite non-zero vector"};
  }
  if (!finite3(s.sun_color) || !finite3(s.ambient)) return Error{"sun_color and ambient must be finite"};
  if (!(s.roughness >= 0.05f && s.roughness <= 1.0f)) return Error{"roughness must be in 0.05..1"};
  if (!(s.exposure > 0.0f && std::isfinite(s.exposure))) return Error{"exposure must be positive"};
  if (s.beam_tile < 1 || s.beam_tile > 64) return Error{"beam_tile must be in 1..64"};
  if (s.refresh_period < 0 || s.refresh_period > 1000000) return Error{"refresh_period must be in 0..1000000"};
  if (!(s.depth_tolerance > 0.0f && s.depth_tolerance <= 1.0f)) return Error{"depth_tolerance must be in (0, 1]"};
  if (static_cast<int>(s.mode) < 0 || static_cast<int>(s.mode) > OCTARAY_MODE_LOD) return Error{"unknown render mode"};
  return {};
}

Status check_cpu_frame(const CpuRenderDesc& desc) {
  if (desc.threads < 0 || desc.threads > k_max_render_threads) {
    return Error{"threads must be 0.." + std::to_string(k_max_render_threads) + " (got " + std::to_string(desc.threads) + ")"};
  }
  std::uint64_t pixels = static_cast<std::uint64_t>(std::max(desc.width, 0)) * static_cast<std::uint64_t>(std::max(desc.height, 0));
  std::uint64_t bytes = pixels * (sizeof(glm::vec3) + sizeof(PixelHit));
  std::uint64_t physical = physical_memory_bytes();
  if (physical > 0 && bytes > physical / 2) {
    return Error{"a " + std::to_string(desc.width) + "x" + std::to_string(desc.height) + " CPU frame needs " +
                 std::to_string(bytes >> 20) + " MiB, more than half this machine's " + std::to_string(physical >> 20) + " MiB"};
  }
  return {};
}

Result<CpuFrame> render_cpu(const Svo& svo, const Camera& camera, const RenderSettings& settings,
                            const CpuRenderDesc& desc, const VolumeTransform& transform) {
  auto setup = make_frame_setup(svo.header(), camera, settings, desc.width, desc.height, transform);
  if (!setup) return setup.error();
  if (Status s = check_cpu_frame(desc); !s) return s.error();
  auto start = std::chrono::steady_clock::now();

  CpuFrame frame;
  frame.width = desc.width, frame.height = desc.height;
  std::size_t pixels = static_cast<std::size_t>(desc.width) * static_cast<std::size_t>(desc.height);
  frame.color.resize(pixels);
  frame.hits.resize(pixels);
  const shader::FrameParams& f = setup->params;
  shader::NodeBuf buf{svo.words().data(), static_cast<std::uint32_t>(svo.words().size())};
  int threads = desc.threads > 0 ? desc.threads : tbb::this_task_arena::max_concurrency();
  tbb::task_arena arena(threads);

  // The beam pre-pass: one start depth per beam tile.
  int beam = f.svo_grid.z;
  int tiles_x = beam > 0 ? (desc.width + beam - 1) / beam : 0;
  int tiles_y = beam > 0 ? (desc.height + beam - 1) / beam : 0;
  struct BeamTile {
    float t_start;
    shader::TraceStart start;
  };
  std::vector<BeamTile> beam_tiles(static_cast<std::size_t>(tiles_x) * static_cast<std::size_t>(tiles_y));
  tbb::combinable<std::uint64_t> beam_steps;
  if (beam > 0) {
    shader::SvoInfo info = shader::frame_svo(f);
    arena.execute([&] {
      tbb::parallel_for(0, tiles_y, [&](int ty) {
        for (int tx = 0; tx < tiles_x; ++tx) {
          glm::ivec2 lo{tx * beam, ty * beam};
          glm::ivec2 hi = glm::min(lo + beam, glm::ivec2(desc.width, desc.height));
          shader::BeamFrustum b = shader::beam_frustum(f, lo, hi);
          shader::BeamResult r = shader::beam_trace(buf, info, b, f.svo_grid.w);
          beam_tiles[static_cast<std::size_t>(ty) * static_cast<std::size_t>(tiles_x) + static_cast<std::size_t>(tx)] = {
              r.t_start, shader::beam_start_node(buf, info, b, r.t_start)};
          beam_steps.local() += static_cast<std::uint64_t>(r.steps);
        }
      });
    });
  }

  run_pixels(arena, desc.width, desc.height, start, [&](int x, int y) {
    shader::TraceStart root{};
    const BeamTile* tile = beam > 0 ? &beam_tiles[static_cast<std::size_t>(y / beam) * static_cast<std::size_t>(tiles_x) +
                                                  static_cast<std::size_t>(x / beam)]
                                    : nullptr;
    shader::PixelResult px =
        shader::shade_render_pixel(buf, f, {x, y}, tile ? tile->t_start : f.cam_origin.w, tile ? tile->start : root);
    std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(desc.width) + static_cast<std::size_t>(x);
    frame.color[i] = px.color;
    frame.hits[i] = make_pixel_hit(*setup, px.hit, px.ray, x, y);
    // primary 0: a miss the beam pre-pass proved
    return PixelCounts{static_cast<std::uint64_t>(px.rays), px.rays > 0 ? 1u : 0u, static_cast<std::uint64_t>(px.hit.iterations)};
  }, frame.stats);
  frame.stats.beam_steps = beam_steps.combine([](std::uint64_t a, std::uint64_t b) { return a + b; });
  return frame;
}

}  // namespace octaray
