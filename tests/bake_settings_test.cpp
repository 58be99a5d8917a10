// The library interfaces the CLI maps its arguments to: the resolved settings (their bake key:
// bake_key_test.cpp), the memory estimate of a box of the domain, the bounds' dry-run estimate,
// the cull report, and the quality overrides of the recipe layer.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bake/bake_settings.h"
#include "bake/cull_report.h"
#include "bake/culling.h"
#include "bake/memory_estimate.h"

namespace vdbake {
namespace {

// Density (a float grid) and color (three floats a voxel) over 40 x 24 x 17 voxels.
Recipe twoGrids() {
  return parseRecipe(R"toml(
name = "two"
[domain]
min = [0, 0, 0]
max = [40, 24, 17]
voxel_size = 1
[fields.ball]
type = "shape"
center = [20, 12, 8]
radius = 6
falloff = 2
[grids.density]
field = "ball"
threshold = 0.1
[grids.color]
field = "ball"
ramp = [[0.0, "#000000"], [1.0, "#ffffff"]]
)toml",
                     "two.toml", {});
}

TEST(BakeSettings, RequestedSettingsResolveTheLeversOrRefuseThemTogether) {
  const Recipe r = twoGrids();
  const BakeSettings plain = requestedSettings(r, true, {"final", "double", "", ""});
  EXPECT_TRUE(plain.half);
  EXPECT_EQ(plain.quality.preset, "custom");  // final's sampling with other kernels is no preset
  EXPECT_EQ(plain.quality.supersample, requestedSettings(r, true, {"final", "", "", ""}).quality.supersample);
  EXPECT_EQ(plain.quality.precision, noise::Precision::kDouble);
  EXPECT_EQ(plain.asked.quality, "final");
  // --sampling is a target's choice: exactly the candidate's quality.
  const Quality ss2band = requestedSettings(r, false, {"", "", "ss2-band", ""}).quality;
  EXPECT_EQ(ss2band.supersample, 2);
  EXPECT_TRUE(ss2band.bandLimit);
  EXPECT_EQ(ss2band.supersample, samplingQuality(r, "ss2-band").supersample);
  // Bad input is the library's SettingsError, naming what clashed (the CLI exits 2 on it).
  const auto refusal = [&](const SamplingRequest& asked) {
    try {
      requestedSettings(r, false, asked);
    } catch (const SettingsError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // Beside --target-error, --sampling is a farm part's copy of the farm's resolution.
  EXPECT_EQ(requestedSettings(r, false, {"", "", "ss3", "0.01"}).quality.supersample, 3);
  EXPECT_EQ(refusal({"final", "", "ss2", ""}), "--sampling ss2 and --quality final both choose the sampling; use one");
  EXPECT_EQ(refusal({"best", "", "", ""}), "--quality best: presets are draft, preview, final, reference");
  EXPECT_EQ(refusal({"", "triple", "", ""}), "--precision triple: expected float or double");
  EXPECT_NE(refusal({"", "", "ss9", ""}).find("--sampling ss9: expected one of ss1"), std::string::npos);
}

TEST(MemoryEstimate, LeavesOfABoxFollowTheDomainsLeafGrid) {
  EXPECT_EQ(rangeLeaves(VoxelRange{{0, 0, 0}, {7, 7, 7}}), 1.0);
  EXPECT_EQ(rangeLeaves(VoxelRange{{7, 0, 0}, {8, 7, 7}}), 2.0);  // two voxels, two leaves
  EXPECT_EQ(rangeLeaves(VoxelRange{{0, 0, 0}, {39, 23, 16}}), 5.0 * 3.0 * 3.0);
  EXPECT_EQ(rangeLeaves(VoxelRange{{5, 0, 0}, {4, 7, 7}}), 0.0);  // empty
  const int64_t big = int64_t{1} << 40;  // 2^111 voxels: beyond 64 bits, still counted
  EXPECT_EQ(rangeLeaves(VoxelRange{{0, 0, 0}, {big - 1, big - 1, big - 1}}), std::ldexp(1.0, 111));
}

TEST(MemoryEstimate, AnyBoxCostsItsLeavesOfEveryGrid) {
  const Recipe r = twoGrids();
  // A float leaf and a three-float leaf, each with its mask, bookkeeping and assembly slot.
  EXPECT_EQ(bakeBytesPerLeaf(r), 512.0 * (4 + 12) + 2 * (64 + 32 + 16));
  for (const VoxelRange& box : {VoxelRange::whole(r.domain), VoxelRange{{3, 3, 3}, {20, 9, 9}}, VoxelRange{{8, 8, 8}, {8, 8, 8}}})
    EXPECT_EQ(estimateBakeBytes(r, box), static_cast<uint64_t>(rangeLeaves(box) * bakeBytesPerLeaf(r)));
  EXPECT_EQ(estimateBakeBytes(r), estimateBakeBytes(r, VoxelRange::whole(r.domain)));
  EXPECT_EQ(estimateBakeBytes(r, VoxelRange{{5, 0, 0}, {4, 7, 7}}), 0u);
}

TEST(MemoryEstimate, TheBoundsEstimateOfADryRun) {
  const Recipe r = twoGrids();
  const VoxelRange whole = VoxelRange::whole(r.domain);
  const LeafCount count = countLeaves(r, bakeTimeOf(r, r.animation.first, r.quality), true, whole);
  ASSERT_GT(count.leavesKept, 0);
  ASSERT_LT(count.leavesKept, count.leavesTotal);  // the ball leaves most of the box empty
  const BoundsEstimate e = estimateFromBounds(r, whole, count, false);
  EXPECT_EQ(e.activeVoxels, std::min(count.leavesKept * 512 + count.tileVoxels, 40.0 * 24 * 17));
  EXPECT_EQ(e.memoryBytes, count.leavesKept * bakeBytesPerLeaf(r));
  EXPECT_EQ(e.fileBytes, e.activeVoxels * (4 + 12));
  EXPECT_EQ(estimateFromBounds(r, whole, count, true).fileBytes, e.fileBytes / 2);
  // Every leaf kept: the active voxels are the box's, not the leaves' (partial leaves at the edges).
  LeafCount all = count;
  all.leavesKept = all.leavesTotal;
  EXPECT_EQ(estimateFromBounds(r, whole, all, false).activeVoxels, 40.0 * 24 * 17);
}

TEST(CullReport, OneLinePerLevelInWalkOrder) {
  CullStats c;
  c.leavesTotal = 200;
  c.leavesKept = 50;
  for (int l = 0; l < kCullLevels; ++l) c.tested[l] = 10 + static_cast<uint64_t>(l);
  c.boxesTested = 7;
  c.boxesCulled = 3;
  c.boxesTiled = 1;
  const std::string text = describeCullStats(c);
  EXPECT_EQ(text.substr(0, text.find('\n')), "  culling: 50 of 200 leaves evaluated (75.0% of the domain's voxels skipped)");
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2 + kCullLevels);
  const size_t l0 = text.find("level 0 (4096^3 voxel nodes): 10 bounded");
  const size_t boxes = text.find("boxes of 64^3 to 16^3 voxels: 7 bounded, 3 proven empty, 1 constant (tiles)");
  const size_t leaves = text.find("level 2 (8^3 voxel nodes): 12 bounded");
  ASSERT_NE(l0, std::string::npos);
  ASSERT_NE(boxes, std::string::npos);
  ASSERT_NE(leaves, std::string::npos);
  EXPECT_LT(l0, boxes);
  EXPECT_LT(boxes, leaves);
  EXPECT_NE(describeCullStats(CullStats{}).find("(0.0% of"), std::string::npos);  // no division by zero
  // After a bake: the leaves holding an active voxel, against which the evaluated ones count.
  c.leavesActive = 40;
  const std::string baked = describeCullStats(c);
  EXPECT_EQ(std::count(baked.begin(), baked.end(), '\n'), 3 + kCullLevels);
  EXPECT_NE(baked.find("\n    40 leaves hold an active voxel: 1.25x as many evaluated\n"), std::string::npos);
}

TEST(QualityOverrides, PresetThenPrecisionOnTopOfTheRecipes) {
  Quality q;
  q.supersample = 3;
  q.preset = "custom";
  Quality kept = q;
  EXPECT_TRUE(overrideQuality("", "", &kept));
  EXPECT_EQ(kept.supersample, 3);
  EXPECT_EQ(kept.preset, "custom");
  Quality f = q;
  ASSERT_TRUE(overrideQuality("final", "", &f));
  EXPECT_EQ(f.preset, "final");
  EXPECT_EQ(f.supersample, 2);
  EXPECT_TRUE(f.bandLimit);
  ASSERT_TRUE(overrideQuality("final", "double", &f));
  EXPECT_EQ(f.preset, "custom");  // a lever beside a preset
  EXPECT_EQ(f.supersample, 2);
  EXPECT_EQ(f.precision, noise::Precision::kDouble);
  Quality bad = q;
  EXPECT_FALSE(overrideQuality("best", "", &bad));
  EXPECT_FALSE(overrideQuality("final", "half", &bad));
  EXPECT_EQ(bad.supersample, 3);  // untouched on failure
  EXPECT_EQ(bad.preset, "custom");
}

}  // namespace
}  // namespace vdbake
