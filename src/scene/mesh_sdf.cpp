#include "scene/mesh_sdf.h"

#include <cmath>

#include <openvdb/tools/MeshToVolume.h>

namespace vdbake::scene {
namespace {

/// Surface area of the mesh in index units (voxels^2); quads as two triangles.
double areaInVoxels(const std::vector<openvdb::Vec3d>& p, const std::vector<openvdb::Vec4I>& polys) {
  double area = 0;
  for (const auto& q : polys) {
    area += 0.5 * (p[q[1]] - p[q[0]]).cross(p[q[2]] - p[q[0]]).length();
    if (q[3] != openvdb::util::INVALID_IDX) area += 0.5 * (p[q[2]] - p[q[0]]).cross(p[q[3]] - p[q[0]]).length();
  }
  return area;
}

}  // namespace

openvdb::FloatGrid::Ptr meshToSdf(const Mesh& mesh, const MeshSdfOptions& o) {
  auto xf = openvdb::math::Transform::createLinearTransform(o.voxelSize);
  xf->postTranslate(openvdb::Vec3d(o.origin[0], o.origin[1], o.origin[2]));
  // To index space here, in double: meshToVolume takes index-space points.
  std::vector<openvdb::Vec3d> points;
  points.reserve(mesh.points.size());
  for (const auto& v : mesh.points) {
    openvdb::Vec3d w;
    for (int a = 0; a < 3; ++a) w[a] = v[a] * o.scale + o.translate[a];
    points.push_back(xf->worldToIndex(w));
  }
  std::vector<openvdb::Vec4I> polygons;
  polygons.reserve(mesh.polygons.size());
  for (const auto& q : mesh.polygons)
    polygons.emplace_back(q[0], q[1], q[2], q[3] == kNoVertex ? openvdb::util::INVALID_IDX : q[3]);
  const double band = areaInVoxels(points, polygons) * (2 * o.halfWidth + 1);
  if (band > kMaxBandVoxels)
    throw MeshError("at voxel size " + std::to_string(o.voxelSize) + " the mesh's narrow band would hold about " +
                    std::to_string(static_cast<long long>(band)) + " voxels; use a larger voxel_size (or a smaller falloff)");
  const openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3d, openvdb::Vec4I> adapter(points, polygons);
  const auto hw = static_cast<float>(o.halfWidth);
  openvdb::FloatGrid::Ptr grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *xf, hw, hw);
  if (grid->activeVoxelCount() == 0)
    throw MeshError("the mesh makes no surface at voxel size " + std::to_string(o.voxelSize) + " (all faces degenerate?)");
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName("surface");
  return grid;
}

}  // namespace vdbake::scene
