// `mesh`: a mask from a closed OBJ or PLY mesh, through OpenVDB's mesh-to-volume at the
// recipe's voxel size (or the node's own), with a narrow band just wide enough for the falloff.
// Declared in scene_kinds.cpp.

#include <cmath>

#include "field/voxel_centre.h"
#include "scene/mesh_sdf.h"
#include "scene/scene_factories.h"
#include "scene/sdf_mask.h"

namespace vdbake::scene {

field::FieldNodePtr makeMeshNode(const field::ParamValues& v, const field::BuildContext& ctx) {
  const std::string path = resolveInput(ctx, v.string("file"));
  const SdfMaskParams p = sdfMaskParams(v);
  MeshSdfOptions o;
  o.voxelSize = v.has("voxel_size") ? v.number("voxel_size") : ctx.voxelSize;
  if (!(o.voxelSize > 0)) throw field::ParamError("voxel_size", "needs voxel_size: there is no domain to take it from");
  for (int a = 0; a < 3; ++a) {
    o.origin[a] = field::voxelCentre(ctx.domainMin[a], 0, o.voxelSize);
    o.translate[a] = v.vec3("translate")[a];
  }
  o.scale = v.number("scale");
  // The band must hold every distance the mask can tell apart (offset + falloff outside, the
  // offset inside), plus two voxels so trilinear samples at its edge still see true distances.
  o.halfWidth = std::max(3.0, std::ceil((p.falloff + std::fabs(p.offset)) / o.voxelSize) + 2.0);
  openvdb::FloatGrid::Ptr grid;
  try {
    grid = meshToSdf(readMesh(path), o);
  } catch (const MeshError& e) {
    throw field::ParamError("file", e.what());
  }
  if (ctx.readsFile) ctx.readsFile(path);
  return std::make_unique<SdfMaskNode>(grid, p);
}

}  // namespace vdbake::scene
