// Scalar double twin of gradient_simd.cpp: value and analytic gradient of the 3D lattice bases,
// written as the sum over corners of (gradient of the corner weight) * value + weight * (gradient
// of the corner value), a different arrangement from the SIMD code's per-axis differences.

#include "noise/hash.h"
#include "noise/noise.h"
#include "noise/reference_internal.h"

namespace vdbake::noise::detail {
namespace {

uint32_t cornerHash(uint32_t seed, const AxisSplit s[3], const int d[3]) {
  return mix32(seed ^ cornerKey(0, s[0], d[0]) ^ cornerKey(1, s[1], d[1]) ^ cornerKey(2, s[2], d[2]));
}

/// Perlin and value linear: 8 corners, weights w(f) or 1 - w(f) per axis.
NoiseSample trilinear(Basis basis, uint32_t seed, const AxisSplit s[3]) {
  const bool perlin = basis == Basis::kPerlin;
  double w[3], dw[3];
  for (int a = 0; a < 3; ++a) {
    w[a] = perlin ? quintic(s[a].frac) : s[a].frac;
    dw[a] = perlin ? quinticDerivative(s[a].frac) : 1.0;
  }
  NoiseSample r;
  for (int m = 0; m < 8; ++m) {
    const int up[3] = {m & 1, (m >> 1) & 1, m >> 2};
    double wa[3], dwa[3], d[3];
    for (int a = 0; a < 3; ++a) {
      wa[a] = up[a] ? w[a] : 1.0 - w[a];
      dwa[a] = up[a] ? dw[a] : -dw[a];
      d[a] = s[a].frac - up[a];
    }
    const uint32_t h = cornerHash(seed, s, up);
    const double v = perlin ? gradientDot(h, d[0], d[1], d[2]) : hashToValue(h);
    double g[3] = {0.0, 0.0, 0.0};
    if (perlin) gradientVector(h, g);
    const double weight = wa[0] * wa[1] * wa[2];
    r.value += weight * v;
    r.d[0] += dwa[0] * wa[1] * wa[2] * v + weight * g[0];
    r.d[1] += wa[0] * dwa[1] * wa[2] * v + weight * g[1];
    r.d[2] += wa[0] * wa[1] * dwa[2] * v + weight * g[2];
  }
  return r;
}

NoiseSample cubic(uint32_t seed, const AxisSplit s[3]) {
  double w[3][4], dw[3][4];
  for (int a = 0; a < 3; ++a) {
    catmullRom(s[a].frac, w[a]);
    catmullRomDerivative(s[a].frac, dw[a]);
  }
  NoiseSample r;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const int d[3] = {x - 1, y - 1, z - 1};
        const double v = hashToValue(cornerHash(seed, s, d));
        r.value += w[0][x] * w[1][y] * w[2][z] * v;
        r.d[0] += dw[0][x] * w[1][y] * w[2][z] * v;
        r.d[1] += w[0][x] * dw[1][y] * w[2][z] * v;
        r.d[2] += w[0][x] * w[1][y] * dw[2][z] * v;
      }
  return r;
}

}  // namespace

NoiseSample latticeGradientReference(Basis basis, const double p[3], const NoiseTransform& xf) {
  AxisSplit s[3];
  for (int a = 0; a < 3; ++a) s[a] = splitAxis(p[a], xf.scale[a], xf.offset[a], xf.period[a]);
  const uint32_t seed = mixSeed(xf.seed);
  switch (basis) {
    case Basis::kPerlin:
    case Basis::kValueLinear: return trilinear(basis, seed, s);
    case Basis::kValueCubic: return cubic(seed, s);
    case Basis::kValueCell: {
      NoiseSample r;
      r.value = evaluateReference(basis, p[0], p[1], p[2], xf);
      return r;
    }
    case Basis::kSimplex: break;
  }
  return {};
}

}  // namespace vdbake::noise::detail
