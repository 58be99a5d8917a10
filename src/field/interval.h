// Closed intervals of doubles with the arithmetic the bounds of fractal nodes need.
#pragma once

#include <algorithm>

namespace vdbake::field {

struct Interval {
  double lo = 0;
  double hi = 0;
  static Interval point(double v) { return {v, v}; }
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
inline Interval square(Interval a) {
  const Interval m = absolute(a);
  return {m.lo * m.lo, m.hi * m.hi};
}

}  // namespace vdbake::field
