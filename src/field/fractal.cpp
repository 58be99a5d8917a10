#include "field/fractal.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "noise/precision.h"
#include "noise/worley.h"

namespace vdbake::field {
namespace {

/// Octave i is shifted by i times this (lattice units of that octave). With lacunarity exactly
/// 2 every octave's lattice would otherwise coincide, and Perlin fBm would be exactly 0 at every
/// integer point; shifts with irrational-looking ratios decorrelate them.
constexpr double kOctaveShift[3] = {17.6651254, 23.4012836, 19.1577731};
/// Per-octave seed step (golden-ratio increment) so octaves also draw different lattice values.
constexpr uint32_t kOctaveSeedStep = 0x9e3779b9u;
/// Hybrid multifractal stops adding octaves once the running weight falls below this (Musgrave).
constexpr double kHybridCutoff = 0.001;

}  // namespace

noise::NoiseTransform octaveTransform(const FractalSpec& s, int o, double time) {
  const double scale = std::pow(s.lacunarity, o);
  noise::NoiseTransform xf;
  for (int a = 0; a < 3; ++a) {
    xf.scale[a] = s.frequency[a] * scale;
    xf.offset[a] = (s.shift[a] - s.velocity[a] * time * s.frequency[a]) * scale + kOctaveShift[a] * o;
    xf.period[a] = static_cast<uint32_t>(std::llround(s.period[a] * scale));
  }
  xf.seed = s.seed + kOctaveSeedStep * static_cast<uint32_t>(o);
  return xf;
}

namespace {

/// The 4D version for evolving noise: w = evolve t lacunarity^o (plus the octave's shift).
noise::NoiseTransform4 octaveTransform4(const FractalSpec& s, int o, double time, double* w) {
  const noise::NoiseTransform xf = octaveTransform(s, o, time);
  noise::NoiseTransform4 xf4;
  for (int a = 0; a < 3; ++a) {
    xf4.scale[a] = xf.scale[a];
    xf4.offset[a] = xf.offset[a];
    xf4.period[a] = xf.period[a];
  }
  xf4.seed = xf.seed;
  *w = s.evolve * time * std::pow(s.lacunarity, o) + kOctaveShift[0] * o;
  return xf4;
}

noise::Basis4 basis4(noise::Basis b) { return b == noise::Basis::kSimplex ? noise::Basis4::kSimplex : noise::Basis4::kPerlin; }

/// Applies the basis shape to raw samples (n may be raw: in place); `slope` (if given) gets
/// d shape / d raw. One loop per shape, so each vectorises (a switch per element cost more than
/// the Perlin kernel).
void shapeSamples(BasisShape shape, const double* raw, double* n, double* slope) {
  switch (shape) {
    case BasisShape::kSigned:
      if (n != raw) std::copy(raw, raw + kBlockSize, n);
      if (slope) std::fill(slope, slope + kBlockSize, 1.0);
      return;
    case BasisShape::kAbs:  // slopes first: n may be raw itself
      if (slope)
        for (size_t i = 0; i < kBlockSize; ++i) slope[i] = raw[i] < 0 ? -1.0 : 1.0;
      for (size_t i = 0; i < kBlockSize; ++i) n[i] = std::fabs(raw[i]);
      return;
    case BasisShape::kRidge:
      if (slope)
        for (size_t i = 0; i < kBlockSize; ++i) slope[i] = raw[i] < 0 ? 1.0 : -1.0;
      for (size_t i = 0; i < kBlockSize; ++i) n[i] = 1.0 - std::fabs(raw[i]);
      return;
  }
}

}  // namespace

bool usesEvolve(const FractalSpec& s) { return s.evolve != 0.0 && s.cellular == CellularBasis::kNone; }

void evaluateOctave(const FractalSpec& s, int o, const BlockPositions& p, double* n) {
  // The kernels write n itself; the shape is applied in place (every shape reads raw[i] only
  // to write n[i]).
  double* raw = n;
  if (s.cellular != CellularBasis::kNone) {
    noise::WorleyParams w;
    w.squared = s.cellular == CellularBasis::kF1Squared;
    const noise::NoiseTransform xf = octaveTransform(s, o, p.time);
    for (int a = 0; a < 3; ++a) w.period[a] = xf.period[a];
    noise::NoiseTransform plain = xf;
    for (uint32_t& per : plain.period) per = 0;
    noise::evaluateWorley(p.precision, w, p.x, p.y, p.z, kBlockSize, plain, raw);
  } else if (usesEvolve(s)) {
    double w;
    const noise::NoiseTransform4 xf = octaveTransform4(s, o, p.time, &w);
    alignas(64) double ws[kBlockSize];
    std::fill(ws, ws + kBlockSize, w);
    noise::evaluate4(p.precision, basis4(s.basis), p.x, p.y, p.z, ws, kBlockSize, xf, raw);
  } else {
    noise::evaluate(p.precision, s.basis, p.x, p.y, p.z, kBlockSize, octaveTransform(s, o, p.time), raw);
  }
  shapeSamples(s.shape, raw, n, nullptr);
}

namespace {

/// Whole octaves and the fraction of the one after them.
struct OctaveCount {
  int full;
  double fraction;
};
OctaveCount splitOctaves(double octaves) {
  const double f = std::floor(octaves);
  return {static_cast<int>(f), octaves - f};
}

/// Amplitude of octave o for fBm: gain^o, or lacunarity^(-H o).
double fbmWeight(const FractalSpec& s, int o) {
  return s.useH ? std::pow(s.lacunarity, -s.H * o) : std::pow(s.gain, o);
}

/// The points of one block, with their leaf grid found once: the search costs about a quarter
/// of a Perlin octave, and every octave samples the same points. Only Perlin has a grid path.
struct OctavePoints {
  OctavePoints(const FractalSpec& s, const BlockPositions& positions) : p(positions) {
    grid = p.precision == noise::Precision::kFloat && s.basis == noise::Basis::kPerlin &&
           s.cellular == CellularBasis::kNone && !usesEvolve(s) && noise::findLeafGrid(p.x, p.y, p.z, &leaf);
  }
  const BlockPositions& p;
  bool grid = false;
  noise::LeafGrid leaf;
};

/// evaluateOctave() at `points`, bit for bit, through the leaf-grid path where there is one.
void sampleOctave(const FractalSpec& s, int o, const OctavePoints& points, double* n) {
  if (!points.grid) return evaluateOctave(s, o, points.p, n);
  alignas(64) float raw[kBlockSize];
  noise::evaluate(s.basis, points.leaf, octaveTransform(s, o, points.p.time), raw);
  std::copy(raw, raw + kBlockSize, n);
  shapeSamples(s.shape, n, n, nullptr);
}

void fbm(const FractalSpec& s, const OctavePoints& p, double* out) {
  const OctaveCount c = splitOctaves(s.octaves);
  alignas(64) double n[kBlockSize];
  for (size_t i = 0; i < kBlockSize; ++i) out[i] = 0.0;
  for (int o = 0; o < c.full + (c.fraction > 0 ? 1 : 0); ++o) {
    sampleOctave(s, o, p, n);
    const double w = fbmWeight(s, o) * (o == c.full ? c.fraction : 1.0);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] += w * n[i];
  }
}

/// value = prod_i (offset + pwr_i n_i), pwr_i = lacunarity^(-H i); the fractional octave's
/// factor is faded from 1.
void multifractal(const FractalSpec& s, const OctavePoints& p, double* out) {
  const OctaveCount c = splitOctaves(s.octaves);
  const double pwHL = std::pow(s.lacunarity, -s.H);
  alignas(64) double n[kBlockSize];
  for (size_t i = 0; i < kBlockSize; ++i) out[i] = 1.0;
  double pwr = 1.0;
  for (int o = 0; o < c.full; ++o, pwr *= pwHL) {
    sampleOctave(s, o, p, n);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] *= pwr * n[i] + s.offset;
  }
  if (c.fraction > 0) {
    sampleOctave(s, c.full, p, n);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] *= 1.0 + c.fraction * (pwr * n[i] + s.offset - 1.0);
  }
}

