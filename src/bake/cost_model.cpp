#include "bake/cost_model.h"

#include "field/kernel_costs.h"

namespace vdbake {

double voxelCost(const Recipe& recipe, const Quality& q) {
  namespace cost = field::kernel_cost;
  const int k = q.supersample;
  // The spacing the fields are band limited at: bakeTimeOf's rule (voxel size x band scale / k).
  const double spacing = q.bandLimit ? recipe.domain.voxelSize * q.bandScale / k : 0.0;
  double perSample = recipe.program ? recipe.program->sampleCost(spacing) : 0.0;
  // A seamless loop evaluates the program twice a sample: now and one period earlier.
  if (recipe.animation.enabled && recipe.animation.loop) perSample *= 2;
  // Per voxel, whatever the samples: the leaf's buffers, and each grid's value (a ramp's color,
  // a vector's three channels) once the samples are averaged; per sample, each field a grid reads.
  double perVoxel = cost::kVoxelOverhead;
  for (const GridSpec& g : recipe.grids) {
    perSample += cost::kGridSample * (g.kind == GridKind::kVector ? 3 : 1);
    perVoxel += g.kind == GridKind::kColor ? cost::kGridColor : g.kind == GridKind::kVector ? cost::kGridVector : cost::kGridScalar;
  }
  return static_cast<double>(k * k * k) * perSample * (q.precision == noise::Precision::kDouble ? kDoubleKernelCost : 1.0) +
         perVoxel;
}

double bakeCost(const Recipe& recipe, const Quality& quality, uint64_t voxels) {
  return voxelCost(recipe, quality) * static_cast<double>(voxels);
}

}  // namespace vdbake
