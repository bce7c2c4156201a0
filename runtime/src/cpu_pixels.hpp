// The CPU renderers' pixel loop: 16x16 tiles on oneTBB workers, each pixel
// independent of the others, so the image is the same for any thread count.
#pragma once

#include <chrono>
#include <cstdint>

#include <tbb/blocked_range2d.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "octaray/render.hpp"

namespace octaray {

// The checks every CPU frame makes before it allocates: threads 0..k_max_render_threads,
// and a colour and hit buffer within half the machine's physical memory
// (the caller keeps copies: an image to save, a history).
Status check_cpu_frame(const CpuRenderDesc& desc);

// What one pixel cast.
struct PixelCounts {
  std::uint64_t rays = 0, primary = 0, iterations = 0;
};

// Calls pixel(x, y) -> PixelCounts for every pixel of a width x height frame
// inside `arena`, and fills the counts, fractions and rates of `stats`
// (wall time from `start`).
template <class PixelFn>
void run_pixels(tbb::task_arena& arena, int width, int height, std::chrono::steady_clock::time_point start,
                PixelFn&& pixel, FrameStats& stats) {
  constexpr int k_tile = 16;
  tbb::combinable<PixelCounts> counts;
  arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range2d<int>(0, height, k_tile, 0, width, k_tile),
        [&](const tbb::blocked_range2d<int>& r) {
          PixelCounts& c = counts.local();
          for (int y = r.rows().begin(); y < r.rows().end(); ++y) {
            for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
              PixelCounts p = pixel(x, y);
              c.rays += p.rays, c.primary += p.primary, c.iterations += p.iterations;
            }
          }
        },
        tbb::simple_partitioner());
  });
  PixelCounts total = counts.combine([](PixelCounts a, PixelCounts b) {
    return PixelCounts{a.rays + b.rays, a.primary + b.primary, a.iterations + b.iterations};
  });
  double pixels = static_cast<double>(width) * static_cast<double>(height);
  stats.rays_cast = total.rays;
  stats.primary_rays = total.primary;
  stats.total_iterations = total.iterations;
  stats.recast_fraction = static_cast<double>(total.primary) / pixels;
  stats.mean_iterations = total.primary ? static_cast<double>(total.iterations) / static_cast<double>(total.primary) : 0.0;
  stats.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  stats.mrays_per_s = stats.wall_ms > 0.0 ? static_cast<double>(total.rays) / (stats.wall_ms * 1000.0) : 0.0;
}

}  // namespace octaray
