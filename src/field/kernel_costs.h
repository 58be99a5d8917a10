// The cost model's constants (bake/cost_model.h ranks --target-error's candidates by them),
// fitted from measured times by scripts/fit_cost_model --write: its output is
// src/field/kernel_costs.txt beside this file (CPU, load, the times, the rank correlation).
// Fixed here, so every machine makes the same choice. Units: one 3D float Perlin octave.
// Included only by .cpp files, so a re-fit rebuilds only them.
#pragma once

namespace vdbake::field::kernel_cost {

/// a sample's work besides its nodes and grids (positions, buffers)
constexpr double kSampleOverhead = 0.212;
/// a voxel's work whatever its samples (the leaf's buffers, the average)
constexpr double kVoxelOverhead = 0.270;
/// a grid's read of one field at one sample (a vector grid reads three)
constexpr double kGridSample = 0.217;
/// a scalar grid's value per voxel (threshold, leaf store)
constexpr double kGridScalar = 0.455;
/// a color grid's value per voxel (its ramp, three channels)
constexpr double kGridColor = 4.799;
/// a vector grid's value per voxel (three channels)
constexpr double kGridVector = 1.438;
/// a node without a model of its own (stripes, checker, shapes, constants)
constexpr double kPatternNode = 1.444;
/// an expr node's pass over its buffers, besides its ops
constexpr double kExprNode = 0.313;
/// one plain expr op (arithmetic, comparisons, min/max, floor, sqrt, ...)
constexpr double kExprOp = 0.111;
/// one library-call expr op (sin, cos, tan, asin, acos, atan, atan2, exp, log, pow)
constexpr double kExprCall = 1.928;
/// one 3D Perlin octave: the unit
constexpr double kPerlin = 1.000;
/// one 3D simplex octave
constexpr double kSimplex = 1.830;
/// one value-noise octave, nearest cell
constexpr double kValueCell = 1.194;
/// trilinear value noise
constexpr double kValueLinear = 1.707;
/// tricubic value noise (64 lattice values)
constexpr double kValueCubic = 6.529;
/// one Worley search for F1 alone (27 cells)
constexpr double kWorley = 3.546;
/// one Worley search for F2, F3, F4 or their combinations
constexpr double kWorleyF2 = 5.236;
/// one Worley search for the nearest cell's id or value
constexpr double kWorleyCell = 11.512;
/// one axis of a checker board (two floors)
constexpr double kCheckerAxis = 1.969;
/// a flame's shape besides its three fBm (taper, pow, rim)
constexpr double kFlameShape = 7.126;
/// one octave of worley_fractal or a worley_f1 basis
constexpr double kWorleyOctave = 10.858;
/// factor of a 4D (evolving) lattice against its 3D one
constexpr double kEvolve4D = 4.902;
/// factor of an fBm with its analytic gradient against the value alone
constexpr double kGradient = 4.369;

}  // namespace vdbake::field::kernel_cost
