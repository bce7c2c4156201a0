// Value noise: one dimension-generic implementation serves 2D and 3D.
#include "value_noise.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <glm/geometric.hpp>

namespace octaray::procgen {
namespace {

// Margin for rounding in the interpolation (values are O(1)).
constexpr double k_rounding = 1e-12;
// Work limit of a range: lattice values looked up (or blended) per call.
constexpr int k_max_lookups = 64;

// MurmurHash3's 64-bit finaliser: every input bit affects every output bit.
std::uint64_t fmix64(std::uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdull;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ull;
  k ^= k >> 33;
  return k;
}

double fade(double t) { return t * t * (3.0 - 2.0 * t); }

template <int N>
using Vec = glm::vec<N, double>;
template <int N>
using Cell = glm::vec<N, std::int64_t>;

// The pseudo-random value in [-1, 1] of a lattice point. One finaliser per
// point: the coordinates, spread by odd 64-bit constants, are xor-ed first
// (noise needs speed more than hash quality).
template <int N>
double lattice_value(Cell<N> point, std::uint32_t seed) {
  constexpr std::uint64_t k_prime[3] = {0x9e3779b97f4a7c15ull, 0xc2b2ae3d27d4eb4full,
                                        0x165667b19e3779f9ull};
  std::uint64_t k = (std::uint64_t{seed} << 32) ^ 0x27d4eb2f165667c5ull;
  for (int i = 0; i < N; ++i) k ^= static_cast<std::uint64_t>(point[i]) * k_prime[i];
  return static_cast<double>(fmix64(k) >> 11) * (2.0 / 9007199254740992.0) - 1.0;  // 2^53
}

// The 2^N lattice values of a cell; corner bit i set = the upper side of axis i.
template <int N>
std::array<double, (1 << N)> corner_values(Cell<N> cell, std::uint32_t seed) {
  std::array<double, (1 << N)> values{};
  for (int corner = 0; corner < (1 << N); ++corner) {
    Cell<N> point = cell;
    for (int i = 0; i < N; ++i) point[i] += (corner >> i) & 1;
    values[static_cast<std::size_t>(corner)] = lattice_value<N>(point, seed);
  }
  return values;
}

// Multilinear blend of the corners at faded coordinates u, one axis at a
// time (a convex combination: every step is a lerp with u in [0, 1]).
template <int N>
double blend(std::array<double, (1 << N)> values, Vec<N> u) {
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < (1 << (N - 1 - i)); ++j) {
      const double lo = values[static_cast<std::size_t>(2 * j)];
      const double hi = values[static_cast<std::size_t>(2 * j + 1)];
      values[static_cast<std::size_t>(j)] = lo + u[i] * (hi - lo);
    }
  }
  return values[0];
}

template <int N>
Vec<N> faded(Vec<N> t) {
  for (int i = 0; i < N; ++i) t[i] = fade(t[i]);
  return t;
}

template <int N>
double noise(Vec<N> p, std::uint32_t seed) {
  const Vec<N> base = glm::floor(p);
  return blend<N>(corner_values<N>(Cell<N>(base), seed), faded<N>(p - base));
}

// The exact range over the part [t_lo, t_hi] (cell units) of one cell. The
// blend is multilinear in u and u = fade(t) is monotone, so the extremes lie
// at the corners of the part: 2^N blends of one set of lattice values.
template <int N>
Interval cell_range(Cell<N> cell, Vec<N> t_lo, Vec<N> t_hi, std::uint32_t seed) {
  const auto values = corner_values<N>(cell, seed);
  const Vec<N> u_lo = faded<N>(t_lo), u_hi = faded<N>(t_hi);
  Interval range{1.0, -1.0};
  for (int corner = 0; corner < (1 << N); ++corner) {
    Vec<N> u;
    for (int i = 0; i < N; ++i) u[i] = (corner >> i) & 1 ? u_hi[i] : u_lo[i];
    const double v = blend<N>(values, u);
    range = {std::min(range.lo, v), std::max(range.hi, v)};
  }
  return range;
}

// The lattice values around the box bound the noise in it (convex blend).
// Returns [-1, 1] when the box spans too many lattice points to look at.
template <int N>
Interval lattice_hull(Cell<N> first, Cell<N> count, std::uint32_t seed) {
  std::int64_t points = 1;
  for (int i = 0; i < N; ++i) points *= count[i] + 1;
  if (points > k_max_lookups) return {-1.0, 1.0};
  Interval hull{1.0, -1.0};
  for (std::int64_t index = 0; index < points; ++index) {
    Cell<N> c = first;
    std::int64_t rest = index;
    for (int i = 0; i < N; ++i) {
      c[i] += rest % (count[i] + 1);
      rest /= count[i] + 1;
    }
    const double value = lattice_value<N>(c, seed);
    hull = {std::min(hull.lo, value), std::max(hull.hi, value)};
  }
  return hull;
}

// Exact per cell while the box touches few cells, the lattice hull beyond.
template <int N>
Interval noise_range(Vec<N> lo, Vec<N> hi, std::uint32_t seed) {
  const Cell<N> first(glm::floor(lo));
  const Cell<N> count = Cell<N>(glm::floor(hi)) - first + std::int64_t{1};
  std::int64_t cells = 1;
  for (int i = 0; i < N; ++i) cells *= count[i];
  if (cells << N > k_max_lookups) return widen(lattice_hull<N>(first, count, seed), k_rounding);
  Interval range{1.0, -1.0};
  for (std::int64_t index = 0; index < cells; ++index) {
    Cell<N> cell = first;
    std::int64_t rest = index;
    for (int i = 0; i < N; ++i) {
      cell[i] += rest % count[i];
      rest /= count[i];
    }
    const Vec<N> origin(cell);
    const Vec<N> t_lo = glm::max(lo - origin, 0.0), t_hi = glm::min(hi - origin, 1.0);
    const Interval part = cell_range<N>(cell, t_lo, t_hi, seed);
    range = {std::min(range.lo, part.lo), std::max(range.hi, part.hi)};
  }
  return widen(range, k_rounding);
}

}  // namespace

std::uint32_t derive_seed(std::uint32_t seed, std::uint32_t salt) {
  return static_cast<std::uint32_t>(fmix64((std::uint64_t{seed} << 32) | salt) >> 32);
}

double value_noise(glm::dvec2 p, std::uint32_t seed) { return noise<2>(p, seed); }
double value_noise(glm::dvec3 p, std::uint32_t seed) { return noise<3>(p, seed); }

Interval value_noise_range(glm::dvec2 lo, glm::dvec2 hi, std::uint32_t seed) {
  return noise_range<2>(lo, hi, seed);
}
Interval value_noise_range(glm::dvec3 lo, glm::dvec3 hi, std::uint32_t seed) {
  return noise_range<3>(lo, hi, seed);
}

}  // namespace octaray::procgen
