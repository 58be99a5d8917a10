// Worley noise over one 8x8x8 leaf grid (noise::LeafGrid) with the candidate feature points found
// once for the whole leaf: internal to src/noise (worley_leaf.cpp plans, worley_simd.cpp runs).
//
// Why it is exact, bit for bit. On a leaf grid a voxel's axis-a cell c and float fraction f
// depend only on its axis-a index, so the axis share of feature P (worley_simd.cpp's
// Axis(((d + 0.5) - f) + jitter (r - 0.5)), d = P's cell - c) depends only on (P, axis, index):
// 3 x 8 values per feature instead of 512 x 3. A voxel's measure of P is
// combine(combine(z share, y share), x share) in float, the operations of the per-voxel search
// in its order, so the same bits. Float addition and max are monotone, so combining the per-axis
// minima (maxima) of the shares gives the exact minimum LB(P) (maximum UB(P)) of P's measure
// over the leaf. With UB_K the K-th smallest UB over the searched features, every voxel's K-th
// measure is <= UB_K, so a feature with LB(P) > UB_K is never among a voxel's K nearest: the
// plan keeps only LB(P) <= UB_K. Features outside the searched cells (more than R cells beyond
// the leaf's cells on some axis) are at least the per-voxel "reach" bound of worley.h on that
// axis away; the plan is used only when that bound is >= UB_K (an outside feature can then at
// most tie the K-th distance, which leaves the value unchanged). The plan tries R = 1, then 2,
// and declines (the per-voxel path runs) when neither proves it, when the leaf spans more than
// kMaxLeafCells cells on an axis, or when more than kMaxCandidates features remain.
//
// Outputs that read the nearest cell's hash (cell_id, cell_value) and the Minkowski metric are
// declined: ties between equal measures pick the hash by search order, which this path does not
// reproduce.
#pragma once

#include <cstddef>
#include <cstdint>

#include "noise/noise.h"
#include "noise/worley.h"

namespace vdbake::noise::detail {

/// Most features a plan keeps (a leaf of 0.25 cells per axis at jitter 1 keeps about 10).
constexpr int kMaxCandidates = 64;
/// Most cells a leaf may touch per axis.
constexpr int64_t kMaxLeafCells = 3;

/// The kept features' shares: zy[c][j * 8 + k] = combine(z share at k, y share at j) (the leaf
/// order's low 6 bits) and x[c][i] the x share at i, for the metric's combine.
struct WorleyLeafPlan {
  int count = 0;
  alignas(64) float zy[kMaxCandidates][64];
  float x[kMaxCandidates][8];
};

/// True, filling *plan, when the leaf path is exact for these parameters and this leaf (above).
bool planWorleyLeaf(const WorleyParams& params, const LeafGrid& grid, const NoiseTransform& xf,
                    WorleyLeafPlan* plan);

/// The 512 outputs of a planned leaf in leaf order (worley_simd.cpp, per SIMD target).
void worleyLeafChunk(const WorleyParams& params, const WorleyLeafPlan& plan, uint32_t seed,
                     float* out);

}  // namespace vdbake::noise::detail
