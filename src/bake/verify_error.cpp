#include "bake/verify_error.h"

#include <chrono>
#include <cstdio>

#include "bake/cost_model.h"

namespace vdbake {
namespace {

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

}  // namespace

VerifyFigures verifyAccuracy(const Recipe& recipe, const Quality& quality, const ProbePlan& probe, double capCost, int threads) {
  const auto start = std::chrono::steady_clock::now();
  VerifyFigures v;
  v.capCost = capCost;
  const Quality ref = referenceQuality();
  const double perVoxel = voxelCost(recipe, ref) + voxelCost(recipe, quality);
  const uint64_t maxVoxels = perVoxel > 0 ? static_cast<uint64_t>(capCost / perVoxel) : UINT64_MAX;
  std::vector<Quality> plannedWith = {ref};
  if (quality.bandLimit) plannedWith.push_back(quality);
  v.plan = planProbes(recipe, probe.frames, plannedWith, maxVoxels, &probe);
  v.modelledCost = perVoxel * static_cast<double>(v.plan.voxels);
  std::vector<BoxError> perBox(v.plan.boxes.size());
  forEachBox(perBox.size(), threads, [&](size_t b) {
    BakeOptions o;
    o.threads = 1;
    o.frame = v.plan.boxes[b].frame;
    o.region = v.plan.boxes[b].range;
    o.quality = ref;
    const BakeResult r = bake(recipe, o);
    o.quality = quality;
    perBox[b] = total(compareBox(recipe, r, bake(recipe, o), o.region.value()), recipe.grids.size());
  });
  v.grids = figuresOf(recipe, v.plan, perBox);
  v.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return v;
}

VerifyOutcome verifyResolution(const Recipe& recipe, const TargetResolution& r, int threads) {
  VerifyOutcome out;
  out.figures = verifyAccuracy(recipe, r.choice.quality, r.figures.plan, r.figures.capCost, threads);
  for (const GridChoice& g : r.choice.grids)
    for (const GridFigure& m : out.figures.grids)
      if (m.grid == g.grid && !(m.rmse <= g.target) && out.passed) {
        out.passed = false;
        out.failure = "--verify: " + g.grid + " RMSE measured " + fmt(m.rmse) + " on " +
                      std::to_string(out.figures.plan.boxes.size()) + " boxes disjoint from the probe's exceeds the target " +
                      fmt(g.target) + " (" + r.choice.candidate + ", probe estimate " + fmt(g.estimate) + ")";
      }
  return out;
}

std::string measuredErrorText(const TargetResolution& r, const VerifyOutcome& v) {
  std::string s;
  for (const GridChoice& g : r.choice.grids)
    for (const GridFigure& m : v.figures.grids)
      if (m.grid == g.grid)
        s += (s.empty() ? "" : ", ") + g.grid + " RMSE " + fmt(m.rmse) + (m.rmse <= g.target ? " <= " : " > ") + fmt(g.target) +
             " (verify, " + std::to_string(v.figures.plan.boxes.size()) + " boxes of " + std::to_string(v.figures.plan.edge) +
             "^3 disjoint from the probe's)";
  return s;
}

std::vector<std::pair<std::string, std::string>> verifyMetadata(const TargetResolution& r, const VerifyOutcome& v) {
  return {{"vdbake:measured_error", measuredErrorText(r, v)}, {"vdbake:verify", v.passed ? "passed" : "failed: " + v.failure}};
}

}  // namespace vdbake
