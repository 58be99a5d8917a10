// What a fractal sums: its basis, lattice, octaves and Musgrave's parameters. Separate from
// fractal.h so the octave schedule and the parameter groups can name it without the evaluators.
#pragma once

#include <cstdint>

#include "field/params.h"
#include "noise/noise.h"

namespace vdbake::field {

/// How each basis sample is shaped before summing: n, |n| or 1 - |n| (the "ridges" basis).
enum class BasisShape { kSigned, kAbs, kRidge };

enum class FractalKind { kFbm, kMultifractal, kHeteroTerrain, kHybrid, kRidged };

/// Worley bases for fractals (Musgrave's "Voronoi distance" and "distance squared" bases).
enum class CellularBasis { kNone, kF1, kF1Squared };

struct FractalSpec {
  noise::Basis basis = noise::Basis::kPerlin;
  CellularBasis cellular = CellularBasis::kNone;  ///< when set, replaces `basis`
  BasisShape shape = BasisShape::kSigned;
  Vec3 frequency{4, 4, 4};
  Vec3 shift{0, 0, 0};    ///< noise-space translation of the first octave (lattice units)
  Vec3 velocity{0, 0, 0}; ///< world units per second the pattern moves: sampled at p - velocity t
  double octaves = 4;     ///< fractional: the last octave is faded in by the fraction
  double lacunarity = 2;  ///< frequency ratio between octaves
  double gain = 0.5;      ///< fBm: amplitude ratio; hybrid/ridged: Musgrave's weight gain
  double H = 1;           ///< amplitude of octave i is lacunarity^(-H i) (multifractals; fBm with useH)
  bool useH = false;      ///< fBm: weights from H instead of gain
  double offset = 1;      ///< Musgrave's offset (multifractals)
  double period[3] = {0, 0, 0};  ///< lattice cells of octave 0 after which it repeats (0: never)
  double evolve = 0;      ///< lattice units per second along a 4th axis: noise that changes in place
  uint32_t seed = 0;
};

/// Most octaves any fractal accepts (more is a recipe error). Why 64: octave o has frequency
/// f lacunarity^o, and at the smallest lacunarity worth summing octaves for (about 1.4) octave 64
/// is 2^31 times finer than octave 0, the whole index range of a VDB grid: past it no domain
/// resolves another octave. At lacunarity 2 octaves past about 30 are already finer than any
/// voxel; they cost time (linear, no stall: tests/bench) and alias unless band limited (draft and
/// final drop them), and where an octave's noise coordinate passes kMaxLatticeCoord it is clamped
/// to a constant, never NaN. Amplitudes are double, so gain^64 is far from subnormal.
constexpr double kMaxOctaves = 64;

}  // namespace vdbake::field
