// Spectral synthesis over a noise basis: fBm, turbulence and Musgrave's multifractals
// (multifractal, heterogeneous terrain, hybrid multifractal, ridged multifractal), evaluated a
// block at a time. Formulas follow Musgrave ("Texturing & Modeling", ch. 16) in the form
// Blender's Musgrave texture uses, with our per-octave decorrelation and fractional octaves.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "field/block.h"
#include "field/interval.h"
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

/// Octaves left after band limiting for samples `spacing` apart (pbrt's rule: drop octaves
/// above the Nyquist frequency, fade the last by its fraction); spec.octaves when spacing is 0.
double bandLimitedOctaves(const FractalSpec& spec, double spacing);

/// Evaluates the fractal on one block into out[kBlockSize], band limited when
/// p.bandLimitSpacing is set.
void evaluateFractal(FractalKind kind, const FractalSpec& spec, const BlockPositions& p, double* out);

/// The spec evaluateFractal() really sums for samples `spacing` apart (band limiting; spacing 0:
/// `spec` itself). Bounds use it too, so they describe the octaves that are evaluated.
FractalSpec bandLimitedSpec(FractalKind kind, const FractalSpec& spec, double spacing);

/// Modelled cost of one basis evaluation, in 3D Perlin units (a fixed table, not a timing).
double basisCost(const FractalSpec& spec);
/// Modelled cost of one sample of the fractal: octaves evaluated (band limited at `spacing`,
/// a faded last octave counted whole) times basisCost. FieldNode::cost of the fractal kinds.
double fractalSampleCost(FractalKind kind, const FractalSpec& spec, double spacing);

/// Worst-case output interval, by interval arithmetic over the octaves from the basis bound.
/// Exact for fBm; conservative for the multifractals, whose products of octaves grow
/// exponentially with the octave count (they are unbounded as octaves grow).
Interval fractalRange(FractalKind kind, const FractalSpec& spec);

/// fBm's interval over a world box at `time`: each octave's value at the box centre plus or
/// minus its Lipschitz reach, capped by its range (tight for boxes small against the octave's
/// cells, the global range otherwise). Lattice bases without `evolve`; others get fractalRange.
Interval fbmRangeInBox(const FractalSpec& spec, const double lo[3], const double hi[3], double time);

/// The shaped basis of octave `o` (its frequency, shift and seed) at every point of the block;
/// the building block of every kind above, exposed for tests.
void evaluateOctave(const FractalSpec& spec, int o, const BlockPositions& p, double* n);

/// Octave o's map into noise space at time t: frequency and shift scaled by lacunarity^o, moved
/// by velocity t, shifted and reseeded per octave (so octaves never share a lattice, even at
/// lacunarity 2); periods scale with the (integer) lacunarity. Every octave sum uses it.
noise::NoiseTransform octaveTransform(const FractalSpec& spec, int o, double time);

/// fBm (gain or H weights, any shape) and its analytic world-space gradient d[0..2] on a block.
void evaluateFbmGradient(const FractalSpec& spec, const BlockPositions& p, double* value, double* const d[3]);

/// True when `spec` samples 4D noise (evolve set on a lattice basis).
bool usesEvolve(const FractalSpec& spec);

/// Interval of one shaped basis sample of `spec`.
Interval shapedBasisRange(const FractalSpec& spec);

/// Recipe names of the fractal bases: the lattice noises, worley_f1, worley_f1_squared.
std::vector<std::string> fractalBasisNames();
/// Sets spec.basis / spec.cellular from a name; false when unknown.
bool parseFractalBasis(const std::string& name, FractalSpec* spec);

}  // namespace vdbake::field
