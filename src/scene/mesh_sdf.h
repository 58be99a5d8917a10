// A mesh's signed distance field as an OpenVDB level set (tools::meshToVolume).
#pragma once

#include <array>
#include <vector>

#include <openvdb/openvdb.h>

#include "scene/mesh_file.h"

namespace vdbake::scene {

struct MeshSdfOptions {
  double voxelSize = 0.01;
  /// World position of voxel (0, 0, 0)'s centre: the bake's first voxel centre, so distances
  /// are stored exactly where the bake samples them when the voxel sizes agree.
  std::array<double, 3> origin = {0, 0, 0};
  double halfWidth = 3;  ///< narrow band on each side of the surface, in voxels
  /// Mesh positions to world: scale, then translate.
  double scale = 1;
  std::array<double, 3> translate = {0, 0, 0};
};

/// Most voxels a narrow band may hold. Memory (~16 bytes per band voxel while OpenVDB converts)
/// and, more, time bound it: mesh-to-volume took 3-25 us per band voxel here (AMD EPYC, two
/// cores), the most for long thin triangles, so 1e8 is minutes of work at worst.
constexpr double kMaxBandVoxels = 1e8;

/// An upper bound on the voxels within `halfWidth` (index units) of the polygons at `points`
/// (index space): every such voxel lies over a face (a slab of 2 halfWidth), around an edge (a
/// cylinder) or a corner (a ball), and inside the mesh's bounding box grown by the band. A
/// needle has little area but long edges: the edge term counts it.
double bandVoxelBound(const std::vector<openvdb::Vec3d>& points, const std::vector<openvdb::Vec4I>& polygons,
                      double halfWidth);

/// The level set of a closed mesh (negative inside), background halfWidth * voxelSize. Throws
/// MeshError, before any conversion work, when the voxel size is below kMinVoxelSize, a position
/// is not finite or beyond the VDB index range, or the band bound exceeds kMaxBandVoxels; and
/// when the mesh makes no surface.
openvdb::FloatGrid::Ptr meshToSdf(const Mesh& mesh, const MeshSdfOptions& options);

}  // namespace vdbake::scene
