// vdbake tradeoff's measurement and plot.

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <cmath>

#include "bake/tradeoff.h"
#include "io/plot_png.h"

namespace vdbake {
namespace {

VoxelRange smallBox(const Domain& d, int64_t n) {
  VoxelRange r;
  for (int a = 0; a < 3; ++a) {
    r.lo[a] = (d.dims[a] - n) / 2;
    r.hi[a] = r.lo[a] + n - 1;
  }
  return r;
}

const TradeoffRow& row(const TradeoffReport& rep, const std::string& setting, const std::string& grid) {
  for (const auto& r : rep.rows)
    if (r.setting == setting && r.grid == grid) return r;
  ADD_FAILURE() << "no row " << setting << " / " << grid;
  return rep.rows.front();
}

TEST(Tradeoff, MarbleErrorFallsFromDraftToFinalAndReferenceIsExact) {
  openvdb::initialize();
  const Recipe recipe = loadRecipe(VDBAKE_SOURCE_DIR "/recipes/marble.toml", {});
  TradeoffOptions o;
  o.region = smallBox(recipe.domain, 16);
  o.referenceSamples = 4;
  const auto settings = defaultTradeoffSettings();
  const TradeoffReport rep = measureTradeoff(recipe, settings, o);
  EXPECT_EQ(rep.voxels, 16u * 16u * 16u);
  // One row per setting, the K-2 reference and the reference, per float grid (marble: density).
  EXPECT_EQ(rep.rows.size(), settings.size() + 2);
  const TradeoffRow& self = row(rep, "reference-4", "density");
  EXPECT_EQ(self.rmse, 0.0);
  EXPECT_EQ(self.maxAbs, 0.0);
  EXPECT_TRUE(std::isinf(self.psnr));
  EXPECT_EQ(self.gained + self.lost, 0u);
  EXPECT_TRUE(self.thresholded);
  const double draft = row(rep, "draft", "density").rmse;
  const double preview = row(rep, "preview", "density").rmse;
  const double fin = row(rep, "final", "density").rmse;
  EXPECT_GT(draft, fin);
  EXPECT_GT(preview, fin);
  EXPECT_GT(fin, 0.0);
  EXPECT_LT(row(rep, "reference-2", "density").rmse, preview);
  // The precision lever at the same sampling: double kernels change the error by kernel rounding
  // only (the sampling error dominates), and do change it (the rows are really different bakes).
  for (const char* s : {"preview", "final"}) {
    const double f = row(rep, s, "density").rmse, d = row(rep, std::string(s) + "-double", "density").rmse;
    EXPECT_NE(f, d) << s;
    EXPECT_NEAR(f, d, 1e-4) << s;
  }
  // Their voxel-by-voxel gap is measured too: non-zero, and within the kernels' tolerance times
  // marble's gain over its turbulence (1/(2 w) = 2.5, sum of gains < 2).
  ASSERT_EQ(rep.precisionGaps.size(), 2u);
  for (const auto& g : rep.precisionGaps) {
    EXPECT_GT(g.maxAbs, 0.0) << g.setting;
    EXPECT_LE(g.maxAbs, 5e-5) << g.setting;
    EXPECT_LE(g.rmse, g.maxAbs);
  }
}

TEST(Tradeoff, DefaultRegion) {
  Domain d;
  d.dims[0] = d.dims[1] = d.dims[2] = 96;
  bool shrunk = true;
  VoxelRange r = defaultTradeoffRegion(d, &shrunk);
  EXPECT_FALSE(shrunk);
  EXPECT_EQ(r.hi[0], 95);
  d.dims[0] = 160;
  d.dims[1] = 160;
  d.dims[2] = 40;
  r = defaultTradeoffRegion(d, &shrunk);
  EXPECT_TRUE(shrunk);
  EXPECT_EQ(r.lo[0], 48);
  EXPECT_EQ(r.hi[0], 111);
  EXPECT_EQ(r.lo[2], 0);
  EXPECT_EQ(r.hi[2], 39);
}

TEST(Tradeoff, PlotDrawsEachPointInItsColour) {
  const std::vector<PlotPoint> pts = {{10, 1e-2}, {100, 1e-3}, {0, 1}};
  const auto img = renderLogLogPlot(pts, 320, 240);
  ASSERT_EQ(img.size(), 320u * 240u * 3u);
  for (size_t i = 0; i < 2; ++i) {
    const std::string c = plotColor(i);
    const unsigned r = std::stoul(c.substr(1, 2), nullptr, 16), g = std::stoul(c.substr(3, 2), nullptr, 16),
                   b = std::stoul(c.substr(5, 2), nullptr, 16);
    size_t n = 0;
    for (size_t p = 0; p < img.size(); p += 3) n += img[p] == r && img[p + 1] == g && img[p + 2] == b;
    EXPECT_GT(n, 20u) << c;
  }
}

}  // namespace
}  // namespace vdbake
