// The "terrain" scene: an fBm heightfield (plain or ridged) with noise caves.
//
// field = max(y - H(x, z), cave(p)), solid where <= 0 (y is up).
//  - H is base + height * fBm, fBm a normalised sum of value-noise octaves.
//    It is not a distance, and its Lipschitz constant grows with every
//    octave, so bound() does not use one: each octave's range over the box
//    is the tighter of its slope bound and its amplitude (see value_noise),
//    which keeps the fine octaves from spoiling the bound of large boxes.
//  - cave(p) > 0 inside tunnels where two 3D noises are both near zero (the
//    intersection of two noise sheets is a tube). It is scaled by the noise
//    slope bound, so it is 1-Lipschitz.
// hidden_below() uses the bound on any one partial derivative of the field:
// face neighbours are one voxel away along one axis.
#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>

#include "field_generator.hpp"
#include "scene_entry.hpp"
#include "value_noise.hpp"

namespace octaray::procgen {
namespace {

constexpr int k_max_octaves = 12;
constexpr double k_gain = 0.5;        // amplitude ratio of successive octaves
constexpr double k_lacunarity = 2.0;  // frequency ratio of successive octaves
constexpr double k_rounding = 1e-10;  // covers the sums of O(1) noise values

struct TerrainParams {
  std::uint32_t seed = 1;
  int octaves = 7;
  double frequency = 2.0;  // features across the volume, first octave
  double height = 0.4;     // relief: H spans base +- height
  double base = 0.3;
  bool ridged = false;
  double caves = 0.4;  // 0 = none, 1 = wide tunnels
  double cave_frequency = 5.0;
  double snow_line = 0.62;  // fraction of the relief range
};

struct TerrainPalette {
  glm::vec3 grass{0.18f, 0.42f, 0.12f};
  glm::vec3 dry_grass{0.45f, 0.45f, 0.2f};
  glm::vec3 rock{0.42f, 0.4f, 0.38f};
  glm::vec3 snow{0.93f, 0.94f, 0.96f};
  glm::vec3 dirt{0.36f, 0.26f, 0.17f};
  glm::vec3 dark_dirt{0.25f, 0.18f, 0.12f};
};

struct Octave {
  double frequency;
  double amplitude;
  glm::dvec2 offset;  // decorrelates the octaves' lattices
  std::uint32_t seed;
};

class TerrainField {
 public:
  explicit TerrainField(const TerrainParams& p) : p_(p) {
    double total = 0.0;
    for (int i = 0; i < p_.octaves; ++i) total += std::pow(k_gain, i);
    // Ridged octaves are 2(1-|n|)^2 - 1, whose slope is up to 4 times n's.
    const double shape_slope = p_.ridged ? 4.0 : 1.0;
    double axis_slope = 0.0;
    for (int i = 0; i < p_.octaves; ++i) {
      Octave& o = octaves_[static_cast<std::size_t>(i)];
      o.frequency = p_.frequency * std::pow(k_lacunarity, i);
      o.amplitude = p_.height * std::pow(k_gain, i) / total;
      o.offset = glm::dvec2(0.317, 0.731) * static_cast<double>(i * 7 + 3);
      o.seed = derive_seed(p_.seed, static_cast<std::uint32_t>(i));
      axis_slope += o.amplitude * o.frequency * k_noise_axis_slope * shape_slope;
    }
    axis_slope_ = std::max(1.0, axis_slope);  // d/dy of y - H is 1
    tunnel_width_ = 0.25 * p_.caves;
    cave_scale_ = 1.0 / (p_.cave_frequency * k_noise_slope_3d);
    cave_seeds_ = {derive_seed(p_.seed, 100), derive_seed(p_.seed, 101)};
  }

  FieldSample eval(glm::dvec3 p) const { return at_ground(p, ground_height({p.x, p.z})); }

  // A vertical neighbour stands on the centre's ground.
  FieldSample eval_neighbour(glm::dvec3 q, int axis, const FieldSample& centre) const {
    return axis == 1 ? at_ground(q, centre.extra) : eval(q);
  }

  FieldBound bound(const Box3& box) const {
    const Interval ground = ground_range({box.lo.x, box.lo.z}, {box.hi.x, box.hi.z});
    Interval value{box.lo.y - ground.hi, box.hi.y - ground.lo};
    if (tunnel_width_ > 0.0) value = max(value, cave_range(box));
    return {widen(value, k_rounding), 0};
  }

  double hidden_below(double h) const { return -axis_slope_ * h; }

  glm::vec3 surface_color(glm::dvec3 p, const FieldSample& s, glm::vec3 normal) const;
  glm::vec3 interior_color(int) const { return palette_.dirt; }
  int material_count() const { return 1; }

 private:
  // Above ground the caves cannot change the sign, so they are skipped there
  // (the value is then y - H, not the max; bound()'s signs hold for both).
  FieldSample at_ground(glm::dvec3 p, double ground) const {
    double value = p.y - ground;
    if (value <= 0.0 && tunnel_width_ > 0.0) value = std::max(value, cave(p));
    return {value, 0, ground};
  }

  // Ridged octaves fold the noise at 0 into crests: 2 (1 - |n|)^2 - 1.
  double shape(double n) const {
    if (!p_.ridged) return n;
    const double fold = 1.0 - std::abs(n);
    return 2.0 * fold * fold - 1.0;
  }

  Interval shape_range(Interval n) const {
    if (!p_.ridged) return n;
    const Interval t = abs(n);  // 2(1-t)^2 - 1 falls as t rises in [0, 1]
    return {shape(std::min(t.hi, 1.0)), shape(t.lo)};
  }

