// octaray::procgen (private): seeded, hash-based value noise with bounds.
//
// Value noise interpolates pseudo-random lattice values in [-1, 1] with a
// cubic fade. It is easy to bound, which classify() needs: within one
// lattice cell it is multilinear in the faded coordinates, so its exact
// range over a box in the cell is the range over the box's corners; the
// interpolation is a convex combination, so over many cells it stays within
// their lattice values; and each partial derivative is at most
// fade'(max) * (largest lattice step) = 1.5 * 2 = 3 per lattice unit.
// Pure functions: no tables, no global state.
#pragma once

#include <cstdint>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "interval.hpp"

namespace octaray::procgen {

// Bound of |d noise / d axis| per lattice unit, for any one axis.
inline constexpr double k_noise_axis_slope = 3.0;
// Bound of |gradient| per lattice unit: the axis bound times sqrt(dimensions).
inline constexpr double k_noise_slope_2d = 4.242640687119286;  // 3 * sqrt(2)
inline constexpr double k_noise_slope_3d = 5.196152422706632;  // 3 * sqrt(3)

// Mixes a seed with a small integer (an octave, a layer) into a new seed.
std::uint32_t derive_seed(std::uint32_t seed, std::uint32_t salt);

// Value noise in [-1, 1] at p (lattice units); C1 continuous.
double value_noise(glm::dvec2 p, std::uint32_t seed);
double value_noise(glm::dvec3 p, std::uint32_t seed);

// A range holding value_noise over every point of the box [lo, hi]
// (lattice units), rounding included.
Interval value_noise_range(glm::dvec2 lo, glm::dvec2 hi, std::uint32_t seed);
Interval value_noise_range(glm::dvec3 lo, glm::dvec3 hi, std::uint32_t seed);

}  // namespace octaray::procgen
