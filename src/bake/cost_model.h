// A fixed cost model of a bake: samples x octaves x kernel cost per kind (FieldNode::cost), plus
// each voxel's and grid's own work, so choices made from it (bake/target_error.h) do not depend
// on the machine or its load. Units: one 3D float Perlin octave evaluated once.
#pragma once

#include <cstdint>

#include "recipe/recipe.h"

namespace vdbake {

/// Double kernels against float SIMD per sample (measured ~8x on AMD EPYC, AVX-512; the model
/// keeps one fixed figure).
constexpr double kDoubleKernelCost = 8.0;

/// Modelled units one core evaluates per second, to state budgets in seconds: the issue's
/// ~100 us a voxel for the 6^3 double reference of a 6-octave Perlin recipe (marble) is
/// 216 x 8 x 6.1 units / 100 us ~ 1e8 units/s. Only for stating and capping, never for ranking.
constexpr double kModelUnitsPerSecond = 1e8;

/// Modelled cost of one voxel of `recipe` at `quality`: k^3 samples, each the program's
/// sampleCost at the band limit the quality implies plus each grid's read of its field(s), times
/// kDoubleKernelCost for double kernels; plus the voxel's own work and each grid's value
/// (field/kernel_costs.h).
double voxelCost(const Recipe& recipe, const Quality& quality);

/// voxelCost times `voxels`.
double bakeCost(const Recipe& recipe, const Quality& quality, uint64_t voxels);

}  // namespace vdbake