/// value = offset + n_0; then value += (n_i + offset) pwr_i value: rough where already high.
void heteroTerrain(const FractalSpec& s, const OctavePoints& p, double* out) {
  const OctaveCount c = splitOctaves(s.octaves);
  const double pwHL = std::pow(s.lacunarity, -s.H);
  alignas(64) double n[kBlockSize];
  sampleOctave(s, 0, p, n);
  for (size_t i = 0; i < kBlockSize; ++i) out[i] = s.offset + n[i];
  double pwr = pwHL;
  for (int o = 1; o < c.full + (c.fraction > 0 ? 1 : 0); ++o, pwr *= pwHL) {
    sampleOctave(s, o, p, n);
    const double fade = o == c.full ? c.fraction : 1.0;
    for (size_t i = 0; i < kBlockSize; ++i) out[i] += fade * (n[i] + s.offset) * pwr * out[i];
  }
}

/// signal_i = (n_i + offset) pwr_i; value += weight signal_i; weight = min(1, weight gain signal_i),
/// per point stopping for good once the weight drops to kHybridCutoff.
void hybrid(const FractalSpec& s, const OctavePoints& p, double* out) {
  const OctaveCount c = splitOctaves(s.octaves);
  const double pwHL = std::pow(s.lacunarity, -s.H);
  alignas(64) double n[kBlockSize], weight[kBlockSize];
  for (size_t i = 0; i < kBlockSize; ++i) {
    out[i] = 0.0;
    weight[i] = 1.0;
  }
  double pwr = 1.0;
  for (int o = 0; o < c.full + (c.fraction > 0 ? 1 : 0); ++o, pwr *= pwHL) {
    sampleOctave(s, o, p, n);
    const double fade = o == c.full ? c.fraction : 1.0;
    for (size_t i = 0; i < kBlockSize; ++i) {
      if (!(weight[i] > kHybridCutoff)) continue;
      const double w = std::min(weight[i], 1.0);
      const double signal = (n[i] + s.offset) * pwr;
      out[i] += fade * w * signal;
      weight[i] = w * s.gain * signal;
    }
  }
}

