// Work that must stay bounded whatever the input: dry-run counts on domains far larger than
// memory, the --region parser, the memory estimate of a region.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <openvdb/openvdb.h>

#include "bake/culling.h"
#include "bake/memory_estimate.h"
#include "bake/region.h"
#include "scene/scene_kinds.h"

namespace vdbake {
namespace {

[[maybe_unused]] const bool kSceneKinds = (scene::registerSceneKinds(), openvdb::initialize(), true);

// A ball of radius 100 in a domain of `size` voxels per axis (voxel size 1).
Recipe ball(const std::string& size) {
  return parseRecipe(R"toml(
name = "ball"
[domain]
min = [0, 0, 0]
max = [)toml" + size + ", " + size + ", " + size + R"toml(]
voxel_size = 1
[fields.ball]
type = "shape"
center = [700, 300, 500]
radius = 100
falloff = 10
[grids.density]
field = "ball"
threshold = 0.1
)toml",
                     "ball.toml", {});
}

void expectCountIsPlan(const Recipe& r, const VoxelRange& range, const std::string& what) {
  const BakeTime when = bakeTimeOf(r, r.animation.first, r.quality);
  const LeafPlan plan = planLeaves(r, when, true, range);
  const LeafCount count = countLeaves(r, when, true, range);
  ASSERT_TRUE(count.exact) << what;
  EXPECT_EQ(count.leavesTotal, static_cast<double>(plan.stats.leavesTotal)) << what;
  EXPECT_EQ(count.leavesKept, static_cast<double>(plan.stats.leavesKept)) << what;
  EXPECT_EQ(count.tileVoxels, static_cast<double>(plan.tileVoxels())) << what;
}

TEST(LeafCount, EqualsThePlanForEveryBundledRecipeAndARegion) {
  size_t recipes = 0;
  for (const auto& dir : {std::string(VDBAKE_SOURCE_DIR) + "/recipes", std::string(VDBAKE_SOURCE_DIR) + "/recipes/gallery"}) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".toml") continue;
      const Recipe r = loadRecipe(entry.path().string(), {"domain.resolution=96"});
      expectCountIsPlan(r, VoxelRange::whole(r.domain), entry.path().filename().string());
      VoxelRange part;  // not aligned to leaves or nodes
      for (int a = 0; a < 3; ++a) {
        part.lo[a] = r.domain.dims[a] / 5;
        part.hi[a] = r.domain.dims[a] * 3 / 4;
      }
      expectCountIsPlan(r, part, entry.path().filename().string() + " region");
      ++recipes;
    }
  }
  EXPECT_GE(recipes, 6u);
}

TEST(LeafCount, AHugeSparseDomainCountsExactlyWithinTheBudget) {
  const Recipe small = ball("1024"), huge = ball("1e5");  // 1e15 voxels: ~2e12 leaves
  expectCountIsPlan(small, VoxelRange::whole(small.domain), "1024^3");
  const BakeTime when = bakeTimeOf(huge, 0, huge.quality);
  const LeafCount count = countLeaves(huge, when, true, VoxelRange::whole(huge.domain));
  const LeafCount reference = countLeaves(small, when, true, VoxelRange::whole(small.domain));
  EXPECT_TRUE(count.exact);
  EXPECT_EQ(count.leavesTotal, 12500.0 * 12500.0 * 12500.0);
  EXPECT_EQ(count.leavesKept, reference.leavesKept);  // the same ball
  EXPECT_GT(count.leavesKept, 0.0);
  EXPECT_LE(count.boxesBounded, kCountBudget);
}

TEST(LeafCount, AnAllActiveDomainIsBoundedArithmetically) {
  // 1e21 voxels, every one possibly active: no leaf is visited, the bound is the whole range.
  const Recipe r = parseRecipe(R"toml(
name = "fog"
[domain]
min = [0, 0, 0]
max = [1e7, 1e7, 1e7]
voxel_size = 1
[fields.n]
type = "perlin"
[grids.density]
field = "n"
threshold = 0.0
)toml",
                               "fog.toml", {});
  const LeafCount count = countLeaves(r, bakeTimeOf(r, 0, r.quality), true, VoxelRange::whole(r.domain));
  EXPECT_FALSE(count.exact);
  EXPECT_EQ(count.leavesKept, count.leavesTotal);
  EXPECT_EQ(count.leavesTotal, 1.25e6 * 1.25e6 * 1.25e6);
  EXPECT_LE(count.boxesBounded, kCountBudget);
  const LeafCount dense = countLeaves(r, bakeTimeOf(r, 0, r.quality), false, VoxelRange::whole(r.domain));
  EXPECT_EQ(dense.leavesKept, dense.leavesTotal);
  EXPECT_EQ(dense.boxesBounded, 0u);
}

TEST(Region, ParsesSixFiniteNumbers) {
  const Recipe r = ball("1024");
  VoxelRange v;
  std::string why;
  ASSERT_TRUE(parseRegion(r.domain, "10,20,30,40.4,50,60", &v, &why)) << why;
  EXPECT_EQ(v.lo[0], 10);
  EXPECT_EQ(v.hi[0], 39);  // centres 10.5 .. 39.5 lie in [10, 40.4]
  EXPECT_EQ(v.lo[2], 30);
  ASSERT_TRUE(parseRegion(r.domain, " 0 , 0,0 ,1e9,1e9, 1e9 ", &v, &why)) << why;
  EXPECT_EQ(v.hi[1], 1023);  // clamped to the domain
  EXPECT_EQ(describeRange(v), "0-1023,0-1023,0-1023");
}

TEST(Region, RefusesNaNInfinityAndMalformedText) {
  const Recipe r = ball("1024");
  for (const char* bad : {"nan,0,0,1,1,1", "0,0,0,1,1,NaN", "0,0,0,inf,1,1", "-inf,0,0,1,1,1", "0,0,0,1,infinity,1",
                          "nan(0x1),0,0,1,1,1", "0,0,0,1e999,1,1", "0,0,0,1,1", "0,0,0,1,1,1,1", "0,0,0,1,1,1x",
                          "", ",,,,,", "0,0,0,1,1,1,", "5,0,0,1,1,1", "2000,0,0,3000,1,1"}) {
    VoxelRange v;
    std::string why;
    EXPECT_FALSE(parseRegion(r.domain, bad, &v, &why)) << bad;
    EXPECT_FALSE(why.empty()) << bad;
  }
}

TEST(Region, NaNBoundsHoldNoVoxel) {
  const Recipe r = ball("1024");
  const double lo[3] = {0, std::nan(""), 0}, hi[3] = {10, 10, 10};
  const VoxelRange v = voxelsInBox(r.domain, lo, hi);
  bool empty = false;
  for (int a = 0; a < 3; ++a) empty = empty || v.hi[a] < v.lo[a];
  EXPECT_TRUE(empty);
}

TEST(Region, TheMemoryEstimateCoversOnlyTheRegion) {
  const Recipe r = ball("1e5");
  VoxelRange v;
  std::string why;
  ASSERT_TRUE(parseRegion(r.domain, "0,0,0,64,64,64", &v, &why));
  EXPECT_LT(estimateBakeBytes(r, v), uint64_t{100} << 20);
  EXPECT_GT(estimateBakeBytes(r, v), 0u);
  EXPECT_GT(estimateBakeBytes(r), uint64_t{1} << 50);
}

}  // namespace
}  // namespace vdbake
