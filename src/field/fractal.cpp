#include "field/fractal.h"

#include <algorithm>
#include <cmath>

#include "field/kernel_costs.h"
#include "field/octave_schedule.h"
#include "noise/precision.h"
#include "noise/worley.h"

namespace vdbake::field {
namespace {

/// Hybrid multifractal stops adding octaves once the running weight falls below this (Musgrave).
constexpr double kHybridCutoff = 0.001;

}  // namespace

noise::NoiseTransform octaveTransform(const FractalSpec& s, int o, double time) {
  return OctaveSchedule(s).transform(o, time);
}

namespace {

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

noise::Basis4 evolvingBasis(noise::Basis b) {
  return b == noise::Basis::kSimplex ? noise::Basis4::kSimplex : noise::Basis4::kPerlin;
}

namespace {

/// evaluateOctave() with the schedule built once per block, not once per octave.
void shapedOctave(const FractalSpec& s, const OctaveSchedule& octaves, int o, const BlockPositions& p,
                  const EvalSettings& e, double* n) {
  // The kernels write n itself; the shape is applied in place (every shape reads raw[i] only
  // to write n[i]).
  double* raw = n;
  if (s.cellular != CellularBasis::kNone) {
    noise::WorleyParams w;
    w.squared = s.cellular == CellularBasis::kF1Squared;
    const noise::NoiseTransform xf = octaves.transform(o, e.time);
    for (int a = 0; a < 3; ++a) w.period[a] = xf.period[a];
    noise::NoiseTransform plain = xf;
    for (uint32_t& per : plain.period) per = 0;
    noise::evaluateWorley(e.precision, w, p.x, p.y, p.z, kBlockSize, plain, raw);
  } else if (usesEvolve(s)) {
    double w;
    const noise::NoiseTransform4 xf = octaves.transform4(o, e.time, &w);
    alignas(64) double ws[kBlockSize];
    std::fill(ws, ws + kBlockSize, w);
    noise::evaluate4(e.precision, evolvingBasis(s.basis), p.x, p.y, p.z, ws, kBlockSize, xf, raw);
  } else {
    noise::evaluate(e.precision, s.basis, p.x, p.y, p.z, kBlockSize, octaves.transform(o, e.time), raw);
  }
  shapeSamples(s.shape, raw, n, nullptr);
}

/// The points of one block and the octaves summed over them, with the points' leaf grid found
/// once: the search costs about a quarter of a Perlin octave, and every octave samples the same
/// points. Perlin and simplex have grid paths.
struct OctavePoints {
  OctavePoints(const FractalSpec& s, const BlockPositions& positions, const EvalSettings& settings)
      : spec(s), octaves(s), p(positions), e(settings) {
    grid = e.precision == noise::Precision::kFloat && (s.basis == noise::Basis::kPerlin || s.basis == noise::Basis::kSimplex) &&
           s.cellular == CellularBasis::kNone && !usesEvolve(s) && noise::findLeafGrid(p.x, p.y, p.z, &leaf);
  }
  const FractalSpec& spec;
  const OctaveSchedule octaves;
  const BlockPositions& p;
  const EvalSettings& e;
  bool grid = false;
  noise::LeafGrid leaf;
};

/// Octave o's shaped basis at `points`, through the leaf-grid path where there is one (bit for bit
/// the per-point path for Perlin and value noise; simplex's skews once per leaf: noise.h).
void sampleOctave(const OctavePoints& points, int o, double* n) {
  const FractalSpec& s = points.spec;
  if (!points.grid) return shapedOctave(s, points.octaves, o, points.p, points.e, n);
  alignas(64) float raw[kBlockSize];
  noise::evaluate(s.basis, points.leaf, points.octaves.transform(o, points.e.time), raw);
  std::copy(raw, raw + kBlockSize, n);
  shapeSamples(s.shape, n, n, nullptr);
}

void fbm(const OctavePoints& p, double* out) {
  const OctaveSchedule& octaves = p.octaves;
  for (size_t i = 0; i < kBlockSize; ++i) out[i] = 0.0;
  const FractalSpec& s = p.spec;
  if (s.shape == BasisShape::kSigned && s.cellular == CellularBasis::kNone && !usesEvolve(s)) {
    // Plain fBm, the common case: each octave is weighted into the sum by the kernel's own SIMD
    // target while it is in L1, in place of a copy to double and a scalar pass (same bits).
    for (int o = 0; o < octaves.count(); ++o) {
      const noise::NoiseTransform xf = octaves.transform(o, p.e.time);
      if (p.grid)
        noise::accumulate(s.basis, p.leaf, xf, octaves.fbmWeight(o), out);
      else
        noise::accumulate(p.e.precision, s.basis, p.p.x, p.p.y, p.p.z, kBlockSize, xf, octaves.fbmWeight(o), out);
    }
    return;
  }
  alignas(64) double n[kBlockSize];
  for (int o = 0; o < octaves.count(); ++o) {
    sampleOctave(p, o, n);
    const double w = octaves.fbmWeight(o);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] += w * n[i];
  }
}

/// value = prod_i (offset + pwr_i n_i), pwr_i = lacunarity^(-H i); the fractional octave's
/// factor is faded from 1.
void multifractal(const OctavePoints& p, double* out) {
  const FractalSpec& s = p.spec;
  const OctaveSchedule& octaves = p.octaves;
  alignas(64) double n[kBlockSize];
  for (size_t i = 0; i < kBlockSize; ++i) out[i] = 1.0;
  for (int o = 0; o < octaves.whole(); ++o) {
    sampleOctave(p, o, n);
    const double pwr = octaves.spectralWeight(o);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] *= pwr * n[i] + s.offset;
  }
  if (octaves.fraction() > 0) {
    const int o = octaves.whole();
    sampleOctave(p, o, n);
    const double pwr = octaves.spectralWeight(o), fraction = octaves.fraction();
    for (size_t i = 0; i < kBlockSize; ++i) out[i] *= 1.0 + fraction * (pwr * n[i] + s.offset - 1.0);
  }
}

/// value = offset + n_0; then value += (n_i + offset) pwr_i value: rough where already high.
void heteroTerrain(const OctavePoints& p, double* out) {
  const FractalSpec& s = p.spec;
  const OctaveSchedule& octaves = p.octaves;
  alignas(64) double n[kBlockSize];
  sampleOctave(p, 0, n);
  for (size_t i = 0; i < kBlockSize; ++i) out[i] = s.offset + n[i];
  for (int o = 1; o < octaves.count(); ++o) {
    sampleOctave(p, o, n);
    const double fade = octaves.fade(o), pwr = octaves.spectralWeight(o);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] += fade * (n[i] + s.offset) * pwr * out[i];
  }
}

