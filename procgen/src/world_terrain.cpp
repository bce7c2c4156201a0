// The unbounded terrain: ground H(x, z) = base + sum of value-noise octaves;
// a voxel is solid where its centre is below the ground of its column.
// sample() gives the column's normal from central differences of H, and an
// interior payload (hidden) where all six neighbours are solid too; classify()
// bounds H over a box's columns (value_noise_range per octave), so a box
// wholly above the highest ground is empty and one wholly buried (one voxel
// of margin) is uniform interior.
#include "octaray/procgen/world_terrain.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <glm/geometric.hpp>

#include "interval.hpp"
#include "value_noise.hpp"

namespace octaray::procgen {
namespace {

constexpr int k_max_octaves = 12;
constexpr double k_rounding = 1e-9;

class WorldTerrain : public WorldField {
 public:
  explicit WorldTerrain(const WorldTerrainDesc& d) : d_(d) {
    double total = 0.0;
    for (int i = 0; i < d_.octaves; ++i) total += std::pow(0.5, i);
    for (int i = 0; i < d_.octaves; ++i) {
      Octave& o = octaves_[static_cast<std::size_t>(i)];
      o.frequency = std::pow(2.0, i) / d_.feature;
      o.amplitude = d_.height * std::pow(0.5, i) / total;
      o.offset = glm::dvec2(0.317, 0.731) * static_cast<double>(i * 7 + 3);
      o.seed = derive_seed(d_.seed, static_cast<std::uint32_t>(i));
    }
  }

  Payload sample(glm::ivec3 v) const override {
    double x = v.x + 0.5, z = v.z + 0.5, y = v.y + 0.5;
    double h = ground({x, z});
    if (!(y < h)) return k_empty;
    double hx0 = ground({x - 1.0, z}), hx1 = ground({x + 1.0, z});
    double hz0 = ground({x, z - 1.0}), hz1 = ground({x, z + 1.0});
    if (y + 1.0 < std::min({h, hx0, hx1, hz0, hz1})) return make_interior_payload(k_rock);
    glm::vec3 n = glm::normalize(glm::vec3(static_cast<float>(-(hx1 - hx0) * 0.5), 1.0f, static_cast<float>(-(hz1 - hz0) * 0.5)));
    float level = static_cast<float>(std::clamp((y - (d_.base - d_.height)) / (2.0 * d_.height), 0.0, 1.0));
    glm::vec3 grass = glm::mix(glm::vec3(0.18f, 0.42f, 0.12f), glm::vec3(0.45f, 0.45f, 0.2f), level);
    glm::vec3 color = glm::mix(grass, k_rock, 1.0f - glm::smoothstep(0.55f, 0.85f, n.y));
    color = glm::mix(color, glm::vec3(0.93f, 0.94f, 0.96f), glm::smoothstep(0.72f, 0.8f, level) * glm::smoothstep(0.6f, 0.8f, n.y));
    return make_payload(color, n);
  }

  Classification classify(glm::ivec3 origin, int log2_size) const override {
    double size = std::ldexp(1.0, log2_size);
    double y_lo = origin.y + 0.5, y_hi = origin.y + size - 0.5;  // voxel centres
    // The columns of the box and their face neighbours.
    Interval g = ground_range({origin.x - 0.5, origin.z - 0.5}, {origin.x + size + 0.5, origin.z + size + 0.5});
    if (y_lo >= g.hi) return {Coverage::empty, k_empty};
    if (y_hi + 1.0 < g.lo) return {Coverage::uniform, make_interior_payload(k_rock)};
    return {};
  }

 private:
  struct Octave {
    double frequency = 0.0, amplitude = 0.0;
    glm::dvec2 offset{0.0};
    std::uint32_t seed = 0;
  };
  static constexpr glm::vec3 k_rock{0.42f, 0.4f, 0.38f};

  double ground(glm::dvec2 xz) const {
    double sum = d_.base;
    for (int i = 0; i < d_.octaves; ++i) {
      const Octave& o = octaves_[static_cast<std::size_t>(i)];
      sum += o.amplitude * value_noise(xz * o.frequency + o.offset, o.seed);
    }
    return sum;
  }

  Interval ground_range(glm::dvec2 lo, glm::dvec2 hi) const {
    Interval sum{d_.base, d_.base};
    for (int i = 0; i < d_.octaves; ++i) {
      const Octave& o = octaves_[static_cast<std::size_t>(i)];
      sum = sum + o.amplitude * value_noise_range(lo * o.frequency + o.offset, hi * o.frequency + o.offset, o.seed);
    }
    return widen(sum, k_rounding * (1.0 + std::abs(sum.lo) + std::abs(sum.hi)));
  }

  WorldTerrainDesc d_;
  std::array<Octave, k_max_octaves> octaves_{};
};

}  // namespace

Result<std::unique_ptr<WorldField>> make_world_terrain(const WorldTerrainDesc& d) {
  if (d.octaves < 1 || d.octaves > k_max_octaves) return Error{"world terrain: octaves must be in 1..12"};
  if (!(d.feature >= 4.0 && d.feature <= 1.0e7)) return Error{"world terrain: feature must be in 4..1e7 voxels"};
  if (!(d.height >= 0.0 && d.height <= 1.0e6)) return Error{"world terrain: height must be in 0..1e6 voxels"};
  if (!std::isfinite(d.base) || std::abs(d.base) > 1.0e8) return Error{"world terrain: base must be finite (|base| <= 1e8)"};
  return std::unique_ptr<WorldField>(std::make_unique<WorldTerrain>(d));
}

}  // namespace octaray::procgen
