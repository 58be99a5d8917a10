#include "scene/grid_range.h"

#include <cstdint>

namespace vdbake::scene {
namespace {

template <typename NodeT>
openvdb::CoordBBox boxOf(const openvdb::Coord& origin) {
  return openvdb::CoordBBox::createCube(origin, NodeT::DIM);
}

/// Voxels of `a` also in `b` (callers know they meet).
openvdb::CoordBBox clip(openvdb::CoordBBox a, const openvdb::CoordBBox& b) {
  a.intersect(b);
  return a;
}

/// The voxels in a non-empty box, exactly. Not CoordBBox::dim(): its int overflows for boxes
/// wider than 2^31 (the SDF masks query +-2^30). An extent of int32 coordinates is at most 2^32
/// in int64, so the product is at most 2^96 and the sum of disjoint pieces never exceeds it:
/// both fit an unsigned 128-bit integer, where a double would round above 2^53.
using VoxelCount = unsigned __int128;
VoxelCount voxelCount(const openvdb::CoordBBox& b) {
  VoxelCount n = 1;
  for (int a = 0; a < 3; ++a) n *= static_cast<VoxelCount>(int64_t{b.max()[a]} - int64_t{b.min()[a]} + 1);
  return n;
}

}  // namespace

GridRange::GridRange(const openvdb::FloatGrid& grid) : mGrid(grid) {
  const auto& root = grid.tree().root();
  for (auto u = root.cbeginChildOn(); u; ++u) {
    ValueRange ur;
    for (auto t = u->cbeginValueAll(); t; ++t) ur.add(*t);
    for (auto l = u->cbeginChildOn(); l; ++l) {
      ValueRange lr;
      for (auto t = l->cbeginValueAll(); t; ++t) lr.add(*t);
      for (auto leaf = l->cbeginChildOn(); leaf; ++leaf) addLeaf(*leaf, leaf->getNodeBoundingBox(), lr);
      mLower[l->origin()] = lr;
      ur.add(lr);
    }
    mUpper[u->origin()] = ur;
  }
}

ValueRange GridRange::over(const openvdb::CoordBBox& box) const {
  ValueRange r;
  if (box.empty()) return r;
  const auto& root = mGrid.tree().root();
  // The root's entries are disjoint: where they do not cover the whole box, the background shows.
  VoxelCount covered = 0;
  for (auto u = root.cbeginChildOn(); u; ++u) {
    const openvdb::CoordBBox ub = boxOf<Upper>(u->origin());
    if (!ub.hasOverlap(box)) continue;
    covered += voxelCount(clip(ub, box));
    addUpper(*u, box, r);
  }
  for (auto t = root.cbeginValueAll(); t; ++t) {
    const openvdb::CoordBBox tb = boxOf<Upper>(t.getCoord());
    if (!tb.hasOverlap(box)) continue;
    covered += voxelCount(clip(tb, box));
    r.add(*t);
  }
  if (covered < voxelCount(box)) r.add(mGrid.background());
  return r;
}

void GridRange::addUpper(const Upper& node, const openvdb::CoordBBox& box, ValueRange& r) const {
  const openvdb::CoordBBox nb = boxOf<Upper>(node.origin());
  if (box.isInside(nb)) {
    r.add(mUpper.at(node.origin()));
    return;
  }
  // Walk the 128^3 entries the box meets (at most 32^3), not the whole table. The counters are
  // int64 here and below: a box may end at INT32_MAX, and the step past it must not overflow.
  const openvdb::CoordBBox c = clip(nb, box);
  const int step = Lower::DIM;
  const openvdb::Coord lo = c.min() & ~(step - 1);
  for (int64_t x = lo[0]; x <= c.max()[0]; x += step)
    for (int64_t y = lo[1]; y <= c.max()[1]; y += step)
      for (int64_t z = lo[2]; z <= c.max()[2]; z += step) {
        const openvdb::Coord o(static_cast<int>(x), static_cast<int>(y), static_cast<int>(z));
        const openvdb::Index n = Upper::coordToOffset(o);
        if (node.isChildMaskOn(n)) addLower(*node.getTable()[n].getChild(), box, r);
        else r.add(node.getTable()[n].getValue());
      }
}

void GridRange::addLower(const Lower& node, const openvdb::CoordBBox& box, ValueRange& r) const {
  const openvdb::CoordBBox nb = boxOf<Lower>(node.origin());
  if (box.isInside(nb)) {
    r.add(mLower.at(node.origin()));
    return;
  }
  const openvdb::CoordBBox c = clip(nb, box);
  const int step = Leaf::DIM;
  const openvdb::Coord lo = c.min() & ~(step - 1);
  for (int64_t x = lo[0]; x <= c.max()[0]; x += step)
    for (int64_t y = lo[1]; y <= c.max()[1]; y += step)
      for (int64_t z = lo[2]; z <= c.max()[2]; z += step) {
        const openvdb::Coord o(static_cast<int>(x), static_cast<int>(y), static_cast<int>(z));
        const openvdb::Index n = Lower::coordToOffset(o);
        if (node.isChildMaskOn(n)) addLeaf(*node.getTable()[n].getChild(), box, r);
        else r.add(node.getTable()[n].getValue());
      }
}

void GridRange::addLeaf(const Leaf& leaf, const openvdb::CoordBBox& box, ValueRange& r) {
  const openvdb::CoordBBox c = clip(leaf.getNodeBoundingBox(), box);
  for (int64_t x = c.min()[0]; x <= c.max()[0]; ++x)
    for (int64_t y = c.min()[1]; y <= c.max()[1]; ++y)
      for (int64_t z = c.min()[2]; z <= c.max()[2]; ++z)
        r.add(leaf.getValue(openvdb::Coord(static_cast<int>(x), static_cast<int>(y), static_cast<int>(z))));
}

}  // namespace vdbake::scene
