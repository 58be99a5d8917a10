// The pilot census (bake/pilot_census.h): a sample of the adaptive plan's leaves with the very
// roughness an adaptive bake reads there, and the bound it puts on the leaves no probe box holds.

#include <gtest/gtest.h>
#include <openvdb/openvdb.h>

#include <string>

#include "bake/adaptive.h"
#include "bake/baker.h"
#include "bake/pilot_census.h"

namespace vdbake {
namespace {

const char* kClouds = VDBAKE_SOURCE_DIR "/recipes/clouds.toml";

BakeResult census(const Recipe& r, bool band, uint64_t stride) {
  BakeOptions o;
  o.quality = adaptiveQuality(kDefaultAdaptiveTolerance, band);
  o.pilotCensusStride = stride;
  return bake(r, o);
}

TEST(PilotCensus, SamplesEveryStrideThLeafOfTheAdaptivePlanWithItsRoughness) {
  openvdb::initialize();
  const Recipe r = loadRecipe(kClouds, {"domain.resolution=32"});
  for (bool band : {false, true}) {
    BakeOptions o;
    o.quality = adaptiveQuality(2e-3, band);
    o.recordRoughness = true;
    const BakeResult whole = bake(r, o);
    ASSERT_GT(whole.leafRoughness.size(), 6u);
    for (uint64_t stride : {1u, 3u}) {
      const BakeResult c = census(r, band, stride);
      EXPECT_EQ(c.censusPopulation, whole.leafRoughness.size());
      ASSERT_EQ(c.leafRoughness.size(), (whole.leafRoughness.size() + stride - 1) / stride);
      for (size_t i = 0; i < c.leafRoughness.size(); ++i)
        EXPECT_EQ(c.leafRoughness[i], whole.leafRoughness[i * stride]) << "band " << band << " stride " << stride << " sample " << i;
      for (const auto& g : c.grids) EXPECT_EQ(g->activeVoxelCount(), 0u) << "a census bakes no voxel";
      EXPECT_EQ(c.stats.samplesEvaluated, c.leafRoughness.size() * 2 * 512);
    }
  }
  BakeOptions uniform;
  uniform.pilotCensusStride = 1;
  EXPECT_THROW(bake(r, uniform), std::logic_error);
}

TEST(PilotCensus, TakesTheSmallestStrideTheBudgetAllows) {
  openvdb::initialize();
  const Recipe r = loadRecipe(kClouds, {"domain.resolution=32"});
  const PilotCensus all = takeCensus(r, {0}, 64, 1e300, 1);
  EXPECT_EQ(all.stride, 1u);
  EXPECT_EQ(all.sampled, all.population);
  EXPECT_GT(all.modelledCost, 0);
  // A tenth of the whole census' cost: a stride of about ten, and about a tenth of its cost.
  const PilotCensus tenth = takeCensus(r, {0}, static_cast<double>(all.population) / 2, all.modelledCost / 10, 1);
  EXPECT_GE(tenth.stride, 9u);
  EXPECT_LE(tenth.stride, 11u);
  EXPECT_EQ(tenth.population, all.population);
  EXPECT_LE(tenth.modelledCost, all.modelledCost / 10 * 1.2);
  ASSERT_EQ(tenth.frames[1].size(), 1u);
  EXPECT_EQ(tenth.frames[1][0].roughness[1], all.frames[1][0].roughness[tenth.stride]);
}

BoxError leafError(double sse) {
  BoxError e(1);
  e.sse[0] = {sse, 0.0, 0.0};
  return e;
}

TEST(ExcessModel, BoundsEachUnprobedLeafByTheLargestRatioOverItsModel) {
  ExcessModel m(1);
  // Probed leaves: r = 0.01 (model at 1 sample 512e-4, at 2: 512 x 2.5e-3^2), errors 0.5, 0.05, 0.01
  // at 1, 2, 4 samples per axis: ratios of excess to model 0.49 / 0.0512 and 0.04 / 0.0032. A
  // rougher leaf whose ratios are smaller changes nothing; a flat one adds its excess to flat ones.
  m.calibrate(0.01, leafError(0.5), leafError(0.05), leafError(0.01));
  m.calibrate(0.02, leafError(0.6), leafError(0.02), leafError(0.01));
  m.calibrate(0.0, leafError(0.002), leafError(0.001), leafError(0.001));
  FrameCensus c;
  c.roughness = {0.0, 0.001, 0.003, 0.05};
  c.population = 8;  // each sampled leaf stands for two
  // TOL 1e-3: 0 and 0.001 take 1 sample, 0.003 takes 2 (0.003 / 4 <= 1e-3), 0.05 takes 4 (no excess).
  const double expected =
      2 * (0.001 + 0.49 / 0.0512 * 512 * 0.001 * 0.001 + 0.04 / 0.0032 * 512 * (0.003 / 4) * (0.003 / 4));
  const auto x = m.excess(c, 1e-3);
  ASSERT_EQ(x.size(), 1u);
  EXPECT_NEAR(x[0][0], expected, 1e-12);
  EXPECT_EQ(x[0][1], 0.0);
  // A tolerance tight enough for every rough leaf to take 4: only the flat leaf is left.
  EXPECT_NEAR(m.excess(c, 1e-6)[0][0], 2 * 0.001, 1e-15);
  // Every leaf at 2 samples per axis (a uniform bake); the flat leaf keeps its excess (measured at 1).
  EXPECT_NEAR(m.excessAtLevel(c, 2)[0][0],
              2 * (0.001 + 0.04 / 0.0032 * 512 * (0.001 * 0.001 + 0.003 * 0.003 + 0.05 * 0.05) / 16), 1e-12);
  // Probed leaves whose error does not fall between levels (never a negative excess), or that
  // have none, calibrate nothing: no excess.
  ExcessModel flat(1);
  flat.calibrate(0.01, leafError(0.001), leafError(0.002), leafError(0.003));
  flat.calibrate(0.02, leafError(0.0), leafError(0.0), leafError(0.0));
  EXPECT_EQ(flat.excess(c, 1e-3)[0][0], 0.0);
}

}  // namespace
}  // namespace vdbake
