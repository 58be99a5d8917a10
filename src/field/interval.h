// Closed intervals of doubles with the arithmetic the bounds of fractal nodes need.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace vdbake::field {

struct Interval {
  double lo = 0;
  double hi = 0;
  static Interval point(double v) { return {v, v}; }
  /// No knowledge: every value possible.
  static Interval everything() {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  bool contains(double v) const { return v >= lo && v <= hi; }
};

inline Interval operator+(Interval a, Interval b) { return {a.lo + b.lo, a.hi + b.hi}; }
inline Interval operator+(Interval a, double b) { return {a.lo + b, a.hi + b}; }
inline Interval operator*(Interval a, double s) {
  return s >= 0 ? Interval{a.lo * s, a.hi * s} : Interval{a.hi * s, a.lo * s};
}
inline Interval operator*(Interval a, Interval b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}
/// Smallest interval holding both.
inline Interval hull(Interval a, Interval b) { return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)}; }
inline Interval absolute(Interval a) {
  if (a.lo >= 0) return a;
  if (a.hi <= 0) return {-a.hi, -a.lo};
  return {0, std::max(-a.lo, a.hi)};
}
/// sin over [a.lo, a.hi]: exact, from where the extrema at pi/2 + k pi fall.
inline Interval sinInterval(Interval a) {
  constexpr double kPi = 3.14159265358979323846;
  if (!(a.hi - a.lo < 2 * kPi)) return {-1, 1};  // also catches infinite or NaN ends
  double lo = std::min(std::sin(a.lo), std::sin(a.hi)), hi = std::max(std::sin(a.lo), std::sin(a.hi));
  // The first maximum (pi/2 + 2k pi) and minimum (-pi/2 + 2k pi) at or after a.lo.
  const double maxAt = kPi / 2 + 2 * kPi * std::ceil((a.lo - kPi / 2) / (2 * kPi));
  const double minAt = -kPi / 2 + 2 * kPi * std::ceil((a.lo + kPi / 2) / (2 * kPi));
  if (maxAt <= a.hi) hi = 1;
  if (minAt <= a.hi) lo = -1;
  // Rounding of the extremum positions must not lose an extremum just inside the interval.
  return {std::max(-1.0, lo - 1e-12), std::min(1.0, hi + 1e-12)};
}
inline Interval square(Interval a) {
  const Interval m = absolute(a);
  return {m.lo * m.lo, m.hi * m.hi};
}

}  // namespace vdbake::field
