#include "scene/sdf_mask.h"

#include <algorithm>
#include <cmath>

#include <openvdb/tools/Interpolation.h>

#include "util/number_text.h"

namespace vdbake::scene {
namespace {

/// Index coordinates are clamped to +-2^30 before they become int32 voxel coordinates (a world
/// point at 1e12 must not overflow); no file holds voxels that far out, so the clamped point
/// sees the same background.
constexpr double kFarIndex = 1073741824.0;

/// Trilinear in double over the 8 voxels around index point `i` (BoxSampler's cell and order;
/// double lerps so the result stays inside the 8 values' range up to double rounding).
double sampleAt(const openvdb::FloatGrid::ConstAccessor& acc, const openvdb::Vec3d& i) {
  using Leaf = openvdb::FloatTree::LeafNodeType;
  const openvdb::Coord ijk = openvdb::Coord::floor(i);
  double d[2][2][2];
  constexpr int kLast = static_cast<int>(Leaf::DIM) - 1;
  const openvdb::Coord local = ijk & kLast;
  const bool oneBlock = local[0] < kLast && local[1] < kLast && local[2] < kLast;
  const Leaf* leaf = oneBlock ? acc.probeConstLeaf(ijk) : nullptr;
  // All 8 in one 8^3 block without a leaf: a tile or the background, one value (most of space).
  if (oneBlock && !leaf) return acc.getValue(ijk);
  if (leaf) {  // all 8 in one leaf: read straight from its buffer
    const openvdb::Index o = Leaf::coordToOffset(ijk);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c) d[a][b][c] = leaf->getValue(o + (a << 2 * Leaf::LOG2DIM) + (b << Leaf::LOG2DIM) + c);
  } else {
    float f[2][2][2];
    openvdb::tools::BoxSampler::probeValues(f, acc, ijk);
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b)
        for (int c = 0; c < 2; ++c) d[a][b][c] = f[a][b][c];
  }
  return openvdb::tools::BoxSampler::trilinearInterpolation(d, i - ijk.asVec3d());
}

}  // namespace

void checkBandCovers(const openvdb::FloatGrid& grid, const SdfMaskParams& p) {
  const double b = grid.background();
  if (p.offset + p.falloff > b || p.offset >= b)
    throw field::ParamError(p.falloff > 0 ? "falloff" : "offset",
                            "offset + falloff = " + formatNumber(p.offset + p.falloff, 6) + " reaches past the narrow band of grid `" +
                                grid.getName() + "`, which holds distances up to " + formatNumber(b, 6) +
                                " (beyond it, the background); use a smaller falloff or offset, or a level set with a wider band");
  if (-p.offset > b)
    throw field::ParamError("offset", "offset = " + formatNumber(p.offset, 6) + " erodes deeper than the narrow band of grid `" +
                                          grid.getName() + "` reaches inside (" + formatNumber(-b, 6) + ")");
}

SdfMaskNode::SdfMaskNode(openvdb::FloatGrid::ConstPtr grid, const SdfMaskParams& p)
    : mGrid(std::move(grid)), mRange(*mGrid), mP(p) {
  // Every linear map is affine: one matrix, applied inline rather than through the map's
  // virtual worldToIndex for each of a block's 512 points.
  const openvdb::Mat4d inv = mGrid->transform().baseMap()->getAffineMap()->getConstMat4().inverse();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 3; ++c) mToIndex[r][c] = inv(r, c);
}

openvdb::Vec3d SdfMaskNode::indexOf(double x, double y, double z) const {
  openvdb::Vec3d i;
  for (int a = 0; a < 3; ++a)  // row vector times matrix, OpenVDB's convention
  {
    const double v = x * mToIndex[0][a] + y * mToIndex[1][a] + z * mToIndex[2][a] + mToIndex[3][a];
    // std::clamp lets NaN through (and NaN cast to int is undefined): a NaN position reads as
    // far outside, where the mask is its background.
    i[a] = std::isnan(v) ? kFarIndex : std::clamp(v, -kFarIndex, kFarIndex);
  }
  return i;
}

double SdfMaskNode::maskOf(double distance) const {
  // As `shape`: 1 inside, 1 - smoothstep(0, falloff, d) outside.
  const double d = distance - mP.offset;
  double m;
  if (d <= 0) m = 1.0;
  else if (mP.falloff <= 0 || d >= mP.falloff) m = 0.0;
  else {
    const double t = d / mP.falloff;
    m = 1.0 - t * t * (3.0 - 2.0 * t);
  }
  return mP.invert ? 1.0 - m : m;
}

double SdfMaskNode::distance(double x, double y, double z) const {
  const auto acc = mGrid->getConstAccessor();
  return sampleAt(acc, indexOf(x, y, z));
}

void SdfMaskNode::evaluate(const field::BlockContext& ctx, double* out) const {
  // One accessor per call: blocks are evaluated concurrently, and an accessor caches the path
  // to the last node it visited, which a block's 512 neighbouring points share.
  const auto acc = mGrid->getConstAccessor();
  const field::BlockPositions& p = ctx.positions();
  for (size_t i = 0; i < field::kBlockSize; ++i) out[i] = maskOf(sampleAt(acc, indexOf(p.x[i], p.y[i], p.z[i])));
}

field::Interval SdfMaskNode::bounds(const field::BoundsContext& box) const {
  openvdb::Vec3d lo(kFarIndex), hi(-kFarIndex);
  for (int c = 0; c < 8; ++c) {  // an affine map takes the box into the hull of its corners
    const openvdb::Vec3d i = indexOf((c & 1) ? box.hi[0] : box.lo[0], (c & 2) ? box.hi[1] : box.lo[1],
                                     (c & 4) ? box.hi[2] : box.lo[2]);
    lo = openvdb::math::minComponent(lo, i);
    hi = openvdb::math::maxComponent(hi, i);
  }
  // The cells a sample may fall in: floor(lo) .. floor(hi) + 1, widened a hair so a sample whose
  // index rounds differently from the corners' cannot reach a voxel outside.
  openvdb::Coord first, last;
  for (int a = 0; a < 3; ++a) {
    const double pad = 1e-7 * (1.0 + std::fabs(lo[a]) + std::fabs(hi[a]));
    first[a] = static_cast<openvdb::Int32>(std::floor(std::max(lo[a] - pad, -kFarIndex)));
    last[a] = static_cast<openvdb::Int32>(std::floor(std::min(hi[a] + pad, kFarIndex))) + 1;
  }
  const ValueRange r = mRange.over(openvdb::CoordBBox(first, last));
  const double slack = 1e-9 * (1.0 + std::max(std::fabs(r.lo), std::fabs(r.hi)));
  const double m0 = maskOf(r.hi + slack), m1 = maskOf(r.lo - slack);  // the mask falls with distance
  return {std::min(m0, m1), std::max(m0, m1)};
}

}  // namespace vdbake::scene
