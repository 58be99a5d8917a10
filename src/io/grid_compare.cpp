#include "io/grid_compare.h"

#include <algorithm>
#include <cstring>
#include <sstream>
#include <tuple>
#include <vector>

namespace vdbake {
namespace {

std::string at(const openvdb::Coord& c) {
  std::ostringstream s;
  s << "(" << c.x() << ", " << c.y() << ", " << c.z() << ")";
  return s.str();
}

/// Tiles (not voxels) as (depth, origin, value bits, active), sorted: their order in a tree
/// is not what is compared.
template <typename TreeT>
std::vector<std::tuple<int, openvdb::Coord, std::string, bool>> tilesOf(const TreeT& tree) {
  std::vector<std::tuple<int, openvdb::Coord, std::string, bool>> tiles;
  for (auto it = tree.cbeginValueAll(); it; ++it) {
    if (it.isVoxelValue()) continue;
    const auto v = it.getValue();
    tiles.emplace_back(it.getDepth(), it.getCoord(), std::string(reinterpret_cast<const char*>(&v), sizeof v),
                       it.isValueOn());
  }
  std::sort(tiles.begin(), tiles.end());
  return tiles;
}

template <typename GridT>
std::string compareTrees(const GridT& a, const GridT& b) {
  const auto& ta = a.tree();
  const auto& tb = b.tree();
  if (std::memcmp(&ta.background(), &tb.background(), sizeof ta.background()) != 0) return "backgrounds differ";
  if (ta.nodeCount() != tb.nodeCount()) return "node counts per level differ";
  for (auto it = ta.cbeginLeaf(); it; ++it) {
    const auto* other = tb.probeConstLeaf(it->origin());
    if (!other) return "a leaf at " + at(it->origin()) + " is missing";
    if (it->getValueMask() != other->getValueMask()) return "active masks differ in the leaf at " + at(it->origin());
    if (std::memcmp(it->buffer().data(), other->buffer().data(), sizeof(*it->buffer().data()) * it->SIZE) != 0)
      return "values differ in the leaf at " + at(it->origin());
  }
  if (tilesOf(ta) != tilesOf(tb)) return "tiles differ";
  return "";
}

template <typename GridT>
std::string compareBoxTyped(const GridT& part, const GridT& whole, const openvdb::CoordBBox& box) {
  auto acc = whole.getConstAccessor();
  uint64_t partActive = 0;
  for (auto it = part.tree().cbeginValueOn(); it; ++it) {
    const openvdb::CoordBBox b = it.getBoundingBox();
    if (!box.isInside(b)) return "an active value at " + at(b.min()) + " lies outside the part's box";
    for (auto c = b.begin(); c; ++c) {
      const auto v = *it;
      const auto w = acc.getValue(*c);
      if (!acc.isValueOn(*c) || std::memcmp(&v, &w, sizeof v) != 0) return "voxel " + at(*c) + " differs";
    }
    partActive += b.volume();
  }
  uint64_t wholeActive = 0;
  for (auto it = whole.tree().cbeginValueOn(); it; ++it) {
    openvdb::CoordBBox b = it.getBoundingBox();
    b.intersect(box);
    if (!b.empty()) wholeActive += b.volume();
  }
  if (partActive != wholeActive) return "the single bake has active voxels in the box that the part lacks";
  return "";
}

template <typename F>
std::string dispatch(const openvdb::GridBase& a, const openvdb::GridBase& b, F&& f) {
  if (a.type() != b.type()) return "grid types differ (" + a.type() + ", " + b.type() + ")";
  if (const auto* fa = dynamic_cast<const openvdb::FloatGrid*>(&a))
    return f(*fa, static_cast<const openvdb::FloatGrid&>(b));
  if (const auto* va = dynamic_cast<const openvdb::Vec3SGrid*>(&a))
    return f(*va, static_cast<const openvdb::Vec3SGrid&>(b));
  return "unsupported grid type " + a.type();
}

}  // namespace

std::string compareGridSets(const openvdb::GridPtrVec& a, const openvdb::GridPtrVec& b) {
  if (a.size() != b.size()) return "grid counts differ (" + std::to_string(a.size()) + ", " + std::to_string(b.size()) + ")";
  for (size_t i = 0; i < a.size(); ++i) {
    const openvdb::GridBase& ga = *a[i];
    const openvdb::GridBase& gb = *b[i];
    const std::string name = "grid " + ga.getName() + ": ";
    if (ga.getName() != gb.getName()) return "grid " + std::to_string(i) + " is " + ga.getName() + " and " + gb.getName();
    if (ga.getGridClass() != gb.getGridClass()) return name + "grid classes differ";
    if (ga.getVectorType() != gb.getVectorType()) return name + "vector types differ";
    if (ga.saveFloatAsHalf() != gb.saveFloatAsHalf()) return name + "half flags differ";
    if (ga.transform() != gb.transform()) return name + "transforms differ";
    const std::string d = dispatch(ga, gb, [](const auto& x, const auto& y) { return compareTrees(x, y); });
    if (!d.empty()) return name + d;
  }
  return "";
}

std::string compareInBox(const openvdb::GridPtrVec& part, const openvdb::GridPtrVec& whole, const openvdb::CoordBBox& box) {
  for (const auto& p : part) {
    const auto w = std::find_if(whole.begin(), whole.end(), [&](const auto& g) { return g->getName() == p->getName(); });
    if (w == whole.end()) return "grid " + p->getName() + " is missing from the single bake";
    const std::string d =
        dispatch(*p, **w, [&box](const auto& x, const auto& y) { return compareBoxTyped(x, y, box); });
    if (!d.empty()) return "grid " + p->getName() + ": " + d;
  }
  return "";
}

}  // namespace vdbake
