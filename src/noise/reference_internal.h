// Internal to src/noise: pieces the double-precision reference kernels share. Cells are int64
// here and periods are applied with integer arithmetic, independently of the SIMD kernels' double
// tricks, so tests comparing the two check both.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "noise/hash.h"
#include "noise/noise.h"

namespace vdbake::noise::detail {

/// One axis of a point in noise space: its cell, the fraction inside it, and the axis period.
struct AxisSplit {
  int64_t cell = 0;
  double frac = 0.0;
  uint32_t period = 0;
};

/// u = p * scale + offset, NaN -> 0, clamped to +-limit.
inline double toNoiseSpace(double p, double scale, double offset, double limit) {
  double u = p * scale + offset;
  if (std::isnan(u)) u = 0.0;
  return std::clamp(u, -limit, limit);
}

inline AxisSplit splitAxis(double p, double scale, double offset, uint32_t period) {
  const double u = toNoiseSpace(p, scale, offset, kMaxLatticeCoord);
  const double f = std::floor(u);
  return {static_cast<int64_t>(f), u - f, period};
}

/// Hash key of axis `axis` for the cell d steps from s.cell, wrapped when the axis is periodic.
inline uint32_t cornerKey(int axis, const AxisSplit& s, int d) {
  const int64_t c = s.cell + d;
  return axisKey(axis, latticeIndexOf(s.period ? wrapPeriod(c, s.period) : c));
}

/// Simplex split of D axes: u skewed by skew * sum(u) in double (sum left to right, as the SIMD
/// kernels do), each skewed coordinate split into an int64 cell and its fraction.
template <int D>
struct SkewedSplit {
  int64_t cell[D];
  double frac[D];
};

template <int D>
SkewedSplit<D> splitSkewed(const double p[D], const double scale[D], const double offset[D],
                           double skew) {
  double u[D];
  for (int a = 0; a < D; ++a) u[a] = toNoiseSpace(p[a], scale[a], offset[a], kMaxSimplexCoord);
  double sum = u[0];
  for (int a = 1; a < D; ++a) sum += u[a];
  const double s = sum * skew;
  SkewedSplit<D> r;
  for (int a = 0; a < D; ++a) {
    const double xs = u[a] + s;
    const double f = std::floor(xs);
    r.cell[a] = static_cast<int64_t>(f);
    r.frac[a] = xs - f;
  }
  return r;
}

/// The simplex of a skewed split: step[k][a] = 1 when corner k is one cell up along axis a.
/// Axes are ordered by fraction, ties to the lower axis; corner k steps the first k of them.
template <int D>
void simplexSteps(const double frac[D], int step[D + 1][D]) {
  for (int a = 0; a < D; ++a) {
    int rank = 0;  // axes after a in the order
    for (int b = 0; b < D; ++b)
      if (b != a) rank += a < b ? frac[a] >= frac[b] : frac[a] > frac[b];
    for (int k = 0; k <= D; ++k) step[k][a] = rank >= D - k;
  }
}

inline double quintic(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
inline double quinticDerivative(double t) { return 30.0 * t * t * (t - 1.0) * (t - 1.0); }
inline double lerp(double a, double b, double t) { return a + t * (b - a); }

inline void catmullRom(double t, double w[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (2.0 * t2 - t - t3);
  w[1] = 0.5 * (2.0 - 5.0 * t2 + 3.0 * t3);
  w[2] = 0.5 * (t + 4.0 * t2 - 3.0 * t3);
  w[3] = 0.5 * (t3 - t2);
}

inline void catmullRomDerivative(double t, double w[4]) {
  const double t2 = t * t;
  w[0] = 0.5 * (4.0 * t - 1.0 - 3.0 * t2);
  w[1] = 0.5 * (9.0 * t2 - 10.0 * t);
  w[2] = 0.5 * (1.0 + 8.0 * t - 9.0 * t2);
  w[3] = 0.5 * (3.0 * t2 - 2.0 * t);
}

/// 3D simplex noise at p (world space); fills grad (noise space) when non-null.
double simplexReference(const double p[3], const NoiseTransform& xf, double grad[3]);
/// Analytic gradient of the 3D lattice bases (value cell/linear/cubic, Perlin).
NoiseSample latticeGradientReference(Basis basis, const double p[3], const NoiseTransform& xf);

}  // namespace vdbake::noise::detail
