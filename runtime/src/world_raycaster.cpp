// The CPU reference for a World: the shared world pixel (shaders/world.glsl)
// over the draw list make_world_draw() builds, as world_raycast.comp runs it.
#include "cpu_pixels.hpp"
#include "world_draw.hpp"

namespace octaray {

Result<CpuFrame> render_cpu(const World& world, const Camera& camera, const RenderSettings& settings,
                            const CpuRenderDesc& desc) {
  if (Status s = check_cpu_frame(desc); !s) return s.error();
  auto start = std::chrono::steady_clock::now();
  WorldDraw draw;
  if (Status s = make_world_draw(world, camera, settings, desc.width, desc.height, draw); !s) return s.error();
  std::vector<shader::NodeBuf> nodes;
  nodes.reserve(draw.entries.size());
  for (const WorldDraw::Entry& e : draw.entries) {
    std::span<const std::uint32_t> w = e.volume->svo.words();
    nodes.push_back({w.data(), static_cast<std::uint32_t>(w.size())});
  }
  shader::WorldBuf buf{draw.params.data(), nodes.data(), draw.tiles.data(), draw.culls.data()};
  int count = static_cast<int>(draw.params.size());

  CpuFrame frame;
  frame.width = desc.width, frame.height = desc.height;
  std::size_t pixels = static_cast<std::size_t>(desc.width) * static_cast<std::size_t>(desc.height);
  frame.color.resize(pixels);
  frame.hits.resize(pixels);
  tbb::task_arena arena(desc.threads > 0 ? desc.threads : tbb::this_task_arena::max_concurrency());
  run_pixels(arena, desc.width, desc.height, start, [&](int x, int y) {
    shader::WorldPixel px = shader::world_render_pixel(buf, count, draw.world.params, {x, y});
    std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(desc.width) + static_cast<std::size_t>(x);
    frame.color[i] = px.color;
    const FrameSetup& setup = px.draw >= 0 ? draw.entries[static_cast<std::size_t>(px.draw)].setup : draw.world;
    frame.hits[i] = make_pixel_hit(setup, px.hit, px.ray, x, y);
    if (px.draw >= 0) frame.hits[i].instance = draw.params[static_cast<std::size_t>(px.draw)].nodes.z;
    return PixelCounts{static_cast<std::uint64_t>(px.rays), px.rays > 0 ? 1u : 0u,
                       static_cast<std::uint64_t>(px.iterations)};
  }, frame.stats);
  return frame;
}

}  // namespace octaray