/// signal_i = weight_i (offset - |n_i|)^2 with weight_i = clamp(gain signal_(i-1), 0, 1):
/// sharp ridges, smoothed in the valleys.
void ridged(const FractalSpec& s, const OctavePoints& p, double* out) {
  const OctaveCount c = splitOctaves(s.octaves);
  const double pwHL = std::pow(s.lacunarity, -s.H);
  alignas(64) double n[kBlockSize], signal[kBlockSize];
  sampleOctave(s, 0, p, n);
  for (size_t i = 0; i < kBlockSize; ++i) {
    const double r = s.offset - std::fabs(n[i]);
    signal[i] = r * r;
    out[i] = signal[i];
  }
  double pwr = pwHL;
  for (int o = 1; o < c.full + (c.fraction > 0 ? 1 : 0); ++o, pwr *= pwHL) {
    sampleOctave(s, o, p, n);
    const double fade = o == c.full ? c.fraction : 1.0;
    for (size_t i = 0; i < kBlockSize; ++i) {
      const double weight = std::clamp(signal[i] * s.gain, 0.0, 1.0);
      const double r = s.offset - std::fabs(n[i]);
      signal[i] = r * r * weight;
      out[i] += fade * signal[i] * pwr;
    }
  }
}

}  // namespace

void evaluateFbmGradient(const FractalSpec& s, const BlockPositions& p, double* value, double* const d[3]) {
  const OctaveCount c = splitOctaves(s.octaves);
  for (size_t i = 0; i < kBlockSize; ++i) value[i] = d[0][i] = d[1][i] = d[2][i] = 0.0;
  alignas(64) double raw[kBlockSize], g[3][kBlockSize], n[kBlockSize], slope[kBlockSize];
  double* const grad[3] = {g[0], g[1], g[2]};
  for (int o = 0; o < c.full + (c.fraction > 0 ? 1 : 0); ++o) {
    noise::NoiseTransform xf = octaveTransform(s, o, p.time);
    if (usesEvolve(s)) {
      double w;
      const noise::NoiseTransform4 xf4 = octaveTransform4(s, o, p.time, &w);
      alignas(64) double ws[kBlockSize], dw[kBlockSize];
      std::fill(ws, ws + kBlockSize, w);
      double* const grad4[4] = {g[0], g[1], g[2], dw};
      noise::evaluate4Gradient(p.precision, basis4(s.basis), p.x, p.y, p.z, ws, kBlockSize, xf4, raw, grad4);
    } else {
      noise::evaluateGradient(p.precision, s.basis, p.x, p.y, p.z, kBlockSize, xf, raw, grad);
    }
    shapeSamples(s.shape, raw, n, slope);
    const double w = fbmWeight(s, o) * (o == c.full ? c.fraction : 1.0);
    for (size_t i = 0; i < kBlockSize; ++i) value[i] += w * n[i];
    for (int a = 0; a < 3; ++a) {
      const double k = w * xf.scale[a];  // chain rule: noise space to world space
      for (size_t i = 0; i < kBlockSize; ++i) d[a][i] += k * slope[i] * g[a][i];
    }
  }
}

