// Scalar double twin of simplex_simd.cpp: 3D simplex noise and its analytic gradient.

#include "noise/hash.h"
#include "noise/noise.h"
#include "noise/reference_internal.h"
#include "noise/simplex_lattice.h"

namespace vdbake::noise::detail {

double simplexReference(const double p[3], const NoiseTransform& xf, double grad[3]) {
  const SkewedSplit<3> s = splitSkewed<3>(p, xf.scale, xf.offset, kSkew3);
  int step[4][3];
  simplexSteps<3>(s.frac, step);
  const uint32_t seed = mixSeed(xf.seed);
  const double t0 = (s.frac[0] + s.frac[1] + s.frac[2]) * kUnskew3;
  double value = 0.0, g[3] = {0.0, 0.0, 0.0};
  for (int k = 0; k < 4; ++k) {
    double d[3];
    uint32_t key = seed;
    for (int a = 0; a < 3; ++a) {
      // Offset from corner k in unskewed space: (frac - step) unskewed = x0 - step + k * G.
      d[a] = (s.frac[a] - t0) - step[k][a] + k * kUnskew3;
      key ^= axisKey(a, latticeIndexOf(s.cell[a] + step[k][a]));
    }
    const uint32_t h = mix32(key);
    const double t = kSimplexRadius2 - (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    if (t <= 0.0) continue;
    const double gd = gradientDot(h, d[0], d[1], d[2]);
    value += t * t * t * t * gd;
    double gv[3];
    gradientVector(h, gv);
    for (int a = 0; a < 3; ++a) g[a] += t * t * t * t * gv[a] - 8.0 * t * t * t * gd * d[a];
  }
  if (grad)
    for (int a = 0; a < 3; ++a) grad[a] = g[a] * kSimplexScale;
  return value * kSimplexScale;
}

}  // namespace vdbake::noise::detail
