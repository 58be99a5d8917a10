#include "bake/pilot_census.h"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "bake/adaptive.h"
#include "bake/baker.h"
#include "bake/cost_model.h"
#include "field/block.h"

namespace vdbake {
namespace {

static_assert(std::size(kAdaptiveLevels) == 3, "ExcessModel keeps the two levels below the top one");

/// The roughness model's SSE of a leaf at k samples per axis: RMS r / k^2 over its 512 voxels.
double modelledSse(double roughness, int k) {
  const double rms = roughness / (k * k);
  return static_cast<double>(field::kBlockSize) * rms * rms;
}

/// Index into ExcessModel's per-level arrays of a level below the top one.
size_t lowerLevel(int k) { return k == kAdaptiveLevels[0] ? 0 : 1; }

/// Cost-model units of one leaf's census: its pilot and its halo, one sample a voxel each.
double leafCensusCost(const Recipe& recipe, bool band) {
  Quality one;  // one sample, float kernels
  one.bandLimit = band;
  return (1 + pilotBlocks(1)) * static_cast<double>(field::kBlockSize) * voxelCost(recipe, one);
}

}  // namespace

PilotCensus takeCensus(const Recipe& recipe, const std::vector<int64_t>& frames, double leafEstimate, double budget,
                       int threads) {
  PilotCensus c;
  double whole = 0;  // the cost of every leaf's census, by the estimate
  for (bool band : {false, true}) whole += static_cast<double>(frames.size()) * leafEstimate * leafCensusCost(recipe, band);
  c.stride = budget > 0 && whole > budget ? static_cast<uint64_t>(std::ceil(whole / budget)) : 1;
  for (bool band : {false, true})
    for (int64_t frame : frames) {
      BakeOptions o;
      o.threads = threads;
      o.frame = frame;
      o.quality = adaptiveQuality(kDefaultAdaptiveTolerance, band);  // the plan and pilot depend on the band limit only
      o.pilotCensusStride = c.stride;
      const BakeResult r = bake(recipe, o);
      FrameCensus f;
      f.frame = frame;
      for (const auto& [leaf, rough] : r.leafRoughness) f.roughness.push_back(rough);
      f.population = static_cast<double>(r.censusPopulation);
      c.sampled += f.roughness.size();
      c.population += r.censusPopulation;
      c.modelledCost += static_cast<double>(f.roughness.size()) * leafCensusCost(recipe, band);
      c.frames[band ? 1 : 0].push_back(std::move(f));
    }
  return c;
}

ExcessModel::ExcessModel(size_t grids) : mRatio(grids), mFlatExcess(grids) {}  // value-initialised: all 0

void ExcessModel::calibrate(double roughness, const BoxError& one, const BoxError& two, const BoxError& four) {
  const BoxError* at[2] = {&one, &two};
  for (size_t g = 0; g < mRatio.size(); ++g)
    for (int a = 0; a < 3; ++a)
      for (int k : {kAdaptiveLevels[0], kAdaptiveLevels[1]}) {
        const double excess = std::max(0.0, at[lowerLevel(k)]->sse[g][a] - four.sse[g][a]);
        const double model = modelledSse(roughness, k);
        if (model > 0) {
          double& ratio = mRatio[g][lowerLevel(k)][a];
          ratio = std::max(ratio, excess / model);
        } else if (k == kAdaptiveLevels[0]) {  // flat (or so nearly that the model underflows): one sample
          mFlatExcess[g][a] = std::max(mFlatExcess[g][a], excess);
        }
      }
}

template <typename LevelOf>
std::vector<std::array<double, 3>> ExcessModel::sum(const FrameCensus& census, LevelOf levelOf) const {
  std::vector<std::array<double, 3>> out(mRatio.size(), {0.0, 0.0, 0.0});
  if (census.roughness.empty()) return out;
  for (double r : census.roughness) {
    const int k = levelOf(r);
    if (k == kAdaptiveMaxLevel) continue;
    const double model = modelledSse(r, k);
    for (size_t g = 0; g < out.size(); ++g)
      for (int a = 0; a < 3; ++a) out[g][a] += model > 0 ? mRatio[g][lowerLevel(k)][a] * model : mFlatExcess[g][a];
  }
  const double scale = census.population / static_cast<double>(census.roughness.size());
  for (auto& g : out)
    for (double& v : g) v *= scale;
  return out;
}

std::vector<std::array<double, 3>> ExcessModel::excess(const FrameCensus& census, double tolerance) const {
  return sum(census, [tolerance](double r) { return adaptiveLevel(r, tolerance); });
}

std::vector<std::array<double, 3>> ExcessModel::excessAtLevel(const FrameCensus& census, int level) const {
  return sum(census, [level](double) { return level; });
}

}  // namespace vdbake
