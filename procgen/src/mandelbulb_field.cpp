// The "mandelbulb" scene: the power-n Mandelbulb, escape-time defined.
//
// A point c (the volume mapped to [-s, s]^3, the bulb's axis vertical) is
// solid iff the orbit z0 = c, z(k+1) = z(k)^n + c (White-Nylander triplex
// power) has |z(k)| <= 2 for k = 0..iterations. Outside, the field is the
// escape potential log|z(k)| / n^k > 0; its differences give the normals.
//
// bound() is rigorous, not a distance estimate (the usual estimator can
// overshoot). It bounds |z(k)| over every c of the box two ways and keeps
// the tighter:
//  - a ball of radius rho(k) around the orbit of the box centre holds every
//    orbit: the triplex power's Jacobian has singular values n r^(n-1)
//    (twice) and n r^(n-1) |sin(n theta) / sin(theta)|, which is at most
//    n r^(n-1) min(n, 1 / sin(theta)), so the ball's image is bounded by the
//    supremum of that over the ball (tight for small boxes);
//  - |z(k+1)| is in [|z(k)|^n - |c|, |z(k)|^n + |c|] (tight far out, where
//    orbits escape, and near the core, where they stay small).
// If |z(k)| > 2 for all of them at some k, every point escapes (empty; the
// bounding sphere |c| > 2 is k = 0); if |z(k)| <= 2 for all k, none does.
#include <algorithm>
#include <cmath>
#include <limits>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "field_generator.hpp"
#include "scene_entry.hpp"

namespace octaray::procgen {
namespace {

constexpr double k_bailout = 2.0;
// The escape potential is read after up to this many steps past the bailout,
// or at this radius (there, |z|^n + c no longer lowers |z|).
constexpr int k_smoothing_steps = 4;
constexpr double k_smoothing_radius = 64.0;
// How far the power-8 bulb reaches from its centre; `size` scales this to
// the volume.
constexpr double k_extent = 1.2;
// Rounding of one triplex step relative to its size, generously (a step is
// a few dozen roundings of 2^-53): covers both the orbit followed here and
// the orbits sample() computes.
constexpr double k_relative_rounding = 1e-10;

// x^n for n >= 0 by repeated squaring: a few roundings, far inside
// k_relative_rounding, and much cheaper than std::pow.
double real_power(double x, int n) {
  double result = 1.0;
  for (; n > 0; n >>= 1) {
    if (n & 1) result *= x;
    x *= x;
  }
  return result;
}

// The length of (x, y), as glm::length computes |z| beside it. std::hypot
// would guard against an overflow and underflow that eval() never meets
// (|z| stays below 64^n and far above 2^-500), at several times the cost;
// bound() checks its orbit for overflow (isfinite) either way.
double planar_length(double x, double y) { return std::sqrt(x * x + y * y); }

// w^n for complex w = (re, im) and n >= 0, by repeated squaring.
glm::dvec2 complex_power(glm::dvec2 w, int n) {
  glm::dvec2 result(1.0, 0.0);
  for (; n > 0; n >>= 1) {
    if (n & 1) result = {result.x * w.x - result.y * w.y, result.x * w.y + result.y * w.x};
    w = {w.x * w.x - w.y * w.y, 2.0 * w.x * w.y};
  }
  return result;
}

// z^n in White-Nylander spherical form (radius r^n, polar angle n theta,
// azimuth n phi; z's polar axis is z), without trigonometry: (cos, sin) of
// n theta and n phi are the n-th powers of the unit complex numbers of theta
// and phi. On the polar axis phi is taken as 0, as atan2(0, 0) would.
glm::dvec3 triplex_power(glm::dvec3 z, int n) {
  const double r = glm::length(z);
  if (r == 0.0) return glm::dvec3(0.0);
  const double axis = planar_length(z.x, z.y);
  const glm::dvec2 theta = complex_power({z.z / r, axis / r}, n);
  const glm::dvec2 phi =
      axis > 0.0 ? complex_power({z.x / axis, z.y / axis}, n) : glm::dvec2(1.0, 0.0);
  const double rn = real_power(r, n);
  return rn * glm::dvec3(theta.y * phi.x, theta.y * phi.y, theta.x);
}

class MandelbulbField {
 public:
  // One bounded orbit costs less than six neighbour orbits.
  static constexpr bool k_bound_before_neighbours = true;

  MandelbulbField(int power, int iterations, double size, glm::vec3 core_color, glm::vec3 rim_color)
      : power_(power),
        iterations_(iterations),
        scale_(2.0 * k_extent / size),
        core_color_(core_color),
        rim_color_(rim_color) {}

