// octaray::procgen (private): closed intervals of doubles, the currency of
// conservative classification. Every operation here is monotone, so applying
// it to the ends of the argument ranges bounds the result range.
#pragma once

#include <algorithm>
#include <cmath>

namespace octaray::procgen {

// [lo, hi], lo <= hi. A range of values a field can take over a region.
// A trivial type (no initialisers), so stacks of ranges are free to set up.
struct Interval {
  double lo;
  double hi;
};

// Grows both ends by `e`: the margin that covers rounding in the exact code.
inline Interval widen(Interval a, double e) { return {a.lo - e, a.hi + e}; }

// Both ranges hold, so their overlap does.
inline Interval overlap(Interval a, Interval b) {
  return {std::max(a.lo, b.lo), std::min(a.hi, b.hi)};
}

inline Interval operator+(Interval a, Interval b) { return {a.lo + b.lo, a.hi + b.hi}; }
inline Interval operator-(Interval a) { return {-a.hi, -a.lo}; }
inline Interval operator*(double s, Interval a) {
  return s >= 0.0 ? Interval{s * a.lo, s * a.hi} : Interval{s * a.hi, s * a.lo};
}

inline Interval min(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)}; }
inline Interval max(Interval a, Interval b) { return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)}; }

// Range of |x| for x in a.
inline Interval abs(Interval a) {
  if (a.lo >= 0.0) return a;
  if (a.hi <= 0.0) return -a;
  return {0.0, std::max(-a.lo, a.hi)};
}

}  // namespace octaray::procgen
