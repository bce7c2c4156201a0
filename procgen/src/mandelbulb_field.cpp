// The "mandelbulb" scene: the power-n Mandelbulb, escape-time defined.
//
// A point c (the volume mapped to [-s, s]^3, the bulb's axis vertical) is
// solid iff the orbit z0 = c, z(k+1) = z(k)^n + c (White-Nylander triplex
// power) has |z(k)| <= 2 for k = 0..iterations. Outside, the field is the
// escape potential log|z(k)| / n^k > 0; its differences give the normals.
//
// bound() is rigorous, not a distance estimate (the usual estimator can
// overshoot): it follows the orbit of the box centre with a ball of radius
// rho(k) that holds the orbits of every point of the box. The triplex power's
// Jacobian has singular values n r^(n-1) (twice) and n r^(n-1)
// |sin(n theta) / sin(theta)| <= n^2 r^(n-1), so over the ball of radius R
// around 0 it is n^2 R^(n-1)-Lipschitz, and
//   rho(k+1) = n^2 (|z(k)| + rho(k))^(n-1) rho(k) + delta + rounding.
// If |z(k)| - rho(k) > 2 at some k, every point escapes (empty); if
// |z(k)| + rho(k) <= 2 for every k, none does (solid). The bounding sphere
// |c| > 2 is the k = 0 case.
#include <algorithm>
#include <cmath>
#include <limits>
#include <glm/geometric.hpp>

#include "field_generator.hpp"
#include "scene_entry.hpp"

namespace octaray::procgen {
namespace {

constexpr double k_bailout = 2.0;
// How far the power-8 bulb reaches from its centre; `size` scales this to
// the volume.
constexpr double k_extent = 1.2;
// Rounding of one triplex step relative to its size, generously (double
// trigonometry is good to a few ulps).
constexpr double k_step_rounding = 1e-10;

// z^n in White-Nylander spherical form, z's polar axis is z.
glm::dvec3 triplex_power(glm::dvec3 z, int n) {
  const double r = glm::length(z);
  if (r == 0.0) return glm::dvec3(0.0);
  const double theta = std::acos(std::clamp(z.z / r, -1.0, 1.0)) * n;
  const double phi = std::atan2(z.y, z.x) * n;
  const double rn = std::pow(r, n);
  return rn * glm::dvec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                         std::cos(theta));
}

class MandelbulbField {
 public:
  MandelbulbField(int power, int iterations, double size, glm::vec3 core_color, glm::vec3 rim_color)
      : power_(power), iterations_(iterations), scale_(2.0 * k_extent / size),
        core_color_(core_color), rim_color_(rim_color) {}

  FieldSample eval(glm::dvec3 p) const {
    const glm::dvec3 c = to_c(p);
    glm::dvec3 z = c;
    double trap = std::numeric_limits<double>::infinity();  // closest orbit approach to 0
    double weight = 1.0;                                      // n^k
    for (int k = 0;; ++k) {
      const double r = glm::length(z);
      if (r > k_bailout) return {std::log(r) / weight, 0, trap};
      trap = std::min(trap, r);
      if (k == iterations_) return {0.0, 0, trap};
      z = triplex_power(z, power_) + c;
      weight *= power_;
    }
  }

  FieldBound bound(const Box3& box) const {
    const glm::dvec3 c = to_c(box.center());
    const double delta = box.radius() * scale_ * (1.0 + 1e-12) + 1e-15;
    const double n = power_;
    glm::dvec3 z = c;
    double rho = delta;
    bool stays = true;  // every orbit so far within the bailout
    for (int k = 0;; ++k) {
      const double r = glm::length(z);
      if (r - rho > k_bailout) return {{1.0, 1.0}, 0};
      stays = stays && r + rho <= k_bailout;
      if (k == iterations_ || (!stays && rho > k_bailout)) break;  // nothing left to prove
      const double reach = r + rho;
      const double grown = n * n * std::pow(reach, n - 1.0) * rho;
      rho = grown + delta + 2.0 * k_step_rounding * (1.0 + std::pow(reach, n));
      z = triplex_power(z, power_) + c;
    }
    if (stays) return {{-1.0, -1.0}, 0};
    return {{-1.0, 1.0}, 0};
  }

  double hidden_below(double) const { return -std::numeric_limits<double>::infinity(); }

  // Orbit trap colouring: orbits that stay near 0 are core-coloured.
  glm::vec3 surface_color(glm::dvec3, const FieldSample& s, glm::vec3) const {
    const double t = std::clamp(s.extra / k_bailout, 0.0, 1.0);
    return glm::mix(core_color_, rim_color_, static_cast<float>(std::sqrt(t)));
  }
  glm::vec3 interior_color(int) const { return glm::mix(core_color_, rim_color_, 0.5f); }
  int material_count() const { return 1; }

 private:
  // Volume (y up) to the bulb's space (polar axis z).
  glm::dvec3 to_c(glm::dvec3 p) const {
    const glm::dvec3 q = (p - 0.5) * scale_;
    return {q.x, q.z, q.y};
  }

  int power_;
  int iterations_;
  double scale_;  // c units per volume unit
  glm::vec3 core_color_;
  glm::vec3 rim_color_;
};

std::unique_ptr<Generator> make_mandelbulb(const Params& params) {
  return std::make_unique<FieldGenerator<MandelbulbField>>(MandelbulbField(
      read_integer(params, "power"), read_integer(params, "iterations"), read_real(params, "size"),
      read_color(params, "core_color"), read_color(params, "rim_color")));
}

}  // namespace

SceneEntry mandelbulb_scene() {
  return {{"mandelbulb",
           "Power-n Mandelbulb (escape time, bailout 2), axis vertical.",
           {
               integer_param("power", 2, 16, 8, "Exponent n of z -> z^n + c"),
               integer_param("iterations", 1, 32, 10, "Orbit steps before a point counts as inside"),
               real_param("size", 0.2f, 1.0f, 0.9f, "Bulb diameter in volume units (power 8)"),
               color_param("core_color", {0.2f, 0.35f, 0.8f}, "Colour where orbits stay near 0"),
               color_param("rim_color", {0.95f, 0.75f, 0.4f}, "Colour where orbits wander out"),
           }},
          &make_mandelbulb};
}

}  // namespace octaray::procgen
