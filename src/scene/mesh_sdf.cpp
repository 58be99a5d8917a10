#include "scene/mesh_sdf.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <openvdb/tools/MeshToVolume.h>

#include "util/limits.h"
#include "util/number_text.h"

namespace vdbake::scene {
namespace {

/// Positions beyond this (index units) are refused: OpenVDB coordinates are 32-bit and the band
/// and its dilation must fit around them.
constexpr double kMaxIndex = 1 << 30;

}  // namespace

double bandVoxelBound(const std::vector<openvdb::Vec3d>& p, const std::vector<openvdb::Vec4I>& polys, double hw) {
  constexpr double kPi = 3.14159265358979323846;
  double area = 0;
  std::vector<std::pair<openvdb::Index32, openvdb::Index32>> edges;
  std::vector<bool> used(p.size(), false);
  for (const auto& q : polys) {
    const int corners = q[3] == openvdb::util::INVALID_IDX ? 3 : 4;
    area += 0.5 * (p[q[1]] - p[q[0]]).cross(p[q[2]] - p[q[0]]).length();
    if (corners == 4) area += 0.5 * (p[q[2]] - p[q[0]]).cross(p[q[3]] - p[q[0]]).length();
    for (int c = 0; c < corners; ++c) {
      const openvdb::Index32 a = q[c], b = q[(c + 1) % corners];
      edges.emplace_back(std::min(a, b), std::max(a, b));
      used[a] = true;
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  double length = 0;
  for (const auto& e : edges) length += (p[e.second] - p[e.first]).length();
  openvdb::Vec3d lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  double corners = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (!used[i]) continue;
    ++corners;
    lo = openvdb::math::minComponent(lo, p[i]);
    hi = openvdb::math::maxComponent(hi, p[i]);
  }
  const double pieces = 2 * hw * area + kPi * hw * hw * length + 4.0 / 3.0 * kPi * hw * hw * hw * corners;
  double box = 1;
  for (int a = 0; a < 3; ++a) box *= std::max(0.0, hi[a] - lo[a]) + 2 * hw + 2;
  return std::min(pieces, box);
}

openvdb::FloatGrid::Ptr meshToSdf(const Mesh& mesh, const MeshSdfOptions& o) {
  if (!(o.voxelSize >= limits::kMinVoxelSize))
    throw MeshError("the voxel size is " + formatNumber(o.voxelSize, 3) + "; OpenVDB transforms need at least " +
                    formatNumber(limits::kMinVoxelSize, 3));
  auto xf = openvdb::math::Transform::createLinearTransform(o.voxelSize);
  xf->postTranslate(openvdb::Vec3d(o.origin[0], o.origin[1], o.origin[2]));
  // To index space here, in double: meshToVolume takes index-space points.
  std::vector<openvdb::Vec3d> points;
  points.reserve(mesh.points.size());
  for (const auto& v : mesh.points) {
    openvdb::Vec3d w;
    for (int a = 0; a < 3; ++a) w[a] = v[a] * o.scale + o.translate[a];
    points.push_back(xf->worldToIndex(w));
    for (int a = 0; a < 3; ++a)
      if (!(std::fabs(points.back()[a]) <= kMaxIndex))
        throw MeshError("at voxel size " + formatNumber(o.voxelSize, 3) + " a mesh position lies " +
                        formatNumber(std::fabs(points.back()[a]), 3) + " voxels from the origin along " + "xyz"[a] +
                        "; at most " + formatNumber(kMaxIndex, 3) + " fit a VDB index");
  }
  std::vector<openvdb::Vec4I> polygons;
  polygons.reserve(mesh.polygons.size());
  for (const auto& q : mesh.polygons)
    polygons.emplace_back(q[0], q[1], q[2], q[3] == kNoVertex ? openvdb::util::INVALID_IDX : q[3]);
  const double band = bandVoxelBound(points, polygons, o.halfWidth);
  if (!(band <= kMaxBandVoxels))
    throw MeshError("at voxel size " + formatNumber(o.voxelSize, 3) + " the mesh's narrow band may hold up to " +
                    formatNumber(band, 3) + " voxels, more than the limit of " + formatNumber(kMaxBandVoxels, 3) +
                    "; use a larger voxel size (or a narrower band)");
  const openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3d, openvdb::Vec4I> adapter(points, polygons);
  const auto hw = static_cast<float>(o.halfWidth);
  openvdb::FloatGrid::Ptr grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *xf, hw, hw);
  if (grid->activeVoxelCount() == 0)
    throw MeshError("the mesh makes no surface at voxel size " + formatNumber(o.voxelSize, 3) + " (all faces degenerate?)");
  grid->setGridClass(openvdb::GRID_LEVEL_SET);
  grid->setName("surface");
  return grid;
}

}  // namespace vdbake::scene