/// signal_i = (n_i + offset) pwr_i; value += weight signal_i; weight = min(1, weight gain signal_i),
/// per point stopping for good once the weight drops to kHybridCutoff.
void hybrid(const OctavePoints& p, double* out) {
  const FractalSpec& s = p.spec;
  const OctaveSchedule& octaves = p.octaves;
  alignas(64) double n[kBlockSize], weight[kBlockSize];
  for (size_t i = 0; i < kBlockSize; ++i) {
    out[i] = 0.0;
    weight[i] = 1.0;
  }
  for (int o = 0; o < octaves.count(); ++o) {
    sampleOctave(p, o, n);
    const double fade = octaves.fade(o), pwr = octaves.spectralWeight(o);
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
void ridged(const OctavePoints& p, double* out) {
  const FractalSpec& s = p.spec;
  const OctaveSchedule& octaves = p.octaves;
  alignas(64) double n[kBlockSize], signal[kBlockSize];
  sampleOctave(p, 0, n);
  for (size_t i = 0; i < kBlockSize; ++i) {
    const double r = s.offset - std::fabs(n[i]);
    signal[i] = r * r;
    out[i] = signal[i];
  }
  for (int o = 1; o < octaves.count(); ++o) {
    sampleOctave(p, o, n);
    const double fade = octaves.fade(o), pwr = octaves.spectralWeight(o);
    for (size_t i = 0; i < kBlockSize; ++i) {
      const double weight = std::clamp(signal[i] * s.gain, 0.0, 1.0);
      const double r = s.offset - std::fabs(n[i]);
      signal[i] = r * r * weight;
      out[i] += fade * signal[i] * pwr;
    }
  }
}

}  // namespace

void evaluateOctave(const FractalSpec& s, int o, const BlockPositions& p, const EvalSettings& e, double* n) {
  shapedOctave(s, OctaveSchedule(s), o, p, e, n);
}

void evaluateFbmGradient(const FractalSpec& s, const BlockPositions& p, const EvalSettings& e, double* value,
                         double* const d[3]) {
  const OctaveSchedule octaves(s);
  for (size_t i = 0; i < kBlockSize; ++i) value[i] = d[0][i] = d[1][i] = d[2][i] = 0.0;
  alignas(64) double raw[kBlockSize], g[3][kBlockSize], n[kBlockSize], slope[kBlockSize];
  double* const grad[3] = {g[0], g[1], g[2]};
  for (int o = 0; o < octaves.count(); ++o) {
    noise::NoiseTransform xf = octaves.transform(o, e.time);
    if (usesEvolve(s)) {
      double w;
      const noise::NoiseTransform4 xf4 = octaves.transform4(o, e.time, &w);
      alignas(64) double ws[kBlockSize], dw[kBlockSize];
      std::fill(ws, ws + kBlockSize, w);
      double* const grad4[4] = {g[0], g[1], g[2], dw};
      noise::evaluate4Gradient(e.precision, evolvingBasis(s.basis), p.x, p.y, p.z, ws, kBlockSize, xf4, raw, grad4);
    } else {
      noise::evaluateGradient(e.precision, s.basis, p.x, p.y, p.z, kBlockSize, xf, raw, grad);
    }
    shapeSamples(s.shape, raw, n, slope);
    const double w = octaves.fbmWeight(o);
    for (size_t i = 0; i < kBlockSize; ++i) value[i] += w * n[i];
    for (int a = 0; a < 3; ++a) {
      const double k = w * xf.scale[a];  // chain rule: noise space to world space
      for (size_t i = 0; i < kBlockSize; ++i) d[a][i] += k * slope[i] * g[a][i];
    }
  }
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
  // The constants are fitted from measured times (field/kernel_costs.h).
  if (s.cellular != CellularBasis::kNone) return kernel_cost::kWorleyOctave;  // 27 cells searched
  switch (s.basis) {
    case noise::Basis::kValueCell: return kernel_cost::kValueCell;
    case noise::Basis::kValueLinear: return kernel_cost::kValueLinear;
    case noise::Basis::kValueCubic: return kernel_cost::kValueCubic;  // 64 lattice values
    case noise::Basis::kPerlin: return kernel_cost::kPerlin;
    case noise::Basis::kSimplex: return kernel_cost::kSimplex;
  }
  return kernel_cost::kPerlin;
}

double fractalSampleCost(FractalKind kind, const FractalSpec& spec, double spacing) {
  const double octaves = std::ceil(bandLimitedSpec(kind, spec, spacing).octaves);
  return std::max(1.0, octaves) * basisCost(spec) * (spec.evolve != 0 ? kernel_cost::kEvolve4D : 1.0);  // 4D: 16 corners, not 8
}

void evaluateFractal(FractalKind kind, const FractalSpec& specIn, const BlockPositions& p, const EvalSettings& e,
                     double* out) {
  const FractalSpec spec = bandLimitedSpec(kind, specIn, e.bandLimitSpacing);
  const OctavePoints points(spec, p, e);
  switch (kind) {
    case FractalKind::kFbm: return fbm(points, out);
    case FractalKind::kMultifractal: return multifractal(points, out);
    case FractalKind::kHeteroTerrain: return heteroTerrain(points, out);
    case FractalKind::kHybrid: return hybrid(points, out);
    case FractalKind::kRidged: return ridged(points, out);
  }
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

}  // namespace vdbake::field
