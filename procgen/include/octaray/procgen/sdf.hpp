// octaray::procgen: signed distance functions (SDFs) built from primitives
// and CSG, and a Generator that voxelises them.
//
//   using namespace octaray::procgen;
//   Sdf shape = subtract(Sdf::box({0.5f, 0.5f, 0.5f}, glm::vec3(0.2f)),
//                        Sdf::sphere({0.5f, 0.5f, 0.5f}, 0.25f));
//   shape = smooth_unite(shape, Sdf::plane({0, 1, 0}, 0.3f, 1), 0.05f);
//   auto gen = make_sdf_generator(shape, {{.color = {0.8f, 0.3f, 0.2f}},
//                                         {.color = {0.6f, 0.6f, 0.6f}}});
//
// Coordinates are volume space: the unit cube [0,1]^3, y up. Every primitive
// is an exact distance and every combinator keeps the Lipschitz bound 1, so
// the generator's classify() can skip whole empty and interior regions.
// An Sdf is an immutable value: copies share their code, and evaluation is
// pure and thread-safe.
#pragma once

#include <memory>
#include <span>
#include <utility>
#include <vector>
#include <glm/vec3.hpp>

#include "octaray/generator.hpp"
#include "octaray/result.hpp"

namespace octaray::procgen {

// How the surface of one material looks. Hidden interior voxels of the
// material all carry `color` (so interiors merge into large nodes).
struct SdfMaterial {
  glm::vec3 color{0.8f};          // linear RGB, 0..1
  glm::vec3 checker_color{0.2f};  // the other colour of a surface checkerboard
  float checker_size = 0.0f;      // checker cell edge in volume units; 0 = plain
};

struct SdfCode;  // the compiled expression (internal)

// A signed distance expression. Negative inside, positive outside; each
// primitive carries a material index into the generator's material list.
class Sdf {
 public:
  // Ball of `radius` around `center`.
  static Sdf sphere(glm::vec3 center, float radius, int material = 0);
  // Box of half extents `half_size`, edges rounded by `rounding` (inside it).
  static Sdf box(glm::vec3 center, glm::vec3 half_size, float rounding = 0.0f, int material = 0);
  // Ring around the vertical (y) axis through `center`: `major` is the ring
  // radius, `minor` the tube radius.
  static Sdf torus(glm::vec3 center, float major, float minor, int material = 0);
  // Segment a-b swept by a ball of `radius`.
  static Sdf capsule(glm::vec3 a, glm::vec3 b, float radius, int material = 0);
  // Half-space dot(normal, p) <= offset (normal need not be unit length).
  static Sdf plane(glm::vec3 normal, float offset, int material = 0);

  // Distance at p (negative inside). Thread-safe.
  double distance(glm::dvec3 p) const;
  // Material index at p: the primitive whose surface is nearest, as combined.
  int material(glm::dvec3 p) const;

  // Internal: the compiled code, shared by copies and by generators.
  explicit Sdf(std::shared_ptr<const SdfCode> code) : code_(std::move(code)) {}
  const std::shared_ptr<const SdfCode>& code() const { return code_; }

 private:
  std::shared_ptr<const SdfCode> code_;
};

// Union (min): the material of the nearer operand.
Sdf unite(const Sdf& a, const Sdf& b);
// The union of many shapes, the same as unite(unite(s0, s1), s2)... but
// built in time linear in their total size: each pairwise unite() copies
// its operands, so a loop of them is quadratic. No shapes: empty space.
Sdf unite(std::span<const Sdf> shapes);
// a with b carved out; the cut surface keeps a's material.
Sdf subtract(const Sdf& a, const Sdf& b);
// The part of a inside b; keeps a's material.
Sdf intersect(const Sdf& a, const Sdf& b);
// Smooth (polynomial) blends with blend radius k in volume units (k = 0 is
// the sharp version). Still 1-Lipschitz; the material is picked as above.
Sdf smooth_unite(const Sdf& a, const Sdf& b, float k);
Sdf smooth_subtract(const Sdf& a, const Sdf& b, float k);
Sdf smooth_intersect(const Sdf& a, const Sdf& b, float k);

// A generator voxelising `sdf`: solid where distance <= 0 at a voxel centre,
// normals from the distance gradient, interiors hidden. Errors: a material
// index without an entry, a non-finite or negative size, a zero plane
// normal, an expression nested too deeply (over 64 pending operands).
Result<std::unique_ptr<Generator>> make_sdf_generator(const Sdf& sdf,
                                                      std::vector<SdfMaterial> materials);

}  // namespace octaray::procgen
