// Value noise: one dimension-generic implementation serves 2D and 3D.
#include "value_noise.hpp"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>

namespace octaray::procgen {
namespace {

// Margin for rounding in the interpolation (values are O(1)).
constexpr double k_rounding = 1e-12;
// Above this many lattice points a box's hull costs more than it saves.
constexpr int k_max_hull_points = 64;

// MurmurHash3's 64-bit finaliser: every input bit affects every output bit.
std::uint64_t fmix64(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdull;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ull;
  k ^= k >> 33;
  return k;
}

// One finaliser per lattice point: the coordinates, spread by odd 64-bit
// constants, are combined first (noise needs speed more than hash quality).
template <int N>
double lattice_value(glm::vec<N, std::int64_t> cell, std::uint32_t seed) {
  constexpr std::uint64_t k_prime[3] = {0x9e3779b97f4a7c15ull, 0xc2b2ae3d27d4eb4full,
                                        0x165667b19e3779f9ull};
  std::uint64_t k = (std::uint64_t{seed} << 32) ^ 0x27d4eb2f165667c5ull;
  for (int i = 0; i < N; ++i) k ^= static_cast<std::uint64_t>(cell[i]) * k_prime[i];
  k = fmix64(k);
  return static_cast<double>(k >> 11) * (2.0 / 9007199254740992.0) - 1.0;  // 2^53
}

double fade(double t) { return t * t * (3.0 - 2.0 * t); }

template <int N>
double noise(glm::vec<N, double> p, std::uint32_t seed) {
  const glm::vec<N, double> base = glm::floor(p);
  const glm::vec<N, double> t = p - base;
  const glm::vec<N, std::int64_t> cell(base);
  glm::vec<N, double> u;
  for (int i = 0; i < N; ++i) u[i] = fade(t[i]);
  // Multilinear blend of the 2^N corners: weights are products of u, 1-u.
  double sum = 0.0;
  for (int corner = 0; corner < (1 << N); ++corner) {
    double w = 1.0;
    glm::vec<N, std::int64_t> c = cell;
    for (int i = 0; i < N; ++i) {
      const bool upper = (corner >> i) & 1;
      w *= upper ? u[i] : 1.0 - u[i];
      c[i] += upper;
    }
    sum += w * lattice_value<N>(c, seed);
  }
  return sum;
}

// The lattice values around the box bound the noise in it (convex blend).
// Returns [-1, 1] when the box spans too many lattice points to look at.
template <int N>
Interval lattice_hull(glm::vec<N, double> lo, glm::vec<N, double> hi, std::uint32_t seed) {
  const glm::vec<N, std::int64_t> first(glm::floor(lo));
  const glm::vec<N, std::int64_t> count = glm::vec<N, std::int64_t>(glm::floor(hi)) - first + 2;
  std::int64_t points = 1;
  for (int i = 0; i < N; ++i) points *= count[i];
  if (points > k_max_hull_points) return {-1.0, 1.0};
  Interval hull{1.0, -1.0};
  for (std::int64_t index = 0; index < points; ++index) {
    glm::vec<N, std::int64_t> c = first;
    std::int64_t rest = index;
    for (int i = 0; i < N; ++i) {
      c[i] += rest % count[i];
      rest /= count[i];
    }
    const double value = lattice_value<N>(c, seed);
    hull = {std::min(hull.lo, value), std::max(hull.hi, value)};
  }
  return hull;
}

template <int N>
Interval noise_range(glm::vec<N, double> lo, glm::vec<N, double> hi, std::uint32_t seed,
                     double slope) {
  // The slope bound is tight for small boxes, the hull for large ones.
  const glm::vec<N, double> center = 0.5 * (lo + hi);
  const double reach = slope * glm::length(0.5 * (hi - lo));
  const double at_center = noise<N>(center, seed);
  Interval range = overlap({at_center - reach, at_center + reach}, lattice_hull<N>(lo, hi, seed));
  range = overlap(range, {-1.0, 1.0});
  return widen(range, k_rounding);
}

}  // namespace

std::uint32_t derive_seed(std::uint32_t seed, std::uint32_t salt) {
  return static_cast<std::uint32_t>(fmix64((std::uint64_t{seed} << 32) | salt) >> 32);
}

double value_noise(glm::dvec2 p, std::uint32_t seed) { return noise<2>(p, seed); }
double value_noise(glm::dvec3 p, std::uint32_t seed) { return noise<3>(p, seed); }

Interval value_noise_range(glm::dvec2 lo, glm::dvec2 hi, std::uint32_t seed) {
  return noise_range<2>(lo, hi, seed, k_noise_slope_2d);
}
Interval value_noise_range(glm::dvec3 lo, glm::dvec3 hi, std::uint32_t seed) {
  return noise_range<3>(lo, hi, seed, k_noise_slope_3d);
}

}  // namespace octaray::procgen
