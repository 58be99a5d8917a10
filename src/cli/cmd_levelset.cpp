// vdbake levelset: a closed mesh -> a level set .vdb, the input a `level_set` mask reads (and a
// way to bake a mesh's distance field once instead of in every recipe that masks by it).

#include <openvdb/openvdb.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "cli/commands.h"
#include "io/atomic_file.h"
#include "io/vdb_file.h"
#include "recipe/recipe.h"
#include "scene/mesh_sdf.h"
#include "util/limits.h"

namespace vdbake::cli {
namespace {

struct LevelSetArgs {
  std::string mesh;
  std::string out;
  std::string voxelSize;
  double halfWidth = 3;
  std::string scale = "1";
  std::string name = "surface";
  bool half = false;
};

/// A number option in [lo, hi]. Parsed here, not by CLI11, whose range checks print their
/// bounds in full (309 digits for a double's maximum) and the text as given, however long.
double numberOption(const char* flag, const std::string& text, double lo, double hi, const char* why) {
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(text.c_str(), &end);
  const std::string shown = text.size() > 40 ? text.substr(0, 37) + "..." : text;
  if (end == text.c_str() || *end != '\0' || !std::isfinite(v) || errno == ERANGE)
    throw UsageError(std::string(flag) + " " + shown + ": expected a finite number");
  if (!(v >= lo && v <= hi)) {
    char range[128];
    std::snprintf(range, sizeof range, ": must be between %g%s and %g", lo, why, hi);
    throw UsageError(std::string(flag) + " " + shown + range);
  }
  return v;
}

int runLevelSet(const LevelSetArgs& a) {
  scene::MeshSdfOptions o;
  o.voxelSize = numberOption("--voxel-size", a.voxelSize, limits::kMinVoxelSize, 1e15, " (OpenVDB transforms need it)");
  o.halfWidth = a.halfWidth;
  o.scale = numberOption("--scale", a.scale, 1e-12, 1e15, "");
  openvdb::FloatGrid::Ptr grid;
  try {
    grid = scene::meshToSdf(scene::readMesh(a.mesh), o);
  } catch (const scene::MeshError& e) {
    throw UsageError(e.what());
  }
  grid->setName(a.name);
  grid->setSaveFloatAsHalf(a.half);
  writeVdb(a.out, {grid}, openvdb::MetaMap());
  // Written to stdout itself (-o /dev/stdout), the file must not get the summary mixed in.
  std::fprintf(writesInPlace(a.out) ? stderr : stdout, "wrote %s: level set `%s`, %llu active voxels, voxel size %g, band +-%g world units\n", a.out.c_str(),
              a.name.c_str(), static_cast<unsigned long long>(grid->activeVoxelCount()), o.voxelSize,
              static_cast<double>(grid->background()));
  return kExitOk;
}

}  // namespace

Command addLevelSetCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("levelset", "Convert a closed OBJ/PLY mesh into a level set .vdb (for level_set masks)");
  auto args = std::make_shared<LevelSetArgs>();
  cmd->add_option("mesh", args->mesh, "The mesh (.obj or .ply)")->required();
  cmd->add_option("-o,--output", args->out, "The .vdb to write")->required();
  cmd->add_option("--voxel-size", args->voxelSize, "Voxel size in world units (at least 1.5e-5)")->required();
  cmd->add_option("--half-width", args->halfWidth, "Narrow band on each side of the surface, in voxels (default 3)")
      ->check(CLI::Range(1.0, 1000.0));
  cmd->add_option("--scale", args->scale, "Mesh units to world (default 1)");
  cmd->add_option("--name", args->name, "Grid name (default surface)");
  cmd->add_flag("--half", args->half, "Store the distances as half floats (half the file)");
  return {cmd, [args]() { return runLevelSet(*args); }};
}

}  // namespace vdbake::cli
