// Speed against accuracy: bakes one recipe (or a region of it) once per quality setting and
// measures each float grid against a high-supersample reference bake. No CLI here.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bake/culling.h"
#include "recipe/recipe.h"

namespace vdbake {

struct TradeoffSetting {
  std::string name;
  Quality quality;
};

struct TradeoffRow {
  std::string setting;
  std::string grid;
  double seconds = 0;       ///< BakeStats::seconds of the setting's bake (fastest of 3 to 5 bakes; one if over 2 s)
  double nsPerVoxel = 0;    ///< seconds / voxels of the region, in ns
  double speedup = 0;       ///< reference seconds / seconds
  double rmse = 0;          ///< over every voxel of the region (inactive = 0)
  double maxAbs = 0;
  double psnr = 0;          ///< dB, peak = max |reference|; +inf for an exact match
  bool thresholded = false; ///< the grid has a threshold: gained/lost mean something
  uint64_t gained = 0;      ///< active here, inactive in the reference
  uint64_t lost = 0;        ///< active in the reference, inactive here
};

/// What the double kernels change at the same sampling: a setting NAME-double against NAME,
/// voxel by voxel (the error against the reference cannot show it: sampling error dominates).
struct PrecisionGap {
  std::string setting;  ///< NAME
  std::string grid;
  double rmse = 0;
  double maxAbs = 0;
};

struct TradeoffOptions {
  VoxelRange region;        ///< the voxels to bake and compare (required: not empty)
  int referenceSamples = 6; ///< K: the reference is supersample K without band limit
  int threads = 0;
};

struct TradeoffReport {
  VoxelRange region;
  uint64_t voxels = 0;
  /// One row per setting and float grid, in setting order, then the convergence check
  /// ("reference-K-2" against the reference) and the reference itself (zero error).
  std::vector<TradeoffRow> rows;
  /// For each pair of settings NAME and NAME-double, per float grid.
  std::vector<PrecisionGap> precisionGaps;
};

/// The supersample-k, no band limit setting ("supersample-k").
TradeoffSetting supersampleSetting(int k, const std::string& name);
/// draft, preview, final, preview-double, final-double (the same sampling with the double
/// kernels), supersample-2, supersample-3, band-limit.
std::vector<TradeoffSetting> defaultTradeoffSettings();

/// The default region: the whole domain up to 96^3 voxels, else a centred box of at most 64^3.
VoxelRange defaultTradeoffRegion(const Domain& domain, bool* shrunk);

/// Bakes the reference (supersample K, double kernels), a convergence reference (K-2, if K > 2) and each
/// setting over options.region and compares their float grids. Throws std::invalid_argument on
/// an empty region or K < 1.
TradeoffReport measureTradeoff(const Recipe& recipe, const std::vector<TradeoffSetting>& settings,
                               const TradeoffOptions& options);

}  // namespace vdbake
