// The bounds of the sums in fractal.cpp: the same octave schedule, in interval arithmetic.
#include <algorithm>
#include <cmath>
#include <limits>

#include "field/fractal.h"
#include "field/octave_schedule.h"
#include "noise/precision.h"
#include "noise/worley.h"

namespace vdbake::field {

namespace {

/// Sub-boxes per axis of the lattice that bounds the low octaves (see fbmRangeInBox): 4^3
/// points, so each point stands for a sub-box a quarter of the box's half-diagonal across.
/// Measured on recipes/bench/sparse.toml (leaves evaluated / leaves holding an active voxel):
/// 2^3 points 1.70, 3^3 1.55, 4^3 1.45, 6^3 1.36 (3.4x the points of 4^3), in a scratch model
/// of this bound (the bake with it: 1.44).
constexpr int kLattice = 4;
constexpr int kLatticePoints = kLattice * kLattice * kLattice;

double shaped(double n, BasisShape shape) {
  return shape == BasisShape::kSigned ? n : shape == BasisShape::kAbs ? std::fabs(n) : 1.0 - std::fabs(n);
}

}  // namespace

Interval fbmRangeInBox(const FractalSpec& s, const double lo[3], const double hi[3], double time, bool lattice) {
  const double lipschitz = s.cellular == CellularBasis::kNone && !usesEvolve(s) ? noise::basisLipschitz(s.basis)
                                                                               : std::numeric_limits<double>::infinity();
  if (!std::isfinite(lipschitz)) return fractalRange(FractalKind::kFbm, s);
  double center[3], radius2 = 0;
  for (int a = 0; a < 3; ++a) {
    center[a] = 0.5 * (lo[a] + hi[a]);
    const double half = 0.5 * (hi[a] - lo[a]) * s.frequency[a];
    radius2 += half * half;
  }
  const Interval basis = shapedBasisRange(s);
  const double width = basis.hi - basis.lo;
  const OctaveSchedule octaves(s);
  Interval global = Interval::point(0);  // fractalRange(kFbm), from this schedule
  for (int o = 0; o < octaves.count(); ++o) global = global + basis * octaves.fbmWeight(o);
  // Each octave is bounded one of three ways, by its Lipschitz reach over the box, L times the
  // box's half-diagonal in its noise space (the shapes n, |n|, 1 - |n| are 1-Lipschitz in n):
  // - reach <= width / 8: its value at the box centre, plus or minus the reach;
  // - reach <= kLattice * width / 2: from its values at the centres of the box's kLattice^3
  //   sub-boxes, each plus or minus the reach over its sub-box (a kLattice-th of the box's),
  //   summed point by point with the other such octaves, so the sum's maximum over the points
  //   counts, not the sum of each octave's maximum;
  // - otherwise (its cells are small next to the box): its whole range.
  // Where the loss was before (recipes/bench/sparse.toml, 8-voxel leaves): octaves 0-2 at the
  // box centre had reaches of 0.36-1.4 of their +-1.04 range against true ranges over the leaf
  // of 0.2-0.7, so the bound was about 6x the fBm's true range there; the lattice cuts the reach
  // of those octaves 4x for 64 float-kernel samples each (the scalar reference at the centre
  // costs about as much as 20 of them).
  Interval sum = Interval::point(0);
  int latticeOctaves = 0;
  alignas(64) double px[kLatticePoints], py[kLatticePoints], pz[kLatticePoints];
  alignas(64) double latticeLo[kLatticePoints], latticeHi[kLatticePoints];
  alignas(64) double values[kLatticePoints];
  // Octave o's noise space is the world scaled by frequency lacunarity^o (OctaveSchedule::
  // transform, which costs a pow: it is only called for the octaves that are evaluated). The
  // running product may differ from the pow by rounding, far below the slack.
  double reach = lipschitz * std::sqrt(radius2);
  for (int o = 0; o < octaves.count(); ++o, reach *= std::fabs(s.lacunarity)) {
    const double weight = octaves.fbmWeight(o);
    if (!(reach <= (lattice ? kLattice * 0.5 : 1.0) * width)) {  // also for a NaN reach: nothing is known
      sum = sum + basis * weight;
      continue;
    }
    const noise::NoiseTransform xf = octaves.transform(o, time);
    if (reach <= 0.125 * width || !lattice) {
      const double n = shaped(noise::evaluateReference(s.basis, center[0], center[1], center[2], xf), s.shape);
      // The float kernels may differ from the reference by kFloatKernelTolerance: with it the
      // bound holds for them too (and a zero reach never pins the octave to a single value).
      // The lattice below allows three times that; so does this, so that a box's bound holds
      // its sub-boxes' (the leaf count of --dry-run equals the bake's).
      const double slack = reach + 3 * noise::kFloatKernelTolerance;
      sum = sum + Interval{std::max(basis.lo, n - slack), std::min(basis.hi, n + slack)} * weight;
      continue;
    }
    if (latticeOctaves++ == 0) {
      for (int i = 0, p = 0; i < kLattice; ++i)
        for (int j = 0; j < kLattice; ++j)
          for (int k = 0; k < kLattice; ++k, ++p) {
            px[p] = lo[0] + (hi[0] - lo[0]) * ((i + 0.5) / kLattice);
            py[p] = lo[1] + (hi[1] - lo[1]) * ((j + 0.5) / kLattice);
            pz[p] = lo[2] + (hi[2] - lo[2]) * ((k + 0.5) / kLattice);
            latticeLo[p] = latticeHi[p] = 0;
          }
    }
    // Every point of the box lies in the sub-box of some lattice point, within 1/kLattice of the
    // box's half-diagonal (up to rounding of the point positions, far below the slack). The
    // float kernel's value at the point is within the tolerance of the exact one, and the
    // kernel's at any voxel within it again: twice the tolerance, and one more for rounding.
    noise::evaluate(noise::Precision::kFloat, s.basis, px, py, pz, kLatticePoints, xf, values);
    const double slack = reach / kLattice + 3 * noise::kFloatKernelTolerance;
    for (int p = 0; p < kLatticePoints; ++p) {
      const double n = shaped(values[p], s.shape);
      const Interval v = Interval{std::max(basis.lo, n - slack), std::min(basis.hi, n + slack)} * weight;
      latticeLo[p] += v.lo;
      latticeHi[p] += v.hi;
    }
  }
  if (latticeOctaves > 0) {
    Interval points{latticeLo[0], latticeHi[0]};
    for (int p = 1; p < kLatticePoints; ++p) points = hull(points, Interval{latticeLo[p], latticeHi[p]});
    sum = sum + points;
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
