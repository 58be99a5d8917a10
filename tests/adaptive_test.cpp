// Adaptive sampling (bake/adaptive.h): an adaptive bake is, leaf by leaf, exactly the uniform
// bake of the sampling its pilot chose (culling and band limiting included), the same at any
// thread count and in parts; the pilot spends more samples where the field varies.

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <map>
#include <optional>
#include <string>

#include "bake/adaptive.h"
#include "bake/baker.h"
#include "bake/bake_settings.h"
#include "bake/target_error.h"

namespace vdbake {
namespace {

Quality uniform(int k, bool band) {
  Quality q;
  q.preset = "custom";
  q.supersample = k;
  q.bandLimit = band;
  return q;
}

BakeResult bakeWith(const Recipe& r, const Quality& q, int threads = 0, bool roughness = false,
                    std::optional<VoxelRange> region = std::nullopt) {
  BakeOptions o;
  o.quality = q;
  o.threads = threads;
  o.recordRoughness = roughness;
  o.region = region;
  return bake(r, o);
}

/// Value (0 when inactive) and activity of voxel c of float grid g.
std::pair<float, bool> voxel(const BakeResult& b, size_t g, const openvdb::Coord& c) {
  auto grid = openvdb::gridConstPtrCast<openvdb::FloatGrid>(b.grids[g]);
  float v = 0;
  const bool on = grid->tree().probeValue(c, v);
  return {on ? v : 0.0f, on};
}

const char* kClouds = VDBAKE_SOURCE_DIR "/recipes/clouds.toml";

/// The x index of a domain leaf (leaves are numbered x fastest).
uint64_t leafColumn(const Recipe& r, uint64_t leaf) {
  int64_t dims[3];
  leafDims(r.domain, dims);
  return leaf % static_cast<uint64_t>(dims[0]);
}

TEST(AdaptiveBake, EachLeafIsTheUniformBakeOfItsLevel) {
  openvdb::initialize();
  for (bool band : {false, true}) {
    const Recipe r = loadRecipe(kClouds, {"domain.resolution=32"});
    const Quality q = adaptiveQuality(2e-3, band);
    const BakeResult a = bakeWith(r, q, 0, true);
    std::map<int, BakeResult> levels;
    for (int k : kAdaptiveLevels) levels[k] = bakeWith(r, uniform(k, band));
    std::map<uint64_t, int> level;
    int used[5] = {};
    for (const auto& [leaf, rough] : a.leafRoughness) ++used[level[leaf] = adaptiveLevel(rough, q.adaptiveTolerance)];
    EXPECT_GT(used[1], 0);
    EXPECT_GT(used[2] + used[4], 0) << "the tolerance refines no leaf: the test would not test refinement";
    EXPECT_EQ(a.stats.leavesAtLevel[1], static_cast<uint64_t>(used[1]));
    EXPECT_EQ(a.stats.leavesAtLevel[4], static_cast<uint64_t>(used[4]));
    int64_t dims[3];
    leafDims(r.domain, dims);
    uint64_t compared = 0;
    for (int z = 0; z < r.domain.dims[2]; ++z)
      for (int y = 0; y < r.domain.dims[1]; ++y)
        for (int x = 0; x < r.domain.dims[0]; ++x) {
          const uint64_t leaf = static_cast<uint64_t>(x / 8 + dims[0] * (y / 8 + dims[1] * (z / 8)));
          const auto it = level.find(leaf);
          const int k = it == level.end() ? 1 : it->second;  // not evaluated: culled, empty at every level
          const openvdb::Coord c(x, y, z);
          for (size_t g = 0; g < r.grids.size(); ++g) {
            if (r.grids[g].kind != GridKind::kScalar) continue;
            ASSERT_EQ(voxel(a, g, c), voxel(levels[k], g, c)) << "band " << band << " grid " << r.grids[g].name << " at " << c
                                                              << " (level " << k << ")";
            ++compared;
          }
        }
    EXPECT_GT(compared, 0u);
  }
}

TEST(AdaptiveBake, SameVoxelsAtAnyThreadCountAndInParts) {
  openvdb::initialize();
  const Recipe r = loadRecipe(kClouds, {"domain.resolution=40"});
  const Quality q = adaptiveQuality(2e-3, true);
  const BakeResult one = bakeWith(r, q, 1);
  const BakeResult four = bakeWith(r, q, 4);
  // Two parts split mid-leaf (x = 20): a leaf's level comes from its whole pilot, not the part's voxels.
  VoxelRange left = VoxelRange::whole(r.domain), right = left;
  left.hi[0] = 19;
  right.lo[0] = 20;
  const BakeResult a = bakeWith(r, q, 2, false, left), b = bakeWith(r, q, 2, false, right);
  size_t g = 0;
  while (r.grids[g].name != "density") ++g;
  for (int z = 0; z < r.domain.dims[2]; ++z)
    for (int y = 0; y < r.domain.dims[1]; ++y)
      for (int x = 0; x < r.domain.dims[0]; ++x) {
        const openvdb::Coord c(x, y, z);
        const auto whole = voxel(one, g, c);
        ASSERT_EQ(whole, voxel(four, g, c)) << c;
        ASSERT_EQ(whole, voxel(x < 20 ? a : b, g, c)) << c;
      }
}

TEST(AdaptiveBake, RoughLeavesGetMoreSamplesThanSmoothOnes) {
  // A field flat on one side (x < 0) and a fine sine on the other: the pilot refines only the
  // latter, and the flat leaves beside it (their halo sees the kink at x = 0).
  openvdb::initialize();
  const Recipe r = parseRecipe(R"toml(
[domain]
min = [-1, -1, -1]
max = [1, 1, 1]
resolution = 32
[fields.f]
type = "expr"
expr = "x < 0 ? 0.5 : 0.5 + 0.4 * sin(40 * x) * sin(37 * y)"
[grids.density]
field = "f"
)toml",
                               "rough.toml", {}, ".");
  const Quality q = adaptiveQuality(1e-3, false);
  const BakeResult a = bakeWith(r, q, 0, true);
  int smoothSide[5] = {}, roughSide[5] = {};
  for (const auto& [leaf, rough] : a.leafRoughness) {
    const uint64_t column = leafColumn(r, leaf);  // x from -1: 0 and 1 flat, 2 and 3 rough
    if (column != 1) ++(column == 0 ? smoothSide : roughSide)[adaptiveLevel(rough, q.adaptiveTolerance)];
  }
  EXPECT_GT(smoothSide[1], 0);
  EXPECT_EQ(smoothSide[2] + smoothSide[4], 0);
  EXPECT_EQ(roughSide[1], 0);
  EXPECT_GT(roughSide[4], 0);
  EXPECT_LT(a.stats.samplesEvaluated, bakeWith(r, uniform(4, false)).stats.samplesEvaluated);
}

TEST(AdaptiveBake, AFlatLeafBesideAnEdgeIsReadAcrossItsFace) {
  // Density 1 for x < 0.26, below the threshold beyond: the edge lies inside voxel x = 8, the first
  // of the second leaf column, before its centre, so every centre of that leaf reads below the
  // threshold (a flat pilot) while its cell averages along x = 8 are 0.32. Only the halo, the
  // first leaf's values across the face, shows the edge.
  openvdb::initialize();
  const Recipe r = parseRecipe(R"toml(
[domain]
min = [0, 0, 0]
max = [1, 1, 1]
resolution = 32
[fields.f]
type = "expr"
expr = "x < 0.26 ? 1 : 0.005"
[grids.density]
field = "f"
threshold = 0.01
)toml",
                               "edge.toml", {}, ".");
  const Quality q = adaptiveQuality(1e-3, false);
  const BakeResult a = bakeWith(r, q, 0, true);
  size_t beside = 0;
  for (const auto& [leaf, rough] : a.leafRoughness)
    if (leafColumn(r, leaf) == 1) {
      EXPECT_EQ(adaptiveLevel(rough, q.adaptiveTolerance), kAdaptiveMaxLevel) << "leaf " << leaf << " roughness " << rough;
      ++beside;
    }
  EXPECT_EQ(beside, 16u) << "the second column of 4 x 4 x 4 leaves";
  // Its voxels along the edge are the 4^3 bake's: 1 of 4 sub-samples along x lies before it.
  const BakeResult four = bakeWith(r, uniform(4, false));
  for (int y = 0; y < r.domain.dims[1]; y += 5)
    for (int z = 0; z < r.domain.dims[2]; z += 7) {
      const openvdb::Coord c(8, y, z);
      EXPECT_EQ(voxel(a, 0, c), voxel(four, 0, c)) << c;
      EXPECT_FLOAT_EQ(voxel(a, 0, c).first, 0.25f * 1 + 0.75f * 0.005f) << c;
    }
}

TEST(AdaptiveBake, SamplingNamesParse) {
  const Recipe r = loadRecipe(kClouds, {"domain.resolution=16"});
  for (int k = 1; k <= 5; ++k) {
    EXPECT_EQ(samplingQuality(r, "ss" + std::to_string(k)).supersample, k);
    EXPECT_TRUE(samplingQuality(r, "ss" + std::to_string(k) + "-band").bandLimit);
  }
  const Quality a = samplingQuality(r, "adaptive-band@3e-3");
  EXPECT_EQ(a.adaptiveTolerance, 3e-3);
  EXPECT_TRUE(a.bandLimit);
  EXPECT_EQ(samplingQuality(r, "adaptive").adaptiveTolerance, kDefaultAdaptiveTolerance);
  EXPECT_EQ(samplingQuality(r, adaptiveName(5e-4, false)).adaptiveTolerance, 5e-4);
  for (const char* bad : {"ss6", "ss0", "adaptive@", "adaptive@-1", "adaptive@x", "adaptive-bands"})
    EXPECT_THROW(samplingQuality(r, bad), SettingsError) << bad;
}

}  // namespace
}  // namespace vdbake
