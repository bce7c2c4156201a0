// Pixel-by-pixel comparison of a GPU frame with the CPU reference, and the
// random cameras both render.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <glm/geometric.hpp>

#include "octaray/camera.hpp"
#include "octaray/render.hpp"

namespace octaray::test {

struct HitDiff {
  std::size_t compared = 0;   // pixels
  std::size_t differing = 0;  // pixels where any field differs
  std::string first;          // the first difference, in words
  float max_color_error = 0.0f;  // largest |gpu - cpu| over colour channels
};

inline bool same_hit(const PixelHit& a, const PixelHit& b) {
  // t and depth exactly: +inf on both sides for a miss.
  return a.hit == b.hit && a.payload == b.payload && a.t == b.t && a.depth == b.depth &&
         a.node_origin == b.node_origin && a.level == b.level && a.iterations == b.iterations &&
         a.instance == b.instance;
}

inline std::string describe(const PixelHit& h) {
  std::ostringstream s;
  s << (h.hit ? "hit" : "miss") << " payload " << h.payload << " t " << h.t << " depth " << h.depth << " node ("
    << h.node_origin.x << "," << h.node_origin.y << "," << h.node_origin.z << ") level " << h.level << " iterations "
    << h.iterations << " instance " << h.instance;
  return s.str();
}

inline void compare_hits(const CpuFrame& cpu, const std::vector<PixelHit>& gpu, HitDiff& diff) {
  for (std::size_t i = 0; i < cpu.hits.size() && i < gpu.size(); ++i) {
    diff.compared += 1;
    if (same_hit(cpu.hits[i], gpu[i])) continue;
    if (diff.differing++ == 0) {
      std::size_t w = static_cast<std::size_t>(cpu.width);
      std::ostringstream s;
      s << "pixel (" << i % w << "," << i / w << "): cpu " << describe(cpu.hits[i]) << " | gpu " << describe(gpu[i]);
      diff.first = s.str();
    }
  }
  if (gpu.size() != cpu.hits.size()) diff.differing += 1, diff.first = "different pixel counts";
}

inline void compare_colors(const CpuFrame& cpu, const std::vector<glm::vec3>& gpu, HitDiff& diff) {
  for (std::size_t i = 0; i < cpu.color.size() && i < gpu.size(); ++i) {
    for (int c = 0; c < 3; ++c) diff.max_color_error = std::max(diff.max_color_error, std::abs(gpu[i][c] - cpu.color[i][c]));
  }
}

// Cameras of three kinds, round robin: outside the unit volume looking at a
// point inside it; inside it, in any direction; axis-aligned (rays with
// zero direction components).
inline std::vector<Camera> random_cameras(std::uint32_t seed, int count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  auto unit = [&] {
    glm::vec3 v;
    do v = glm::vec3(u(rng), u(rng), u(rng)) * 2.0f - 1.0f;
    while (glm::dot(v, v) > 1.0f || glm::dot(v, v) < 1e-4f);
    return glm::normalize(v);
  };
  std::vector<Camera> out;
  for (int i = 0; i < count; ++i) {
    glm::vec3 inside(0.2f + 0.6f * u(rng), 0.2f + 0.6f * u(rng), 0.2f + 0.6f * u(rng));
    if (i % 3 == 0) {
      out.push_back(look_at(glm::vec3(0.5f) + unit() * (0.9f + 1.3f * u(rng)), inside, 30.0f + 40.0f * u(rng)));
    } else if (i % 3 == 1) {
      out.push_back(look_at(inside, inside + unit(), 60.0f));
    } else {
      glm::vec3 p(inside.x, inside.y, 1.6f + u(rng));
      out.push_back(look_at(p, glm::vec3(p.x, p.y, 0.0f), 50.0f));
    }
  }
  return out;
}

}  // namespace octaray::test
