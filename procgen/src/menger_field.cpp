// The "menger" scene: a Menger sponge, defined exactly by its digits.
//
// In local coordinates q in [0,1]^3, a point is in the sponge after n
// iterations iff at no level i < n are two or more of its base-3 digits 1
// (the middle third). The field is -1 inside and +1 outside, so normals
// come out axis-aligned from the face neighbours.
//
// bound() follows the same recursion over the box: the 27 sub-cells it
// touches are either removed (empty), or recursed into, and a cell at the
// last level is solid. It stops as soon as both kinds are seen, so large
// boxes cost only a few steps. The box is grown by a margin first, so a
// box touching a cell boundary counts both sides: sample()'s digits are
// computed in double and may round either way right at a boundary.
#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

#include "field_generator.hpp"
#include "scene_entry.hpp"

namespace octaray::procgen {
namespace {

constexpr double k_margin = 1e-9;  // in local units, far above rounding

class MengerField {
 public:
  MengerField(int iterations, double size, glm::vec3 low_color, glm::vec3 high_color)
      : iterations_(iterations),
        size_(size),
        corner_(0.5 - 0.5 * size),
        low_color_(low_color),
        high_color_(high_color) {}

  FieldSample eval(glm::dvec3 p) const { return {contains(local(p)) ? -1.0 : 1.0, 0, 0.0}; }

  FieldBound bound(const Box3& box) const {
    const Box3 q{local(box.lo) - k_margin, local(box.hi) + k_margin};
    Seen seen;
    if (glm::any(glm::lessThan(q.lo, glm::dvec3(0.0))) ||
        glm::any(glm::greaterThan(q.hi, glm::dvec3(1.0)))) {
      seen.empty = true;
    }
    const Box3 inside{glm::max(q.lo, 0.0), glm::min(q.hi, 1.0)};
    if (glm::all(glm::lessThanEqual(inside.lo, inside.hi)))
      visit(inside, glm::dvec3(0.0), 1.0, 0, seen);
    return {{seen.solid ? -1.0 : 1.0, seen.empty ? 1.0 : -1.0}, 0};
  }

  double hidden_below(double) const { return -std::numeric_limits<double>::infinity(); }

  // A vertical gradient between the two colours.
  glm::vec3 surface_color(glm::dvec3 p, const FieldSample&, glm::vec3) const {
    const double t = std::clamp(local(p).y, 0.0, 1.0);
    return glm::mix(low_color_, high_color_, static_cast<float>(t));
  }
  glm::vec3 interior_color(int) const { return glm::mix(low_color_, high_color_, 0.5f); }
  int material_count() const { return 1; }

 private:
  struct Seen {
    bool solid = false;
    bool empty = false;
  };

  glm::dvec3 local(glm::dvec3 p) const { return (p - corner_) / size_; }

  bool contains(glm::dvec3 q) const {
    if (glm::any(glm::lessThan(q, glm::dvec3(0.0))) ||
        glm::any(glm::greaterThan(q, glm::dvec3(1.0)))) {
      return false;
    }
    for (int level = 0; level < iterations_; ++level) {
      q *= 3.0;
      const glm::dvec3 digit = glm::min(glm::floor(q), 2.0);  // q = 3 stays in the last third
      q -= digit;
      const int middles = (digit.x == 1.0) + (digit.y == 1.0) + (digit.z == 1.0);
      if (middles >= 2) return false;
    }
    return true;
  }

  // Marks what the part `q` of the cell at `cell_lo` (edge `cell`) holds.
  void visit(const Box3& q, glm::dvec3 cell_lo, double cell, int level, Seen& seen) const {
    if (level == iterations_) {
      seen.solid = true;
      return;
    }
    const double sub = cell / 3.0;
    const glm::ivec3 first(glm::clamp(glm::floor((q.lo - cell_lo) / sub), 0.0, 2.0));
    const glm::ivec3 last(glm::clamp(glm::floor((q.hi - cell_lo) / sub), 0.0, 2.0));
    for (int z = first.z; z <= last.z; ++z) {
      for (int y = first.y; y <= last.y; ++y) {
        for (int x = first.x; x <= last.x; ++x) {
          if (seen.solid && seen.empty) return;
          if ((x == 1) + (y == 1) + (z == 1) >= 2) {
            seen.empty = true;
            continue;
          }
          const glm::dvec3 lo = cell_lo + glm::dvec3(x, y, z) * sub;
          const Box3 part{glm::max(q.lo, lo), glm::min(q.hi, lo + sub)};
          visit(part, lo, sub, level + 1, seen);
        }
      }
    }
  }

  int iterations_;
  double size_;
  double corner_;  // the sponge is centred in the volume
  glm::vec3 low_color_;
  glm::vec3 high_color_;
};

std::unique_ptr<Generator> make_menger(const Params& params) {
  return std::make_unique<FieldGenerator<MengerField>>(
      MengerField(read_integer(params, "iterations"), read_real(params, "size"),
                  read_color(params, "low_color"), read_color(params, "high_color")));
}

}  // namespace

SceneEntry menger_scene() {
  return {{"menger",
           "Menger sponge centred in the volume, exact at every voxel centre.",
           {
               integer_param("iterations", 0, 8, 4, "Recursion levels (0 = a solid cube)"),
               real_param("size", 0.1f, 1.0f, 0.9f, "Edge length in volume units"),
               color_param("low_color", {0.75f, 0.3f, 0.15f}, "Colour at the bottom"),
               color_param("high_color", {0.95f, 0.8f, 0.35f}, "Colour at the top"),
           }},
          &make_menger};
}

}  // namespace octaray::procgen
