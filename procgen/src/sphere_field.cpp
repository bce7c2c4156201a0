// The "sphere" scene: one ball, defined exactly.
//
// Voxel v of a 2^D grid is solid iff |centre(v) - c| <= r. The field is the
// squared form |p - c|^2 - r^2, evaluated in double: voxel centres, c and r
// (floats) and their differences and squares are all exact there, so the
// sign test is exact and there is no sqrt on the hot path. For the same
// reason bound() is exact over a box of voxel centres: the nearest point of
// the box and its farthest corner give the least and greatest value.
#include <algorithm>
#include <limits>
#include <glm/geometric.hpp>

#include "field_generator.hpp"
#include "scene_entry.hpp"

namespace octaray::procgen {
namespace {

class SphereField {
 public:
  // A few multiplies: recomputing beats looking up a memo.
  static constexpr bool k_cheap_eval = true;

  SphereField(glm::dvec3 center, double radius, glm::vec3 color)
      : center_(center), radius_(radius), color_(color) {}

  FieldSample eval(glm::dvec3 p) const { return {squared_excess(p), 0, 0.0}; }

  FieldBound bound(const Box3& box) const {
    const glm::dvec3 nearest = glm::clamp(center_, box.lo, box.hi);
    glm::dvec3 farthest;
    for (int a = 0; a < 3; ++a) {
      farthest[a] = center_[a] - box.lo[a] > box.hi[a] - center_[a] ? box.lo[a] : box.hi[a];
    }
    return {{squared_excess(nearest), squared_excess(farthest)}, 0};
  }

  // |p - c| < r - h, in the squared form (no shortcut for balls under h).
  double hidden_below(double h) const {
    if (radius_ <= h) return -std::numeric_limits<double>::infinity();
    return (radius_ - h) * (radius_ - h) - radius_ * radius_;
  }

  glm::vec3 surface_color(glm::dvec3, const FieldSample&, glm::vec3) const { return color_; }
  glm::vec3 interior_color(int) const { return color_; }
  int material_count() const { return 1; }

 private:
  double squared_excess(glm::dvec3 p) const {
    const glm::dvec3 d = p - center_;
    return glm::dot(d, d) - radius_ * radius_;
  }

  glm::dvec3 center_;
  double radius_;
  glm::vec3 color_;
};

std::unique_ptr<Generator> make_sphere(const Params& params) {
  const glm::dvec3 center(read_real(params, "center_x"), read_real(params, "center_y"),
                          read_real(params, "center_z"));
  return std::make_unique<FieldGenerator<SphereField>>(
      SphereField(center, read_real(params, "radius"), read_color(params, "color")));
}

}  // namespace

SceneEntry sphere_scene() {
  return {{"sphere",
           "A ball: voxel v is solid iff |(v + 0.5) / 2^depth - center| <= radius.",
           {
               real_param("radius", 0.0f, 1.0f, 0.375f, "Radius in volume units"),
               real_param("center_x", 0.0f, 1.0f, 0.5f, "Centre x in volume units"),
               real_param("center_y", 0.0f, 1.0f, 0.5f, "Centre y in volume units"),
               real_param("center_z", 0.0f, 1.0f, 0.5f, "Centre z in volume units"),
               color_param("color", {0.85f, 0.35f, 0.2f}, "Surface and interior colour"),
           }},
          &make_sphere};
}

}  // namespace octaray::procgen
