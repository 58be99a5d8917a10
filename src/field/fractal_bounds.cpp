// The bounds of the sums in fractal.cpp: the same octave schedule, in interval arithmetic.
#include <algorithm>
#include <cmath>
#include <limits>

#include "field/fractal.h"
#include "field/octave_schedule.h"
#include "noise/precision.h"
#include "noise/worley.h"

namespace vdbake::field {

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
  const OctaveSchedule octaves(s);
  Interval sum = Interval::point(0);
  double reach = lipschitz * maxFrequency * radius;  // of octave o, lacunarity^o times this
  for (int o = 0; o < octaves.count(); ++o, reach *= s.lacunarity) {
    // Within `radius` of the centre an octave moves by at most L * frequency * radius (the
    // shapes n, |n|, 1 - |n| are 1-Lipschitz in n), and never leaves the basis range. Once the
    // reach spans the whole range the centre value cannot narrow it, so it is not computed
    // (for leaf-sized boxes that skips most octaves: the reference evaluations were the bulk
    // of the bounds pass).
    Interval local = basis;
    if (reach < basis.hi - basis.lo) {
      const noise::NoiseTransform xf = octaves.transform(o, time);
      double n = noise::evaluateReference(s.basis, center[0], center[1], center[2], xf);
      n = s.shape == BasisShape::kSigned ? n : s.shape == BasisShape::kAbs ? std::fabs(n) : 1.0 - std::fabs(n);
      // The float kernels may differ from the reference by kFloatKernelTolerance: with it the
      // bound holds for them too (and a zero reach never pins the octave to a single value).
      const double slack = reach + noise::kFloatKernelTolerance;
      local = {std::max(basis.lo, n - slack), std::min(basis.hi, n + slack)};
    }
    sum = sum + local * octaves.fbmWeight(o);
  }
  return {std::max(sum.lo, global.lo), std::min(sum.hi, global.hi)};
}

Interval shapedBasisRange(const FractalSpec& s) {
  Interval raw;
  if (s.cellular == CellularBasis::kNone) {
    const double b = usesEvolve(s) ? noise::basisBound(evolvingBasis(s.basis)) : noise::basisBound(s.basis);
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

Interval fractalRange(FractalKind kind, const FractalSpec& s) {
  const Interval n = shapedBasisRange(s);
  const OctaveSchedule octaves(s);
  const int count = octaves.count();
  auto fade = [&](int o) { return octaves.fade(o); };
  auto pwr = [&](int o) { return octaves.spectralWeight(o); };
  switch (kind) {
    case FractalKind::kFbm: {
      Interval v = Interval::point(0);
      for (int o = 0; o < count; ++o) v = v + n * octaves.fbmWeight(o);
      return v;
    }
    case FractalKind::kMultifractal: {
      Interval v = Interval::point(1);
      const int whole = octaves.whole();
      for (int o = 0; o < whole; ++o) v = v * (n * pwr(o) + s.offset);
      if (octaves.fraction() > 0) v = v * ((n * pwr(whole) + (s.offset - 1)) * octaves.fraction() + 1.0);
      return v;
    }
    case FractalKind::kHeteroTerrain: {
      Interval v = n + s.offset;
      for (int o = 1; o < count; ++o) v = v * ((n + s.offset) * (pwr(o) * fade(o)) + 1.0);
      return v;
    }
    case FractalKind::kHybrid: {
      // The first weight is 1; later weights lie in [0, 1], so each later term lies between 0
      // and its signal's extremes.
      Interval v = Interval::point(0);
      for (int o = 0; o < count; ++o) {
        const Interval signal = (n + s.offset) * (pwr(o) * fade(o));
        v = v + (o == 0 ? signal : hull(signal, Interval::point(0)));
      }
      return v;
    }
    case FractalKind::kRidged: {
      const Interval sq = square(Interval{s.offset, s.offset} + (absolute(n) * -1.0));
      Interval v = sq;
      for (int o = 1; o < count; ++o) v = v + hull(sq * (pwr(o) * fade(o)), Interval::point(0));
      return v;
    }
  }
  return n;
}

}  // namespace vdbake::field
