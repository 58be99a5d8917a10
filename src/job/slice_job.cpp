#include "job/slice_job.h"

#include <cstdio>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "io/image_writers.h"
#include "io/output_set.h"
#include "io/slice.h"
#include "job/request_error.h"
#include "util/suggest.h"

namespace vdbake::job {
namespace {

/// The box to slice: the baked domain when the file says it, else the grid's active voxels.
openvdb::CoordBBox sliceBox(const VdbContents& c, const openvdb::GridBase& grid) {
  if ((*c.meta)[meta::kDomainMin] && (*c.meta)[meta::kDomainMax]) {
    const auto lo = c.meta->metaValue<openvdb::Vec3d>(meta::kDomainMin);
    const auto hi = c.meta->metaValue<openvdb::Vec3d>(meta::kDomainMax);
    const double vs = grid.voxelSize()[0];
    const openvdb::Vec3d a = grid.worldToIndex(lo + openvdb::Vec3d(0.5 * vs));
    const openvdb::Vec3d b = grid.worldToIndex(hi - openvdb::Vec3d(0.5 * vs));
    return openvdb::CoordBBox(openvdb::Coord::round(a), openvdb::Coord::round(b));
  }
  return grid.evalActiveVoxelBoundingBox();
}

}  // namespace

void writeSlice(const SliceRequest& args, const VdbContents& c) {
  const int axis = args.axis[0] - 'x';
  openvdb::GridPtrVec chosen;
  std::vector<std::string> names;
  for (const auto& g : c.grids) {
    names.push_back(g->getName());
    if (g->getName() == args.grid) chosen.push_back(g);
  }
  if (chosen.empty()) throw RequestError(args.file + " has no grid `" + args.grid + "`" + didYouMean(args.grid, names));
  const openvdb::CoordBBox box = sliceBox(c, *chosen.front());
  if (box.empty()) throw RequestError("grid `" + args.grid + "` is empty; nothing to slice");
  const auto& xf = chosen.front()->transform();
  const double lo = xf.indexToWorld(box.min().asVec3d() - openvdb::Vec3d(0.5))[axis];
  const double hi = xf.indexToWorld(box.max().asVec3d() + openvdb::Vec3d(0.5))[axis];
  const double at = std::isnan(args.at) ? 0.5 * (lo + hi) : args.at;
  if (at < lo || at > hi)
    throw RequestError("--at " + std::to_string(at) + " lies outside the grid along " + args.axis + " [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
  const SliceImage img = sliceGrids(chosen, box, axis, at);
  // EXR and PNG are replaced together: a failed PNG leaves no new EXR.
  OutputSet set;
  writeExr(set.add(args.out), img);
  if (!args.png.empty()) writePng(set.add(args.png), img.width, img.height, tonemap(img));
  set.commitAll();
  // Written to stdout itself (-o /dev/stdout), the image must not get the summary mixed in.
  FILE* summary = writesInPlace(args.out) || (!args.png.empty() && writesInPlace(args.png)) ? stderr : stdout;
  std::fprintf(summary, "wrote %s (%d x %d, channels", args.out.c_str(), img.width, img.height);
  for (const auto& ch : img.channels) std::fprintf(summary, " %s", ch.c_str());
  std::fprintf(summary, ")\n");
}

}  // namespace vdbake::job
