// `level_set`: a mask from a signed distance grid in an existing .vdb (Houdini, Blender's
// mesh-to-volume, `vdbake levelset`, any OpenVDB tool). Declared in scene_kinds.cpp.

#include <filesystem>

#include <openvdb/openvdb.h>

#include "scene/scene_factories.h"
#include "scene/sdf_mask.h"
#include "util/input_file.h"
#include "util/suggest.h"
#include "util/vdb_check.h"

namespace vdbake::scene {
namespace {

using field::ParamError;

std::string describe(const openvdb::GridBase& g) {
  return "`" + g.getName() + "` (" + g.valueType() + ", " + openvdb::GridBase::gridClassToString(g.getGridClass()) + ")";
}

/// The grid to use: the named one, else the file's first float level set.
openvdb::FloatGrid::Ptr readLevelSet(const std::string& path, const std::string* name) {
  std::error_code ec;
  const std::string kind = nonRegularFileKind(path);
  if (!kind.empty()) throw ParamError("file", path + ": the level set is " + kind + ", not a file");
  if (!std::filesystem::is_regular_file(path, ec)) throw ParamError("file", path + ": no such file");
  try {
    checkVdbFile(path);
  } catch (const VdbFileError& e) {
    throw ParamError("file", e.what());
  }
  openvdb::io::File file(path);
  openvdb::GridPtrVecPtr metas;
  try {
    file.open(false);
    metas = file.readAllGridMetadata();
  } catch (const openvdb::Exception& e) {
    throw ParamError("file", path + ": not a readable .vdb file (" + e.what() + ")");
  }
  std::vector<std::string> names;
  std::string listing;
  const openvdb::GridBase* chosen = nullptr;
  for (const auto& g : *metas) {
    names.push_back(g->getName());
    listing += (listing.empty() ? "" : ", ") + describe(*g);
    const bool wanted = name ? g->getName() == *name
                             : g->getGridClass() == openvdb::GRID_LEVEL_SET && g->isType<openvdb::FloatGrid>();
    if (wanted && !chosen) chosen = g.get();
  }
  if (metas->empty()) throw ParamError("file", path + " holds no grids");
  if (!chosen && name)
    throw ParamError("grid", path + " has no grid `" + *name + "`" + didYouMean(*name, names) + "; it holds " + listing);
  if (!chosen) throw ParamError("file", path + " holds no float level set (it holds " + listing + "); name a float grid with `grid`");
  if (!chosen->isType<openvdb::FloatGrid>() && !chosen->isType<openvdb::DoubleGrid>())
    throw ParamError(name ? "grid" : "file", "grid " + describe(*chosen) + " in " + path + " is not a scalar (float or double) grid");
  openvdb::GridBase::Ptr base;
  try {
    base = file.readGrid(chosen->getName());
  } catch (const openvdb::Exception& e) {
    throw ParamError("file", path + ": cannot read grid `" + chosen->getName() + "` (" + e.what() + ")");
  } catch (const std::bad_alloc&) {
    throw ParamError("file", path + ": damaged .vdb file: grid `" + chosen->getName() +
                                 "`'s voxel data asks for more memory than there is");
  }
  openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
  if (!grid) {  // double: distances to float, as everything the mask computes from is float
    const auto d = openvdb::gridPtrCast<openvdb::DoubleGrid>(base);
    grid = openvdb::FloatGrid::create(std::make_shared<openvdb::FloatTree>(d->tree()));
    grid->setTransform(d->transform().copy());
    grid->setName(d->getName());
  }
  if (!grid->transform().isLinear())
    throw ParamError("file", "grid `" + grid->getName() + "` in " + path + " has a frustum (non-linear) transform; level_set needs a linear one");
  if (!(grid->background() > 0))
    throw ParamError(name ? "grid" : "file", "grid `" + grid->getName() + "` in " + path + " has background " +
                                                 std::to_string(grid->background()) +
                                                 ": not a signed distance (a level set's background is its band width, > 0)");
  return grid;
}

}  // namespace

field::FieldNodePtr makeLevelSetNode(const field::ParamValues& v, const field::BuildContext& ctx) {
  const std::string path = resolveInput(ctx, v.string("file"));
  const std::string* name = v.has("grid") ? &v.string("grid") : nullptr;
  openvdb::FloatGrid::Ptr grid = readLevelSet(path, name);
  const SdfMaskParams p = sdfMaskParams(v);
  checkBandCovers(*grid, p);
  if (ctx.readsFile) ctx.readsFile(path);
  return std::make_unique<SdfMaskNode>(grid, p);
}

}  // namespace vdbake::scene