Interval fbmRangeInBox(const FractalSpec& s, const double lo[3], const double hi[3], double time) {
  const Interval global = fractalRange(FractalKind::kFbm, s);
  const double lipschitz = s.cellular == CellularBasis::kNone && !usesEvolve(s) ? noise::basisLipschitz(s.basis)
                                                                               : std::numeric_limits<double>::infinity();
  if (!std::isfinite(lipschitz)) return global;
  double center[3], radius2 = 0, maxFrequency = 0;
  for (int a = 0; a < 3; ++a) {
    center[a] = 0.5 * (lo[a] + hi[a]);
    radius2 += 0.25 * (hi[a] - lo[a]) * (hi[a] - lo[a]);
    maxFrequency = std::max(maxFrequency, std::fabs(s.frequency[a]));
  }
  const double radius = std::sqrt(radius2);
  const Interval basis = shapedBasisRange(s);
  const OctaveCount c = splitOctaves(s.octaves);
  Interval sum = Interval::point(0);
  double reach = lipschitz * maxFrequency * radius;  // of octave o, lacunarity^o times this
  for (int o = 0; o < c.full + (c.fraction > 0 ? 1 : 0); ++o, reach *= s.lacunarity) {
    // Within `radius` of the centre an octave moves by at most L * frequency * radius (the
    // shapes n, |n|, 1 - |n| are 1-Lipschitz in n), and never leaves the basis range. Once the
    // reach spans the whole range the centre value cannot narrow it, so it is not computed
    // (for leaf-sized boxes that skips most octaves: the reference evaluations were the bulk
    // of the bounds pass).
    Interval local = basis;
    if (reach < basis.hi - basis.lo) {
      const noise::NoiseTransform xf = octaveTransform(s, o, time);
      double n = noise::evaluateReference(s.basis, center[0], center[1], center[2], xf);
      n = s.shape == BasisShape::kSigned ? n : s.shape == BasisShape::kAbs ? std::fabs(n) : 1.0 - std::fabs(n);
      // The float kernels may differ from the reference by kFloatKernelTolerance: with it the
      // bound holds for them too (and a zero reach never pins the octave to a single value).
      const double slack = reach + noise::kFloatKernelTolerance;
      local = {std::max(basis.lo, n - slack), std::min(basis.hi, n + slack)};
    }
    sum = sum + local * (fbmWeight(s, o) * (o == c.full ? c.fraction : 1.0));
  }
  return {std::max(sum.lo, global.lo), std::min(sum.hi, global.hi)};
}

double bandLimitedOctaves(const FractalSpec& s, double spacing) {
  if (!(spacing > 0)) return s.octaves;
  const double f = std::max({std::fabs(s.frequency[0]), std::fabs(s.frequency[1]), std::fabs(s.frequency[2])});
  if (!(f > 0) || s.lacunarity <= 1.0) return s.octaves;
  // Octave o has frequency f lacunarity^o; samples `spacing` apart resolve up to 1 / (2 spacing)
  // (Nyquist). The pbrt rule: keep octaves below that, the last one faded by its fraction.
  const double limit = std::log(1.0 / (2.0 * spacing * f)) / std::log(s.lacunarity) + 1.0;
  return std::clamp(limit, 0.0, s.octaves);
}

FractalSpec bandLimitedSpec(FractalKind kind, const FractalSpec& spec, double spacing) {
  if (!(spacing > 0)) return spec;
  FractalSpec limited = spec;
  // The multifractals need their first whole octave.
  limited.octaves = std::max(kind == FractalKind::kFbm ? 0.0 : std::min(1.0, spec.octaves),
                             bandLimitedOctaves(spec, spacing));
  return limited;
}

double basisCost(const FractalSpec& s) {
  // Relative kernel work per sample: lattice points touched and the arithmetic per point.
  if (s.cellular != CellularBasis::kNone) return 3.0;  // 27 cells searched
  switch (s.basis) {
    case noise::Basis::kValueCell: return 0.3;
    case noise::Basis::kValueLinear: return 0.6;
    case noise::Basis::kValueCubic: return 2.5;  // 64 lattice values
    case noise::Basis::kPerlin: return 1.0;
    case noise::Basis::kSimplex: return 1.2;
  }
  return 1.0;
}

double fractalSampleCost(FractalKind kind, const FractalSpec& spec, double spacing) {
  const double octaves = std::ceil(bandLimitedSpec(kind, spec, spacing).octaves);
  return std::max(1.0, octaves) * basisCost(spec) * (spec.evolve != 0 ? 2.0 : 1.0);  // 4D: 16 corners, not 8
}

