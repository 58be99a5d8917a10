// Scalar double-precision twin of noise_simd.cpp: the same lattice split, hash and gradients,
// interpolated in double. Tests compare the SIMD kernels against it; the reference evaluator
// uses it where float rounding must not enter.

#include <algorithm>
#include <cmath>

#include "noise/hash.h"
#include "noise/noise.h"

namespace vdbake::noise {
namespace {

struct AxisSplit {
  LatticeIndex cell;
  double frac;
};

AxisSplit splitAxis(double p, double scale, double offset) {
  double u = p * scale + offset;
  if (std::isnan(u)) u = 0.0;
  u = std::clamp(u, -kMaxLatticeCoord, kMaxLatticeCoord);
  const double f = std::floor(u);
  return {splitLattice(f), u - f};
}

double quintic(double t) { return t * t * t * (t * (t * 6.0 - 15.0) + 10.0); }
double lerp(double a, double b, double t) { return a + t * (b - a); }

uint32_t cornerHash(uint32_t seed, const AxisSplit s[3], int dx, int dy, int dz) {
  return mix32(seed ^ axisKey(0, stepLattice(s[0].cell, dx)) ^ axisKey(1, stepLattice(s[1].cell, dy)) ^
               axisKey(2, stepLattice(s[2].cell, dz)));
}

double perlin(uint32_t seed, const AxisSplit s[3]) {
  double c[2][2][2];
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x)
        c[z][y][x] = gradientDot(cornerHash(seed, s, x, y, z), s[0].frac - x, s[1].frac - y,
                                 s[2].frac - z);
  const double wx = quintic(s[0].frac), wy = quintic(s[1].frac), wz = quintic(s[2].frac);
  const double y0 = lerp(lerp(c[0][0][0], c[0][0][1], wx), lerp(c[0][1][0], c[0][1][1], wx), wy);
  const double y1 = lerp(lerp(c[1][0][0], c[1][0][1], wx), lerp(c[1][1][0], c[1][1][1], wx), wy);
  return lerp(y0, y1, wz);
}

double valueLinear(uint32_t seed, const AxisSplit s[3]) {
  double c[2][2][2];
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x) c[z][y][x] = hashToValue(cornerHash(seed, s, x, y, z));
  const double y0 = lerp(lerp(c[0][0][0], c[0][0][1], s[0].frac),
                         lerp(c[0][1][0], c[0][1][1], s[0].frac), s[1].frac);
  const double y1 = lerp(lerp(c[1][0][0], c[1][0][1], s[0].frac),
                         lerp(c[1][1][0], c[1][1][1], s[0].frac), s[1].frac);
  return lerp(y0, y1, s[2].frac);
}

double valueCell(uint32_t seed, const AxisSplit s[3]) {
  return hashToValue(cornerHash(seed, s, s[0].frac >= 0.5, s[1].frac >= 0.5, s[2].frac >= 0.5));
}

void catmullRom(double t, double w[4]) {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (2.0 * t2 - t - t3);
  w[1] = 0.5 * (2.0 - 5.0 * t2 + 3.0 * t3);
  w[2] = 0.5 * (t + 4.0 * t2 - 3.0 * t3);
  w[3] = 0.5 * (t3 - t2);
}

double valueCubic(uint32_t seed, const AxisSplit s[3]) {
  double w[3][4];
  for (int a = 0; a < 3; ++a) catmullRom(s[a].frac, w[a]);
  double acc = 0.0;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x)
        acc += w[2][z] * w[1][y] * w[0][x] * hashToValue(cornerHash(seed, s, x - 1, y - 1, z - 1));
  return acc;
}

}  // namespace

double basisBound(Basis basis) {
  switch (basis) {
    case Basis::kPerlin: return kPerlinBound;
    case Basis::kValueCubic: return 1.953125;
    case Basis::kValueCell:
    case Basis::kValueLinear: return 1.0;
  }
  return 1.0;
}

std::string_view basisName(Basis basis) {
  switch (basis) {
    case Basis::kPerlin: return "perlin";
    case Basis::kValueCell: return "value_cell";
    case Basis::kValueLinear: return "value_linear";
    case Basis::kValueCubic: return "value_cubic";
  }
  return "?";
}

bool parseBasis(std::string_view name, Basis* basis) {
  for (Basis b : {Basis::kPerlin, Basis::kValueCell, Basis::kValueLinear, Basis::kValueCubic}) {
    if (basisName(b) == name) {
      *basis = b;
      return true;
    }
  }
  return false;
}

double evaluateReference(Basis basis, double x, double y, double z, const NoiseTransform& xf) {
  const AxisSplit s[3] = {splitAxis(x, xf.scale[0], xf.offset[0]),
                          splitAxis(y, xf.scale[1], xf.offset[1]),
                          splitAxis(z, xf.scale[2], xf.offset[2])};
  const uint32_t seed = mixSeed(xf.seed);
  switch (basis) {
    case Basis::kPerlin: return perlin(seed, s);
    case Basis::kValueLinear: return valueLinear(seed, s);
    case Basis::kValueCell: return valueCell(seed, s);
    case Basis::kValueCubic: return valueCubic(seed, s);
  }
  return 0.0;
}

}  // namespace vdbake::noise
