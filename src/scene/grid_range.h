// The range of values a float grid holds over an index box, fast enough for the bounds pass:
// the box's tiles and the background count once each, internal nodes inside the box by a range
// cached when the grid is loaded, and only leaves cut by the box's faces voxel by voxel.
#pragma once

#include <map>

#include <openvdb/openvdb.h>

namespace vdbake::scene {

struct ValueRange {
  float lo = std::numeric_limits<float>::infinity();
  float hi = -std::numeric_limits<float>::infinity();
  void add(float v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add(const ValueRange& r) {
    lo = std::min(lo, r.lo);
    hi = std::max(hi, r.hi);
  }
};

class GridRange {
 public:
  /// Caches the range of every internal node of `grid`, which must outlive this object and
  /// stay unchanged.
  explicit GridRange(const openvdb::FloatGrid& grid);
  /// Every value the grid has at the voxels of `box` (inclusive): active or not, from leaves,
  /// tiles or the background. Thread-safe.
  ValueRange over(const openvdb::CoordBBox& box) const;

 private:
  using Tree = openvdb::FloatTree;
  using Upper = Tree::RootNodeType::ChildNodeType;  // 4096^3 voxels
  using Lower = Upper::ChildNodeType;               // 128^3
  using Leaf = Lower::ChildNodeType;                // 8^3

  void addUpper(const Upper& node, const openvdb::CoordBBox& box, ValueRange& r) const;
  void addLower(const Lower& node, const openvdb::CoordBBox& box, ValueRange& r) const;
  static void addLeaf(const Leaf& leaf, const openvdb::CoordBBox& box, ValueRange& r);

  const openvdb::FloatGrid& mGrid;
  std::map<openvdb::Coord, ValueRange> mUpper, mLower;  ///< whole-node ranges by node origin
};

}  // namespace vdbake::scene
