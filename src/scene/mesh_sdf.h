// A mesh's signed distance field as an OpenVDB level set (tools::meshToVolume).
#pragma once

#include <array>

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

/// Upper bound on the narrow band's voxels: its float values must fit in memory with room.
constexpr double kMaxBandVoxels = 1e9;

/// The level set of a closed mesh (negative inside), background halfWidth * voxelSize. Throws
/// MeshError when the band would exceed kMaxBandVoxels or the mesh makes no surface.
openvdb::FloatGrid::Ptr meshToSdf(const Mesh& mesh, const MeshSdfOptions& options);

}  // namespace vdbake::scene
