#include "bake/cost_model.h"

namespace vdbake {

double voxelCost(const Recipe& recipe, const Quality& q) {
  const int k = q.supersample;
  // The spacing the fields are band limited at: bakeTimeOf's rule (voxel size x band scale / k).
  const double spacing = q.bandLimit ? recipe.domain.voxelSize * q.bandScale / k : 0.0;
  const double perSample = recipe.program ? recipe.program->sampleCost(spacing) : 0.0;
  return static_cast<double>(k * k * k) * perSample * (q.precision == noise::Precision::kDouble ? kDoubleKernelCost : 1.0);
}

double bakeCost(const Recipe& recipe, const Quality& quality, uint64_t voxels) {
  return voxelCost(recipe, quality) * static_cast<double>(voxels);
}

}  // namespace vdbake
