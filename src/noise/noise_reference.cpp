// Scalar double-precision twin of noise_simd.cpp: the same lattice split, hash and gradients,
// interpolated in double. Tests compare the SIMD kernels against it; the reference evaluator
// uses it where float rounding must not enter. Also the basis tables (names, bounds).
//
// How the bounds in noise.h were found: for a fixed point, every corner's hash is independent,
// so the worst case over all hashes is sum_c K_c(p) * max_g (g . d_c(p)) (K_c >= 0 the corner's
// weight; max_g g . d = the sum of the two (3D) or three (4D) largest |d_c| components). That
// function of p was evaluated on a dense grid over one cell (up to 160^3 in 3D, 56^4 in 4D; for
// simplex the skewed unit cell, which holds all D! simplices, in one run and the unit cube of u
// in the other), and the best few hundred grid points refined by coordinate and shrinking random
// searches to 1e-12. Both runs agreed to 10 digits, and the same procedure gives 1.0363538 for 3D
// Perlin (the documented kPerlinBound). The Lipschitz constants come the same way from the max
// over p and unit directions e of sum_c max_g e . grad(K_c (g . d_c)) (random starts in (p, e),
// refined; two runs with different seeds agreed to 8 digits). Tests re-check all of them.

#include <cmath>
#include <limits>

#include "noise/hash.h"
#include "noise/noise.h"
#include "noise/reference_internal.h"

namespace vdbake::noise {
namespace {

using detail::AxisSplit;
using detail::cornerKey;
using detail::lerp;

uint32_t cornerHash(uint32_t seed, const AxisSplit s[3], int dx, int dy, int dz) {
  return mix32(seed ^ cornerKey(0, s[0], dx) ^ cornerKey(1, s[1], dy) ^ cornerKey(2, s[2], dz));
}

double perlin(uint32_t seed, const AxisSplit s[3]) {
  double c[2][2][2];
  for (int z = 0; z < 2; ++z)
    for (int y = 0; y < 2; ++y)
      for (int x = 0; x < 2; ++x)
        c[z][y][x] = gradientDot(cornerHash(seed, s, x, y, z), s[0].frac - x, s[1].frac - y,
                                 s[2].frac - z);
  const double wx = detail::quintic(s[0].frac), wy = detail::quintic(s[1].frac),
               wz = detail::quintic(s[2].frac);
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

double valueCubic(uint32_t seed, const AxisSplit s[3]) {
  double w[3][4];
  for (int a = 0; a < 3; ++a) detail::catmullRom(s[a].frac, w[a]);
  double acc = 0.0;
  for (int z = 0; z < 4; ++z)
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x)
        acc += w[2][z] * w[1][y] * w[0][x] * hashToValue(cornerHash(seed, s, x - 1, y - 1, z - 1));
  return acc;
}

constexpr Basis kBases[] = {Basis::kPerlin, Basis::kValueCell, Basis::kValueLinear,
                            Basis::kValueCubic, Basis::kSimplex};
constexpr Basis4 kBases4[] = {Basis4::kPerlin, Basis4::kSimplex};

}  // namespace

double basisBound(Basis basis) {
  switch (basis) {
    case Basis::kPerlin: return kPerlinBound;
    case Basis::kSimplex: return kSimplexBound;
    case Basis::kValueCubic: return 1.953125;
    case Basis::kValueCell:
    case Basis::kValueLinear: return 1.0;
  }
  return 1.0;
}

double basisBound(Basis4 basis) {
  switch (basis) {
    case Basis4::kPerlin: return kPerlin4Bound;
    case Basis4::kSimplex: return kSimplex4Bound;
  }
  return 1.0;
}

// The Lipschitz constants (sup |grad n| over all hash values, noise space, rounded up; found as
// the note at the top of this file says) sit at the cell centre for Perlin (3.75 in 3D, 5.625
// in 4D) and value cubic (4.6875 = 3 * 1.25^2 along an axis: at t = 1/2 the Catmull-Rom weights
// sum to 1.25 in modulus, their derivatives to 3); at a lattice corner for value linear
// (2 sqrt(3)); 6.9596 / 6.8984 for simplex. Value cell is a step function: unbounded.
double basisLipschitz(Basis basis) {
  switch (basis) {
    case Basis::kPerlin: return 3.75;
    case Basis::kSimplex: return 6.9597;
    case Basis::kValueCubic: return 4.6875;
    case Basis::kValueLinear: return 3.4642;
    case Basis::kValueCell: return std::numeric_limits<double>::infinity();
  }
  return std::numeric_limits<double>::infinity();
}

double basisLipschitz(Basis4 basis) {
  switch (basis) {
    case Basis4::kPerlin: return 5.625;
    case Basis4::kSimplex: return 6.8985;
  }
  return std::numeric_limits<double>::infinity();
}

bool basisSupportsPeriod(Basis basis) { return basis != Basis::kSimplex; }
bool basisSupportsPeriod(Basis4 basis) { return basis == Basis4::kPerlin; }

std::string_view basisName(Basis basis) {
  switch (basis) {
    case Basis::kPerlin: return "perlin";
    case Basis::kValueCell: return "value_cell";
    case Basis::kValueLinear: return "value_linear";
    case Basis::kValueCubic: return "value_cubic";
    case Basis::kSimplex: return "simplex";
  }
  return "?";
}

std::string_view basisName(Basis4 basis) {
  switch (basis) {
    case Basis4::kPerlin: return "perlin";
    case Basis4::kSimplex: return "simplex";
  }
  return "?";
}

bool parseBasis(std::string_view name, Basis* basis) {
  for (Basis b : kBases) {
    if (basisName(b) == name) {
      *basis = b;
      return true;
    }
  }
  return false;
}

bool parseBasis(std::string_view name, Basis4* basis) {
  for (Basis4 b : kBases4) {
    if (basisName(b) == name) {
      *basis = b;
      return true;
    }
  }
  return false;
}

double evaluateReference(Basis basis, double x, double y, double z, const NoiseTransform& xf) {
  if (basis == Basis::kSimplex) {
    const double p[3] = {x, y, z};
    return detail::simplexReference(p, xf, nullptr);
  }
  const AxisSplit s[3] = {detail::splitAxis(x, xf.scale[0], xf.offset[0], xf.period[0]),
                          detail::splitAxis(y, xf.scale[1], xf.offset[1], xf.period[1]),
                          detail::splitAxis(z, xf.scale[2], xf.offset[2], xf.period[2])};
  const uint32_t seed = mixSeed(xf.seed);
  switch (basis) {
    case Basis::kPerlin: return perlin(seed, s);
    case Basis::kValueLinear: return valueLinear(seed, s);
    case Basis::kValueCell: return valueCell(seed, s);
    case Basis::kValueCubic: return valueCubic(seed, s);
    case Basis::kSimplex: break;
  }
  return 0.0;
}

NoiseSample evaluateGradientReference(Basis basis, double x, double y, double z,
                                      const NoiseTransform& xf) {
  const double p[3] = {x, y, z};
  if (basis != Basis::kSimplex) return detail::latticeGradientReference(basis, p, xf);
  NoiseSample r;
  r.value = detail::simplexReference(p, xf, r.d);
  return r;
}

}  // namespace vdbake::noise