  double ground_height(glm::dvec2 xz) const {
    double sum = p_.base;
    for (int i = 0; i < p_.octaves; ++i) {
      const Octave& o = octaves_[static_cast<std::size_t>(i)];
      sum += o.amplitude * shape(value_noise(xz * o.frequency + o.offset, o.seed));
    }
    return sum;
  }

  Interval ground_range(glm::dvec2 lo, glm::dvec2 hi) const {
    Interval sum{p_.base, p_.base};
    for (int i = 0; i < p_.octaves; ++i) {
      const Octave& o = octaves_[static_cast<std::size_t>(i)];
      const Interval n =
          value_noise_range(lo * o.frequency + o.offset, hi * o.frequency + o.offset, o.seed);
      sum = sum + o.amplitude * shape_range(n);
    }
    return sum;
  }

  // The second noise is shifted so the two sheets cross instead of coincide.
  static constexpr glm::dvec3 k_cave_shift{17.3, 5.9, 11.1};

  double cave(glm::dvec3 p) const {
    const glm::dvec3 q = p * p_.cave_frequency;
    const double a = std::abs(value_noise(q, cave_seeds_[0]));
    const double b = std::abs(value_noise(q + k_cave_shift, cave_seeds_[1]));
    return (tunnel_width_ - std::max(a, b)) * cave_scale_;
  }

  Interval cave_range(const Box3& box) const {
    const glm::dvec3 lo = box.lo * p_.cave_frequency;
    const glm::dvec3 hi = box.hi * p_.cave_frequency;
    const Interval a = abs(value_noise_range(lo, hi, cave_seeds_[0]));
    const Interval b = abs(value_noise_range(lo + k_cave_shift, hi + k_cave_shift, cave_seeds_[1]));
    const Interval widest = max(a, b);
    return cave_scale_ * Interval{tunnel_width_ - widest.hi, tunnel_width_ - widest.lo};
  }

  TerrainParams p_;
  TerrainPalette palette_;
  std::array<Octave, k_max_octaves> octaves_{};
  double axis_slope_ = 1.0;
  double tunnel_width_ = 0.0;
  double cave_scale_ = 1.0;
  std::array<std::uint32_t, 2> cave_seeds_{};
};

// Grass on gentle slopes, dry grass higher up, rock on steep faces, snow
// above the snow line; banded dirt on cave walls and cut faces. The blends
// are smooth, so per-voxel normal noise does not speckle the colours.
glm::vec3 TerrainField::surface_color(glm::dvec3 p, const FieldSample& s, glm::vec3 normal) const {
  const double below = s.extra - p.y;  // depth under the ground surface
  if (below > 0.01) {
    const float band = static_cast<float>(0.5 + 0.5 * std::sin(p.y * 90.0));
    return glm::mix(palette_.dirt, palette_.dark_dirt, band);
  }
  const double span = std::max(2.0 * p_.height, 1e-6);
  const float level =
      static_cast<float>(std::clamp((p.y - (p_.base - p_.height)) / span, 0.0, 1.0));
  const float snow_line = static_cast<float>(p_.snow_line);
  glm::vec3 color =
      glm::mix(palette_.grass, palette_.dry_grass, glm::smoothstep(0.3f, 0.8f, level));
  color = glm::mix(color, palette_.rock, 1.0f - glm::smoothstep(0.45f, 0.8f, normal.y));
  const float snow = glm::smoothstep(snow_line - 0.04f, snow_line + 0.04f, level) *
                     glm::smoothstep(0.5f, 0.75f, normal.y);
  return glm::mix(color, palette_.snow, snow);
}

std::unique_ptr<Generator> make_terrain(const Params& params) {
  TerrainParams p;
  p.seed = static_cast<std::uint32_t>(read_integer(params, "seed"));
  p.octaves = read_integer(params, "octaves");
  p.frequency = read_real(params, "frequency");
  p.height = read_real(params, "height");
  p.base = read_real(params, "base");
  p.ridged = read_boolean(params, "ridged");
  p.caves = read_real(params, "caves");
  p.cave_frequency = read_real(params, "cave_frequency");
  p.snow_line = read_real(params, "snow_line");
  return std::make_unique<FieldGenerator<TerrainField>>(TerrainField(p));
}

}  // namespace

SceneEntry terrain_scene() {
  const TerrainParams d;
  return {
      {"terrain",
       "Seeded fBm heightfield (value noise, optionally ridged) with noise caves.",
       {
           integer_param("seed", 0, 16777215, static_cast<int>(d.seed), "Random seed"),
           integer_param("octaves", 1, k_max_octaves, d.octaves, "Noise octaves (detail levels)"),
           real_param("frequency", 0.5f, 16.0f, float(d.frequency),
                      "Hills across the volume (first octave)"),
           real_param("height", 0.0f, 0.5f, float(d.height), "Relief: ground spans base +- height"),
           real_param("base", 0.0f, 1.0f, float(d.base), "Mean ground height (volume units, y up)"),
           boolean_param("ridged", d.ridged, "Ridged noise: sharp crests instead of round hills"),
           real_param("caves", 0.0f, 1.0f, float(d.caves), "Cave tunnel width (0 = no caves)"),
           real_param("cave_frequency", 1.0f, 32.0f, float(d.cave_frequency),
                      "Cave turns across the volume"),
           real_param("snow_line", 0.0f, 1.0f, float(d.snow_line),
                      "Snow above this fraction of the relief"),
       }},
      &make_terrain};
}

}  // namespace octaray::procgen
