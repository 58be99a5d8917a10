// A mask from a signed distance grid (negative inside): 1 inside, fading to 0 over `falloff`
// world units outside, like the `shape` masks. The `level_set` and `mesh` kinds both end here.
#pragma once

#include <string>

#include <openvdb/openvdb.h>

#include "field/node.h"
#include "scene/grid_range.h"
#include "scene/sdf_mask_params.h"

namespace vdbake::scene {

/// Throws ParamError at `falloff` or `offset` when the grid's narrow band is too thin for them:
/// outside the band the grid holds its background (+b outside, -b inside for a level set), and
/// the mask must already be 0 (1) there, or it would not fade to 0 away from the surface.
void checkBandCovers(const openvdb::FloatGrid& grid, const SdfMaskParams& p);

class SdfMaskNode final : public field::FieldNode {
 public:
  /// `grid`: signed distances in world units with a linear transform.
  SdfMaskNode(openvdb::FloatGrid::ConstPtr grid, const SdfMaskParams& p);
  /// Trilinear (BoxSampler) in index space of the grid, through an accessor of this call's own.
  void evaluate(const field::BlockContext& ctx, double* out) const override;
  /// Trilinear values are convex combinations of the 8 voxels around them, so over a box they
  /// lie within the range of the voxels its index-space footprint (expanded by one) touches —
  /// whether or not the grid is an exact distance. The mask is monotonic in the distance.
  field::Interval bounds(const field::BoundsContext& box) const override;

  /// The distance the node samples at a world point (tests compare it with known shapes).
  double distance(double x, double y, double z) const;

 private:
  double maskOf(double distance) const;
  /// World to the grid's index space, each coordinate clamped to +-2^30.
  openvdb::Vec3d indexOf(double x, double y, double z) const;

  openvdb::FloatGrid::ConstPtr mGrid;
  GridRange mRange;
  SdfMaskParams mP;
  double mToIndex[4][3];  ///< the inverse of the grid's affine map, rows of OpenVDB's Mat4d
};

}  // namespace vdbake::scene