void evaluateFractal(FractalKind kind, const FractalSpec& specIn, const BlockPositions& p, double* out) {
  const FractalSpec spec = bandLimitedSpec(kind, specIn, p.bandLimitSpacing);
  const OctavePoints points(spec, p);
  switch (kind) {
    case FractalKind::kFbm: return fbm(spec, points, out);
    case FractalKind::kMultifractal: return multifractal(spec, points, out);
    case FractalKind::kHeteroTerrain: return heteroTerrain(spec, points, out);
    case FractalKind::kHybrid: return hybrid(spec, points, out);
    case FractalKind::kRidged: return ridged(spec, points, out);
  }
}

Interval shapedBasisRange(const FractalSpec& s) {
  Interval raw;
  if (s.cellular == CellularBasis::kNone) {
    const double b = usesEvolve(s) ? noise::basisBound(basis4(s.basis)) : noise::basisBound(s.basis);
    raw = {-b, b};
  } else {
    noise::WorleyParams w;
    w.squared = s.cellular == CellularBasis::kF1Squared;
    const noise::WorleyRange r = noise::worleyOutputRange(w);
    raw = {r.lo, r.hi};
  }
  // The exact function's range, widened by what the float kernels may differ from it, so the
  // fractal bounds hold for float bakes too (scaled by the octave weights as they sum).
  raw = {raw.lo - noise::kFloatKernelTolerance, raw.hi + noise::kFloatKernelTolerance};
  switch (s.shape) {
    case BasisShape::kSigned: return raw;
    case BasisShape::kAbs: return absolute(raw);
    case BasisShape::kRidge: {
      const Interval a = absolute(raw);
      return {1 - a.hi, 1 - a.lo};
    }
  }
  return raw;
}

std::vector<std::string> fractalBasisNames() {
  std::vector<std::string> names;
  for (noise::Basis b : {noise::Basis::kPerlin, noise::Basis::kSimplex, noise::Basis::kValueCell,
                         noise::Basis::kValueLinear, noise::Basis::kValueCubic})
    names.emplace_back(noise::basisName(b));
  names.push_back("worley_f1");
  names.push_back("worley_f1_squared");
  return names;
}

bool parseFractalBasis(const std::string& name, FractalSpec* spec) {
  spec->cellular = name == "worley_f1"           ? CellularBasis::kF1
                   : name == "worley_f1_squared" ? CellularBasis::kF1Squared
                                                 : CellularBasis::kNone;
  return spec->cellular != CellularBasis::kNone || noise::parseBasis(name, &spec->basis);
}

Interval fractalRange(FractalKind kind, const FractalSpec& s) {
  const Interval n = shapedBasisRange(s);
  const OctaveCount c = splitOctaves(s.octaves);
  const int count = c.full + (c.fraction > 0 ? 1 : 0);
  const double pwHL = std::pow(s.lacunarity, -s.H);
  auto fade = [&](int o) { return o == c.full ? c.fraction : 1.0; };
  switch (kind) {
    case FractalKind::kFbm: {
      Interval v = Interval::point(0);
      for (int o = 0; o < count; ++o) v = v + n * (fbmWeight(s, o) * fade(o));
      return v;
    }
    case FractalKind::kMultifractal: {
      Interval v = Interval::point(1);
      double pwr = 1;
      for (int o = 0; o < c.full; ++o, pwr *= pwHL) v = v * (n * pwr + s.offset);
      if (c.fraction > 0) v = v * ((n * pwr + (s.offset - 1)) * c.fraction + 1.0);
      return v;
    }
    case FractalKind::kHeteroTerrain: {
      Interval v = n + s.offset;
      double pwr = pwHL;
      for (int o = 1; o < count; ++o, pwr *= pwHL) v = v * ((n + s.offset) * (pwr * fade(o)) + 1.0);
      return v;
    }
    case FractalKind::kHybrid: {
      // The first weight is 1; later weights lie in [0, 1], so each later term lies between 0
      // and its signal's extremes.
      Interval v = Interval::point(0);
      double pwr = 1;
      for (int o = 0; o < count; ++o, pwr *= pwHL) {
        const Interval signal = (n + s.offset) * (pwr * fade(o));
        v = v + (o == 0 ? signal : hull(signal, Interval::point(0)));
      }
      return v;
    }
    case FractalKind::kRidged: {
      const Interval sq = square(Interval{s.offset, s.offset} + (absolute(n) * -1.0));
      Interval v = sq;
      double pwr = pwHL;
      for (int o = 1; o < count; ++o, pwr *= pwHL) v = v + hull(sq * (pwr * fade(o)), Interval::point(0));
      return v;
    }
  }
  return n;
}

}  // namespace vdbake::field
