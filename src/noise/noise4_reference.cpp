// Scalar double twin of noise4_simd.cpp: 4D Perlin (with periods) and 4D simplex noise, each
// with its analytic gradient (written per corner, sum of dW_c/du v_c + W_c dv_c/du, a different
// arrangement from the SIMD code's per-axis differences).

#include "noise/hash.h"
#include "noise/noise.h"
#include "noise/reference_internal.h"
#include "noise/simplex_lattice.h"

namespace vdbake::noise {
namespace {

using detail::AxisSplit;

NoiseSample4 perlin4(const double p[4], const NoiseTransform4& xf) {
  AxisSplit s[4];
  for (int a = 0; a < 4; ++a) s[a] = detail::splitAxis(p[a], xf.scale[a], xf.offset[a], xf.period[a]);
  const uint32_t seed = mixSeed(xf.seed);
  double w[4], dw[4];
  for (int a = 0; a < 4; ++a) {
    w[a] = detail::quintic(s[a].frac);
    dw[a] = detail::quinticDerivative(s[a].frac);
  }
  NoiseSample4 r;
  double c[16];  // corner m: axis a at offset (m >> a) & 1
  for (int m = 0; m < 16; ++m) {
    uint32_t key = seed;
    double d[4], wa[4], dwa[4];
    for (int a = 0; a < 4; ++a) {
      const int up = (m >> a) & 1;
      key ^= detail::cornerKey(a, s[a], up);
      d[a] = s[a].frac - up;
      wa[a] = up ? w[a] : 1.0 - w[a];
      dwa[a] = up ? dw[a] : -dw[a];
    }
    const uint32_t h = mix32(key);
    c[m] = gradientDot4(h, d[0], d[1], d[2], d[3]);
    double g[4];
    gradientVector4(h, g);
    const double weight = wa[0] * wa[1] * wa[2] * wa[3];
    for (int a = 0; a < 4; ++a) {
      double dweight = dwa[a];
      for (int q = 0; q < 4; ++q)
        if (q != a) dweight *= wa[q];
      r.d[a] += dweight * c[m] + weight * g[a];
    }
  }
  // The value interpolated along x, then y, z, w, as the SIMD kernel does.
  for (int a = 0, stride = 1; a < 4; ++a, stride *= 2)
    for (int m = 0; m < 16; m += 2 * stride) c[m] = detail::lerp(c[m], c[m + stride], w[a]);
  r.value = c[0];
  return r;
}

NoiseSample4 simplex4(const double p[4], const NoiseTransform4& xf) {
  const detail::SkewedSplit<4> s = detail::splitSkewed<4>(p, xf.scale, xf.offset, kSkew4);
  int step[5][4];
  detail::simplexSteps<4>(s.frac, step);
  const uint32_t seed = mixSeed(xf.seed);
  const double t0 = (s.frac[0] + s.frac[1] + s.frac[2] + s.frac[3]) * kUnskew4;
  NoiseSample4 r;
  for (int k = 0; k < 5; ++k) {
    double d[4], len2 = 0.0;
    uint32_t key = seed;
    for (int a = 0; a < 4; ++a) {
      d[a] = (s.frac[a] - t0) - step[k][a] + k * kUnskew4;
      len2 += d[a] * d[a];
      key ^= axisKey(a, latticeIndexOf(s.cell[a] + step[k][a]));
    }
    const double t = kSimplexRadius2 - len2;
    if (t <= 0.0) continue;
    const uint32_t h = mix32(key);
    const double gd = gradientDot4(h, d[0], d[1], d[2], d[3]);
    r.value += t * t * t * t * gd;
    double g[4];
    gradientVector4(h, g);
    for (int a = 0; a < 4; ++a) r.d[a] += t * t * t * t * g[a] - 8.0 * t * t * t * gd * d[a];
  }
  r.value *= kSimplex4Scale;
  for (double& d : r.d) d *= kSimplex4Scale;
  return r;
}

}  // namespace

NoiseSample4 evaluate4GradientReference(Basis4 basis, double x, double y, double z, double w,
                                        const NoiseTransform4& xf) {
  const double p[4] = {x, y, z, w};
  switch (basis) {
    case Basis4::kPerlin: return perlin4(p, xf);
    case Basis4::kSimplex: return simplex4(p, xf);
  }
  return {};
}

double evaluate4Reference(Basis4 basis, double x, double y, double z, double w,
                          const NoiseTransform4& xf) {
  return evaluate4GradientReference(basis, x, y, z, w, xf).value;
}

}  // namespace vdbake::noise
