// `mesh`: a mask from a closed OBJ or PLY mesh, through OpenVDB's mesh-to-volume at the
// recipe's voxel size (or the node's own), with a narrow band just wide enough for the falloff.

#include <cmath>

#include "scene/mesh_sdf.h"
#include "scene/scene_kinds.h"
#include "scene/sdf_mask.h"
#include "util/limits.h"

namespace vdbake::scene {

void registerMeshKind(std::vector<field::NodeKind>& kinds) {
  field::NodeKind k;
  k.name = "mesh";
  k.doc = "A mask from a closed triangle/quad mesh (OBJ or PLY, ASCII or binary little-endian): its signed distance "
          "field (OpenVDB mesh-to-volume), 1 inside, fading to 0 over `falloff` outside.";
  k.range = "[0, 1]";
  k.params = {field::requiredStringParam("file", "the .obj or .ply file, relative to the recipe's directory"),
              field::optionalParam(field::floatParam("voxel_size", 0.0, limits::kMinVoxelSize, 1e15,
                                                     "voxel size (world) of the distance field (default: the domain's)")),
              field::floatParam("scale", 1.0, 1e-12, 1e15, "mesh units to world: scaled by this, then translated"),
              field::vec3Param("translate", {0, 0, 0}, -1e15, 1e15, "added to every (scaled) mesh position")};
  for (auto& p : sdfMaskParamSpecs()) k.params.push_back(p);
  k.factory = [](const field::ParamValues& v, const field::BuildContext& ctx) -> field::FieldNodePtr {
    const std::string path = resolveInput(ctx, v.string("file"));
    const SdfMaskParams p = sdfMaskParams(v);
    MeshSdfOptions o;
    o.voxelSize = v.has("voxel_size") ? v.number("voxel_size") : ctx.voxelSize;
    if (!(o.voxelSize > 0)) throw field::ParamError("voxel_size", "needs voxel_size: there is no domain to take it from");
    for (int a = 0; a < 3; ++a) {
      o.origin[a] = ctx.domainMin[a] + 0.5 * o.voxelSize;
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
  };
  kinds.push_back(std::move(k));
}

}  // namespace vdbake::scene
