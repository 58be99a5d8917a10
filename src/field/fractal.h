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
#include "field/fractal_spec.h"
#include "field/params.h"
#include "noise/noise.h"

namespace vdbake::field {

/// Octaves left after band limiting for samples `spacing` apart (pbrt's rule: drop octaves
/// above the Nyquist frequency, fade the last by its fraction); spec.octaves when spacing is 0.
double bandLimitedOctaves(const FractalSpec& spec, double spacing);

/// Evaluates the fractal on one block into out[kBlockSize], band limited when
/// settings.bandLimitSpacing is set.
void evaluateFractal(FractalKind kind, const FractalSpec& spec, const BlockPositions& p, const EvalSettings& settings,
                     double* out);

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
/// cells, the global range otherwise). With `lattice`, the octaves whose cells are near the
/// box's size are bounded from values at a 4^3 lattice of points in the box instead, a quarter
/// of the reach each (several times tighter on leaf-sized boxes, and several times the cost).
/// Lattice bases without `evolve`; others get fractalRange.
Interval fbmRangeInBox(const FractalSpec& spec, const double lo[3], const double hi[3], double time,
                       bool lattice = true);

/// The shaped basis of octave `o` (its frequency, shift and seed) at every point of the block;
/// the building block of every kind above, exposed for tests.
void evaluateOctave(const FractalSpec& spec, int o, const BlockPositions& p, const EvalSettings& settings, double* n);

/// Octave o's map into noise space at time t (OctaveSchedule::transform, for tests).
noise::NoiseTransform octaveTransform(const FractalSpec& spec, int o, double time);

/// fBm (gain or H weights, any shape) and its analytic world-space gradient d[0..2] on a block.
void evaluateFbmGradient(const FractalSpec& spec, const BlockPositions& p, const EvalSettings& settings, double* value,
                         double* const d[3]);

/// True when `spec` samples 4D noise (evolve set on a lattice basis).
bool usesEvolve(const FractalSpec& spec);
/// The 4D basis an evolving lattice basis samples.
noise::Basis4 evolvingBasis(noise::Basis basis);

/// Interval of one shaped basis sample of `spec`.
Interval shapedBasisRange(const FractalSpec& spec);

/// Recipe names of the fractal bases: the lattice noises, worley_f1, worley_f1_squared.
std::vector<std::string> fractalBasisNames();
/// Sets spec.basis / spec.cellular from a name; false when unknown.
bool parseFractalBasis(const std::string& name, FractalSpec* spec);

}  // namespace vdbake::field
