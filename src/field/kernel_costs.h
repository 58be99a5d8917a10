// The cost model's per-kind constants (bake/cost_model.h ranks --target-error's candidates by
// them), fitted from measured times by scripts/fit_cost_model --write: its output is
// src/field/kernel_costs.txt beside this file (CPU, load, the times, the rank correlation).
// Fixed here, so every machine makes the same choice. Units: one 3D float Perlin octave. Not
// fitted: an arithmetic node's cost (FieldNode::kArithmeticCost), which depends on its expression.
#pragma once

namespace vdbake::field::kernel_cost {

/// a sample's work besides its kernels (positions, buffers, grid values)
constexpr double kSampleOverhead = 2.506;
/// one 3D Perlin octave: the unit
constexpr double kPerlin = 1.000;
/// one 3D simplex octave
constexpr double kSimplex = 1.647;
/// one value-noise octave, nearest cell
constexpr double kValueCell = 1.053;
/// trilinear value noise
constexpr double kValueLinear = 1.562;
/// tricubic value noise (64 lattice values)
constexpr double kValueCubic = 6.272;
/// one Worley F1/F2 search (27 cells)
constexpr double kWorley = 7.846;
/// one octave of worley_fractal or a worley_f1 basis
constexpr double kWorleyOctave = 9.756;
/// factor of a 4D (evolving) lattice against its 3D one
constexpr double kEvolve4D = 4.516;
/// factor of an fBm with its analytic gradient against the value alone
constexpr double kGradient = 4.143;

}  // namespace vdbake::field::kernel_cost