  FieldSample eval(glm::dvec3 p) const {
    const glm::dvec3 c = to_c(p);
    glm::dvec3 z = c;
    double trap = std::numeric_limits<double>::infinity();  // closest orbit approach to 0
    for (int k = 0;; ++k) {
      const double r = glm::length(z);
      if (r > k_bailout) return {escape_potential(z, c, k), 0, trap};
      trap = std::min(trap, r);
      if (k == iterations_) return {0.0, 0, trap};
      z = triplex_power(z, power_) + c;
    }
  }

  FieldBound bound(const Box3& box) const {
    const glm::dvec3 c = to_c(box.center());
    const double delta = box.radius() * scale_ * (1.0 + k_relative_rounding) + 1e-15;
    const double c_max = glm::length(c) + delta;
    glm::dvec3 z = c;    // the centre's orbit
    double rho = delta;  // every orbit lies within rho of it
    Interval radius{std::max(glm::length(c) - delta, 0.0), c_max};  // of |z(k)|
    bool stays = true;                                              // no orbit has escaped so far
    for (int k = 0;; ++k) {
      const double r = glm::length(z);  // may overflow once the centre escapes
      if (std::isfinite(r)) radius = overlap(radius, {r - rho, r + rho});
      if (radius.lo > k_bailout) return {{1.0, 1.0}, 0};
      stays = stays && radius.hi <= k_bailout;
      if (k == iterations_) break;
      rho = step_spread(z, rho) + delta;
      radius = step_radius(radius, c_max);
      z = triplex_power(z, power_) + c;
    }
    return {{-1.0, stays ? -1.0 : 1.0}, 0};
  }

  double hidden_below(double) const { return -std::numeric_limits<double>::infinity(); }

  // Orbit trap colouring: orbits that come close to 0 are core-coloured.
  glm::vec3 surface_color(glm::dvec3, const FieldSample& s, glm::vec3) const {
    const float t = glm::smoothstep(0.15f, 1.1f, static_cast<float>(s.extra));
    return glm::mix(core_color_, rim_color_, t);
  }
  glm::vec3 interior_color(int) const { return glm::mix(core_color_, rim_color_, 0.5f); }
  int material_count() const { return 1; }

 private:
  // log|z(k)| / n^k (> 0) after a few more steps towards a large radius:
  // with bailout 2 alone the potential jumps between escape counts, and its
  // differences (the normals) would be noisy. Only the sign decides solidity.
  double escape_potential(glm::dvec3 z, glm::dvec3 c, int k) const {
    double weight = real_power(power_, k);
    for (int extra = 0; extra < k_smoothing_steps && glm::length(z) < k_smoothing_radius; ++extra) {
      z = triplex_power(z, power_) + c;
      weight *= power_;
    }
    return std::log(glm::length(z)) / weight;
  }

  // Radius of a ball holding T(w) + c' for every w within rho of z and every
  // c' of the box, less delta (added by the caller). A point w has
  // |J(w)| <= n |w|^(n-1) min(n, 1 / sin(theta_w)), and 1 / sin(theta_w) =
  // |w| / (w's distance to the polar axis), bounded over the ball.
  double step_spread(glm::dvec3 z, double rho) const {
    const double n = power_;
    const double reach = glm::length(z) + rho;
    const double axis = planar_length(z.x, z.y) - rho;
    const double pole_factor = axis > 0.0 ? std::min(n, reach / axis) : n;
    const double spread = n * real_power(reach, power_ - 1) * pole_factor * rho;
    return spread * (1.0 + k_relative_rounding) + k_relative_rounding * (1.0 + real_power(reach, power_));
  }

  // |z^n + c| lies in [|z|^n - |c|, |z|^n + |c|]: the triplex power raises
  // the radius to the n exactly.
  Interval step_radius(Interval radius, double c_max) const {
    const double lo = real_power(radius.lo, power_) - c_max;
    const double hi = real_power(radius.hi, power_) + c_max;
    return {std::max(lo * (1.0 - k_relative_rounding) - k_relative_rounding, 0.0),
            hi * (1.0 + k_relative_rounding) + k_relative_rounding};
  }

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
  return {
      {"mandelbulb",
       "Power-n Mandelbulb (escape time, bailout 2), axis vertical.",
       {
           integer_param("power", 2, 16, 8, "Exponent n of z -> z^n + c"),
           integer_param("iterations", 1, 32, 10, "Orbit steps before a point counts as inside"),
           real_param("size", 0.2f, 1.0f, 0.9f, "Bulb diameter in volume units (power 8)"),
           color_param("core_color", {0.75f, 0.22f, 0.1f}, "Colour where orbits come close to 0"),
           color_param("rim_color", {0.98f, 0.85f, 0.55f}, "Colour where orbits stay far out"),
       }},
      &make_mandelbulb};
}

}  // namespace octaray::procgen
