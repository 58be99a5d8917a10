// vdbake tradeoff's measurement and plot.

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <cmath>

#include "bake/tradeoff.h"
#include "io/plot_svg.h"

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

size_t count(const std::string& text, const std::string& what) {
  size_t n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(TradeoffPlot, ParetoFrontKeepsThePointsNothingBeats) {
  // (time, error): 1 and 3 are beaten by 0 or 2 on both; the zero-error point is not drawable.
  const std::vector<PlotPoint> pts = {{10, 1e-2, "a"}, {20, 2e-2, "b"}, {100, 1e-3, "c"}, {200, 1e-3, "d"},
                                      {1000, 1e-4, "e"}, {5000, 0, "reference"}};
  EXPECT_EQ(paretoFront(pts), (std::vector<size_t>{0, 2, 4}));
  EXPECT_TRUE(paretoFront({}).empty());
}

TEST(TradeoffPlot, SvgHasTitlesTicksLegendAndFront) {
  const std::vector<PlotPoint> pts = {{58, 1.6e-2, "draft"}, {58.1, 5.7e-3, "preview"}, {477, 9.4e-4, "final"},
                                      {2e4, 1.2e-4, "reference-4"}, {1e5, 0, "reference-6"}};
  PlotText text;
  text.title = "marble & co";
  text.xTitle = "time per voxel (ns)";
  text.yTitle = "RMSE <density>";
  const std::string svg = renderLogLogSvg(pts, text);
  EXPECT_EQ(svg.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("marble &amp; co"), std::string::npos);       // escaped
  EXPECT_NE(svg.find("RMSE &lt;density&gt;"), std::string::npos);
  EXPECT_NE(svg.find(">time per voxel (ns)<"), std::string::npos);
  // Decade ticks read as numbers: 10, 100, 1000, 1e4 on x; 1e-4 .. 0.1 on y.
  for (const char* tick : {">10<", ">100<", ">1000<", ">1e4<", ">1e-4<", ">0.001<", ">0.01<", ">0.1<"})
    EXPECT_NE(svg.find(tick), std::string::npos) << tick;
  EXPECT_EQ(svg.find(">e4<"), std::string::npos);
  // Legend names every setting; the zero-error one is listed as not drawn.
  for (const char* name : {"1  draft", "2  preview", "3  final", "5  reference-6 (not drawn)", "Pareto front"})
    EXPECT_NE(svg.find(name), std::string::npos) << name;
  // Four drawable markers plus five legend circles, each point in its colour.
  EXPECT_EQ(count(svg, "<circle"), 9u);
  for (size_t i = 0; i < 4; ++i) EXPECT_GE(count(svg, "fill=\"" + plotColor(i) + "\""), 2u) << i;
  EXPECT_EQ(count(svg, "<path d=\"M"), 1u);  // the front
}

TEST(TradeoffPlot, NumbersNeverOverlap) {
  // Draft and preview sit almost on top of each other (the case the old plot lost a label in).
  std::vector<PlotPoint> pts;
  for (int i = 0; i < 9; ++i) pts.push_back({58.0 + 0.1 * i, 1e-2 * (1 + 0.01 * i), "s" + std::to_string(i)});
  const std::string svg = renderLogLogSvg(pts, PlotText{});
  // Each placed number is a bold <text> at (x, y); boxes of one glyph-width per digit, 13 px high.
  struct Box { double x0, y0, x1, y1; };
  std::vector<Box> boxes;
  for (size_t at = svg.find("font-weight=\"bold\">"); at != std::string::npos; at = svg.find("font-weight=\"bold\">", at + 1)) {
    const size_t open = svg.rfind("<text x=\"", at);
    double x = 0, y = 0;
    ASSERT_EQ(std::sscanf(svg.c_str() + open, "<text x=\"%lf\" y=\"%lf\"", &x, &y), 2);
    const size_t close = svg.find('<', at);
    const double width = 7.2 * static_cast<double>(close - (at + 20));
    boxes.push_back({x, y + 2.5 - 13, x + width, y + 2.5});
  }
  ASSERT_GE(boxes.size(), 4u);  // most fit around the cluster
  for (size_t a = 0; a < boxes.size(); ++a)
    for (size_t b = a + 1; b < boxes.size(); ++b)
      EXPECT_FALSE(boxes[a].x0 < boxes[b].x1 && boxes[b].x0 < boxes[a].x1 && boxes[a].y0 < boxes[b].y1 &&
                   boxes[b].y0 < boxes[a].y1)
          << a << " " << b;
}

}  // namespace
}  // namespace vdbake
