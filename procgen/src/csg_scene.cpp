// The "csg" scene: a small SDF composition on a checkered floor, built with
// the public Sdf API (so it doubles as its example): a rounded box with a
// ball carved out of it and a ball inside, and a ring held by three pillars,
// smooth-blended into each other and into the floor.
#include <cassert>
#include <cmath>

#include "octaray/procgen/sdf.hpp"
#include "scene_entry.hpp"

namespace octaray::procgen {
namespace {

enum CsgMaterial { k_floor, k_box, k_ring, k_core };

constexpr float k_floor_y = 0.12f;
constexpr glm::vec3 k_center{0.5f, 0.27f, 0.5f};  // the box rests on the floor

Sdf csg_shape(float blend, float hole) {
  const float ring_y = k_center.y + 0.08f;
  const Sdf cage = subtract(Sdf::box(k_center, glm::vec3(0.15f), 0.015f, k_box),
                            Sdf::sphere(k_center, hole, k_box));
  const Sdf core = Sdf::sphere(k_center, 0.07f, k_core);
  Sdf ring = Sdf::torus({k_center.x, ring_y, k_center.z}, 0.3f, 0.035f, k_ring);
  for (int i = 0; i < 3; ++i) {  // three pillars, 120 degrees apart
    const float angle = 0.5f + 2.0943951f * static_cast<float>(i);
    const glm::vec3 foot{k_center.x + 0.3f * std::cos(angle), k_floor_y,
                         k_center.z + 0.3f * std::sin(angle)};
    ring = smooth_unite(ring, Sdf::capsule(foot, {foot.x, ring_y, foot.z}, 0.03f, k_ring), blend);
  }
  const Sdf floor = Sdf::plane({0.0f, 1.0f, 0.0f}, k_floor_y, k_floor);
  return smooth_unite(unite(unite(cage, core), ring), floor, blend);
}

std::unique_ptr<Generator> make_csg(const Params& params) {
  const glm::vec3 floor_color = read_color(params, "floor_color");
  std::vector<SdfMaterial> materials(4);
  materials[k_floor] = {floor_color, floor_color * 0.6f, 0.0625f};
  materials[k_box] = {read_color(params, "box_color")};
  materials[k_ring] = {read_color(params, "ring_color")};
  materials[k_core] = {read_color(params, "core_color")};
  auto made = make_sdf_generator(csg_shape(read_real(params, "blend"), read_real(params, "hole")),
                                 std::move(materials));
  assert(made && "the csg scene is valid for every parameter in range");
  return made ? std::move(*made) : nullptr;
}

}  // namespace

SceneEntry csg_scene() {
  return {
      {"csg",
       "SDF composition: a box minus a ball, a ring on three pillars, smooth-blended onto a floor.",
       {
           real_param("blend", 0.0f, 0.1f, 0.04f,
                      "Smooth blend radius between shapes (volume units)"),
           real_param("hole", 0.15f, 0.21f, 0.19f, "Radius of the ball carved from the box"),
           color_param("box_color", {0.8f, 0.25f, 0.2f}, "Colour of the carved box"),
           color_param("ring_color", {0.85f, 0.7f, 0.3f}, "Colour of the ring and pillars"),
           color_param("core_color", {0.2f, 0.45f, 0.85f}, "Colour of the ball inside the box"),
           color_param("floor_color", {0.75f, 0.75f, 0.72f}, "Colour of the checkered floor"),
       }},
      &make_csg};
}

}  // namespace octaray::procgen
