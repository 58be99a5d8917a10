#include "bake/target_error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include <openvdb/openvdb.h>

#include "bake/adaptive.h"
#include "bake/baker.h"
#include "bake/cost_model.h"
#include "bake/pilot_census.h"
#include "util/number_text.h"

namespace vdbake {
namespace {

Quality sampled(int k, bool band, noise::Precision precision) {
  Quality q;
  q.preset = "custom";
  q.supersample = k;
  q.bandLimit = band;
  q.bandScale = 1.0;
  q.precision = precision;
  return q;
}

/// Settings baked on every box: the reference, the convergence reference, then kMeasuredSamples
/// band limited and not (measuredIndex).
std::vector<Quality> probeSettings() {
  std::vector<Quality> s = {referenceQuality(kReferenceSamples), referenceQuality(kConvergenceSamples)};
  for (int k : kMeasuredSamples)
    for (bool band : {true, false}) s.push_back(sampled(k, band, noise::Precision::kFloat));
  return s;
}

/// Index in probeSettings() of the measured uniform sampling (k, band).
size_t measuredIndex(int k, bool band) {
  size_t i = 2;
  for (int m : kMeasuredSamples) {
    if (m == k) return i + (band ? 0 : 1);
    i += 2;
  }
  throw std::logic_error("samples per axis " + std::to_string(k) + " are not measured by the probe");
}

/// One box's measurements: per setting after the reference (probeSettings index - 1), per leaf;
/// and the one-sample bakes' pilot roughness of each leaf they evaluated, by band limit.
struct BoxMeasure {
  std::vector<std::vector<BoxError>> perSetting;
  std::map<uint64_t, double> roughness[2];  ///< [0] every octave, [1] band limited
};

BoxMeasure measureBox(const Recipe& recipe, const ProbeBox& box, const std::vector<Quality>& settings) {
  BakeOptions o;
  o.threads = 1;  // boxes run in parallel instead: one box is a handful of leaves
  o.frame = box.frame;
  o.region = box.range;
  o.quality = settings[0];
  const BakeResult ref = bake(recipe, o);
  BoxMeasure m;
  for (size_t s = 1; s < settings.size(); ++s) {
    o.quality = settings[s];
    o.recordRoughness = settings[s].supersample == 1;
    const BakeResult test = bake(recipe, o);
    m.perSetting.push_back(compareBox(recipe, ref, test, box.range));
    if (o.recordRoughness)
      for (const auto& [leaf, r] : test.leafRoughness) m.roughness[settings[s].bandLimit ? 1 : 0][leaf] = r;
  }
  return m;
}

/// What the census needs of the boxes for one band limit: the roughness model calibrated on every
/// probed leaf, and the top level's error per box.
struct CensusCalibration {
  ExcessModel model;
  std::vector<BoxError> topPerBox;
};

CensusCalibration calibrateCensus(const Recipe& recipe, const ProbePlan& plan, const std::vector<BoxMeasure>& boxes, bool band) {
  CensusCalibration c{ExcessModel(recipe.grids.size()), {}};
  for (size_t b = 0; b < boxes.size(); ++b) {
    const auto at = [&](int k) -> const std::vector<BoxError>& { return boxes[b].perSetting[measuredIndex(k, band) - 1]; };
    const auto leaves = leavesOf(recipe, plan.boxes[b].range);
    const auto& rough = boxes[b].roughness[band ? 1 : 0];
    for (size_t l = 0; l < leaves.size(); ++l)
      if (const auto it = rough.find(leaves[l].first); it != rough.end())
        c.model.calibrate(it->second, at(1)[l], at(2)[l], at(kAdaptiveMaxLevel)[l]);
    c.topPerBox.push_back(total(at(kAdaptiveMaxLevel), recipe.grids.size()));
  }
  return c;
}

/// Raises `figures` to the census' bound (bake/pilot_census.h): per frame, the top level's box
/// estimate and bound plus what excess(that frame's census) adds, per grid and channel.
template <typename Excess>
void raiseToCensus(const Recipe& recipe, const ProbePlan& plan, const CensusCalibration& calibration,
                   const std::vector<FrameCensus>& census, Excess excess, std::vector<GridFigure>& figures) {
  const double voxels = static_cast<double>(recipe.domain.voxelCount());
  for (const FrameCensus& frame : census) {
    const std::vector<std::array<double, 3>> added = excess(frame);
    for (size_t g = 0; g < figures.size(); ++g) {
      const FrameSse top = frameSse(plan, calibration.topPerBox, g, frame.frame);
      double sse = 0, bound = 0;
      for (int a = 0; a < 3; ++a) {
        sse = std::max(sse, top.sse[a] + added[g][a]);
        bound = std::max(bound, top.bound[a] + added[g][a]);
      }
      figures[g].rmse = std::max(figures[g].rmse, std::sqrt(sse / voxels));
      figures[g].bound = std::max(figures[g].bound, std::sqrt(bound / voxels));
    }
  }
}

bool hasCensus(const std::vector<FrameCensus>& census) {
  for (const FrameCensus& f : census)
    if (!f.roughness.empty()) return true;
  return false;
}

/// An adaptive candidate on the probe: each probed leaf's error is that of the uniform sampling its
/// pilot chose (bake/adaptive.h: the leaf is exactly that bake there); the leaves the boxes do not
/// hold are bounded through the census, and the figures are the larger of the two. Its cost: the
/// census' mix of levels (else the probed leaves'), pilot and halo included.
CandidateFigures adaptiveFigures(const Recipe& recipe, const ProbePlan& plan, const std::vector<BoxMeasure>& boxes,
                                 const std::vector<FrameCensus>& census, const CensusCalibration& calibration,
                                 const TargetCandidate& c) {
  const bool band = c.quality.bandLimit;
  const double tolerance = c.quality.adaptiveTolerance;
  std::vector<BoxError> perBox;
  std::map<int, double> weightAt;  // box weight of the probed leaves at each level
  for (size_t b = 0; b < boxes.size(); ++b) {
    BoxError sum(recipe.grids.size());
    const auto leaves = leavesOf(recipe, plan.boxes[b].range);
    const auto& rough = boxes[b].roughness[band ? 1 : 0];
    for (size_t l = 0; l < leaves.size(); ++l) {
      const auto it = rough.find(leaves[l].first);
      const int level = adaptiveLevel(it == rough.end() ? 0.0 : it->second, tolerance);
      sum.add(boxes[b].perSetting[measuredIndex(level, band) - 1][l]);
      weightAt[level] += plan.boxes[b].weight;
    }
    perBox.push_back(std::move(sum));
  }
  const auto levelCost = [&](int level) {  // its level's samples and the pilot's blocks
    return voxelCost(recipe, sampled(level, band, noise::Precision::kFloat)) +
           pilotBlocks(level) * voxelCost(recipe, sampled(1, band, noise::Precision::kFloat));
  };
  const bool censused = hasCensus(census);
  if (censused) {  // the census' mix: it stands for the domain, the boxes for a handful of leaves
    weightAt.clear();
    for (const FrameCensus& f : census)
      for (double r : f.roughness) weightAt[adaptiveLevel(r, tolerance)] += f.population / static_cast<double>(f.roughness.size());
  }
  double cost = weightAt.empty() ? c.voxelCost : 0, weight = 0;
  if (weightAt.size() == 1) cost = levelCost(weightAt.begin()->first);  // exactly that uniform's cost and the pilot's
  if (weightAt.size() > 1) {
    for (const auto& [level, w] : weightAt) {
      cost += w * levelCost(level);
      weight += w;
    }
    cost /= weight;
  }
  std::vector<GridFigure> figures = figuresOf(recipe, plan, perBox);
  raiseToCensus(recipe, plan, calibration, census,
                [&](const FrameCensus& f) { return calibration.model.excess(f, tolerance); }, figures);
  return CandidateFigures{c.name, std::move(figures), cost, censused ? "per leaf and census" : "per leaf"};
}

std::string fmt(double v, const char* format = "%.3g") {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

}  // namespace

Quality referenceQuality(int k) { return sampled(k, false, noise::Precision::kDouble); }

std::vector<ErrorTarget> parseErrorTargets(const std::string& text) {
  std::vector<ErrorTarget> out;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    ErrorTarget t;
    std::string number = item;
    if (const size_t eq = item.find('='); eq != std::string::npos) {
      t.grid = item.substr(0, eq);
      number = item.substr(eq + 1);
      if (!findGridType(t.grid)) throw std::invalid_argument("`" + t.grid + "` is not a grid name (" + gridNameList() + ")");
    } else if (!out.empty() || end != text.size()) {
      throw std::invalid_argument("expected E or grid=E,grid=E,... (`" + item + "` names no grid)");
    }
    char* stop = nullptr;
    t.rmse = std::strtod(number.c_str(), &stop);
    if (number.empty() || *stop != '\0' || !std::isfinite(t.rmse) || t.rmse <= 0)
      throw std::invalid_argument("`" + number + "` is not a positive number (an RMSE such as 1e-3)");
    for (const auto& o : out)
      if (o.grid == t.grid) throw std::invalid_argument("grid " + t.grid + " is given twice");
    out.push_back(t);
    start = end + 1;
  }
  return out;
}

std::vector<TargetCandidate> targetCandidates(const Recipe& recipe) {
  std::vector<TargetCandidate> out;
  for (int k = 1; k <= 5; ++k)
    for (bool band : {true, false}) {
      TargetCandidate c;
      c.name = "ss" + std::to_string(k) + (band ? "-band" : "");
      c.quality = sampled(k, band, noise::Precision::kFloat);
      c.voxelCost = voxelCost(recipe, c.quality);
      out.push_back(c);
    }
  std::stable_sort(out.begin(), out.end(),
                   [](const TargetCandidate& a, const TargetCandidate& b) { return a.voxelCost < b.voxelCost; });
  for (double tolerance : kAdaptiveTolerances)
    for (bool band : {true, false}) {
      TargetCandidate c;
      c.name = adaptiveName(tolerance, band);
      c.quality = adaptiveQuality(tolerance, band);
      c.voxelCost = voxelCost(recipe, sampled(kAdaptiveMaxLevel, band, noise::Precision::kFloat));
      out.push_back(c);
    }
  return out;
}

ProbeFigures measureProbes(const Recipe& recipe, const std::vector<int64_t>& frames, int threads) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<TargetCandidate> candidates = targetCandidates(recipe);
  const std::vector<Quality> settings = probeSettings();
  double perVoxel = 0;
  for (const Quality& q : settings)  // the one-sample bakes record roughness: their pilots' blocks too
    perVoxel += voxelCost(recipe, q) * (q.supersample == 1 ? 1 + pilotBlocks(1) : 1);
  ProbeFigures f;
  // The budget: a share of the cheapest bake the probe can choose, for every frame baked, or the
  // floor (a small fixed cost), whichever is more.
  f.capCost = std::max(kProbeShare * static_cast<double>(frames.size()) *
                           bakeCost(recipe, candidates.front().quality, recipe.domain.voxelCount()),
                       kProbeFloorSeconds * kModelUnitsPerSecond);
  // The census' share first (bake/pilot_census.h); the boxes get the rest.
  const double boxBudget = (1.0 - kCensusShare) * f.capCost;
  const uint64_t maxVoxels = perVoxel > 0 ? static_cast<uint64_t>(boxBudget / perVoxel) : UINT64_MAX;
  // Non-empty: kept by the reference's plan (widest sampling reach, every octave) or a band-limited
  // setting's (their bounds describe fewer octaves).
  std::vector<Quality> plannedWith = {settings[0]};
  for (const Quality& q : settings)
    if (q.bandLimit) plannedWith.push_back(q);
  f.plan = planProbes(recipe, frames, plannedWith, maxVoxels);
  f.modelledCost = perVoxel * static_cast<double>(f.plan.voxels);
  double leavesPerFrame = 0;  // at most: every leaf of every non-empty block
  const double leavesPerBlock = std::pow(f.plan.edge / kCullNodeVoxels[kCullLevels - 1], 3);
  for (uint64_t blocks : f.plan.nonEmptyBlocks) leavesPerFrame = std::max(leavesPerFrame, leavesPerBlock * static_cast<double>(blocks));
  const PilotCensus census = takeCensus(recipe, f.plan.frames, leavesPerFrame,
                                        std::max(kCensusShare * f.capCost, f.capCost - f.modelledCost), threads);
  f.modelledCost += census.modelledCost;
  f.censusSampled = census.sampled;
  f.censusPopulation = census.population;

  // Boxes in parallel, each bake single-threaded (one box is a handful of leaves).
  std::vector<BoxMeasure> perBox(f.plan.boxes.size());
  forEachBox(perBox.size(), threads, [&](size_t b) { perBox[b] = measureBox(recipe, f.plan.boxes[b], settings); });

  const auto settingFigures = [&](size_t s) {
    std::vector<BoxError> boxes;
    for (const BoxMeasure& m : perBox) boxes.push_back(total(m.perSetting[s - 1], recipe.grids.size()));
    return figuresOf(recipe, f.plan, boxes);
  };
  f.referenceGap = settingFigures(1);
  std::map<std::pair<int, bool>, std::vector<GridFigure>> measured;
  for (int k : kMeasuredSamples)
    for (bool band : {true, false}) measured[{k, band}] = settingFigures(measuredIndex(k, band));
  const CensusCalibration calibrations[2] = {calibrateCensus(recipe, f.plan, perBox, false),
                                             calibrateCensus(recipe, f.plan, perBox, true)};
  for (const TargetCandidate& c : candidates) {
    const int k = c.quality.supersample;
    const bool band = c.quality.bandLimit;
    const std::vector<FrameCensus>& frames = census.frames[band ? 1 : 0];
    if (c.quality.adaptiveTolerance > 0) {
      f.candidates.push_back(adaptiveFigures(recipe, f.plan, perBox, frames, calibrations[band ? 1 : 0], c));
      continue;
    }
    CandidateFigures u{c.name, measured.at({k, band}), c.voxelCost, "measured"};
    // A uniform level below the top one is the adaptive bake with every leaf there: the census
    // bounds the leaves its boxes miss the same way (flame 80^3, E = 2e-3: ss2-band's boxes read
    // 7.7e-4, bound 1.41e-3, two of four leaves empty; the domain measures 1.86e-3).
    if ((k == kAdaptiveLevels[0] || k == kAdaptiveLevels[1]) && hasCensus(frames)) {
      const CensusCalibration& calibration = calibrations[band ? 1 : 0];
      raiseToCensus(recipe, f.plan, calibration, frames,
                    [&](const FrameCensus& fc) { return calibration.model.excessAtLevel(fc, k); }, u.grids);
      u.source = "measured and census";
    }
    f.candidates.push_back(std::move(u));
  }
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
}

/// Candidates cheapest first in the cost model (ties: targetCandidates order).
static std::vector<size_t> byCost(const ProbeFigures& figures) {
  std::vector<size_t> order(figures.candidates.size());
  for (size_t c = 0; c < order.size(); ++c) order[c] = c;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return figures.candidates[a].voxelCost < figures.candidates[b].voxelCost;
  });
  return order;
}

TargetChoice chooseCandidate(const Recipe& recipe, const ProbeFigures& figures, const std::vector<ErrorTarget>& targets) {
  const auto gridIndex = [&](const std::string& name) {
    for (size_t g = 0; g < recipe.grids.size(); ++g)
      if (recipe.grids[g].name == name) return g;
    throw RecipeError("--target-error " + formatTargets(targets) + ": " + recipe.path + " has no " + name + " grid");
  };
  std::vector<size_t> grids;
  for (const auto& t : targets) grids.push_back(gridIndex(t.grid));
  const std::vector<TargetCandidate> candidates = targetCandidates(recipe);
  // The smallest error each target can be promised: the best candidate's bound, and never below
  // the reference's own convergence (it cannot certify less).
  std::vector<double> smallest(targets.size(), HUGE_VAL);
  std::vector<std::string> smallestBy(targets.size());
  for (size_t i = 0; i < targets.size(); ++i) {
    for (const auto& c : figures.candidates)
      if (c.grids[grids[i]].bound < smallest[i]) {
        smallest[i] = c.grids[grids[i]].bound;
        smallestBy[i] = c.name;
      }
    smallest[i] = std::max(smallest[i], figures.referenceGap[grids[i]].rmse);
  }
  for (size_t i = 0; i < targets.size(); ++i) {
    const double gap = figures.referenceGap[grids[i]].rmse;
    if (targets[i].rmse < gap)
      throw RecipeError("--target-error " + formatTargets(targets) + ": " + targets[i].grid + " " + fmt(targets[i].rmse) +
                        " is below what the probe can certify (its 4^3 and 6^3 double references differ by " + fmt(gap) +
                        " RMS); the smallest reachable error is " + fmt(smallest[i]) + " (" + smallestBy[i] + ")");
  }
  for (size_t c : byCost(figures)) {
    bool meets = true;
    for (size_t i = 0; i < targets.size(); ++i)
      meets = meets && figures.candidates[c].grids[grids[i]].bound <= targets[i].rmse;
    if (!meets) continue;
    TargetChoice choice;
    choice.candidate = figures.candidates[c].name;
    for (const auto& cand : candidates)
      if (cand.name == choice.candidate) choice.quality = cand.quality;
    for (size_t i = 0; i < targets.size(); ++i) {
      const GridFigure& g = figures.candidates[c].grids[grids[i]];
      choice.grids.push_back({targets[i].grid, targets[i].rmse, g.rmse, g.bound, g.flips});
    }
    return choice;
  }
  std::string reachable;
  for (size_t i = 0; i < targets.size(); ++i)
    reachable += (i ? ", " : "") + targets[i].grid + " " + fmt(smallest[i]) + " (" + smallestBy[i] + ")";
  throw RecipeError("--target-error " + formatTargets(targets) + ": no candidate setting reaches it; the smallest reachable error is " +
                    reachable + " (the probe's 95% bound)");
}

void checkTargetGrids(const Recipe& recipe, const std::vector<ErrorTarget>& targets) {
  for (const auto& t : targets) {
    bool found = false;
    for (const auto& g : recipe.grids) found = found || g.name == t.grid;
    if (!found) throw RecipeError("--target-error " + formatTargets(targets) + ": " + recipe.path + " has no " + t.grid + " grid");
  }
}

std::string formatTargets(const std::vector<ErrorTarget>& targets) {
  std::string s;
  for (const auto& t : targets) s += (s.empty() ? "" : ",") + t.grid + "=" + formatNumber(t.rmse);
  return s;
}

std::string describeResolution(const TargetResolution& r, bool run) {
  const ProbeFigures& f = r.figures;
  std::string samples = std::to_string(r.choice.quality.supersample) + "^3 samples";
  bool censused = false;  // the choice's bound takes the pilot census in
  for (const auto& c : f.candidates) {
    if (c.name != r.choice.candidate) continue;
    censused = c.source.find("census") != std::string::npos;
    if (r.choice.quality.adaptiveTolerance > 0)
      samples = "adaptive: 1, 2 or 4 samples per axis by leaf, modelled cost " + fmt(c.voxelCost) + " a voxel on the probe";
  }
  std::string s = "target error " + formatTargets(r.targets) + ": chose " + r.choice.candidate + " (" + samples + ", " +
                  (r.choice.quality.bandLimit ? "band limited" : "every octave") + ", float kernels)\n";
  for (const auto& g : r.choice.grids)
    s += "  " + g.grid + ": probe estimate " + fmt(g.estimate) + " RMS, its 95% bound from the boxes' spread" +
         (censused ? " and the pilot census " : " ") + fmt(g.bound) +
         " <= " + fmt(g.target) + "; about " + fmt(g.flips, "%.0f") + " voxels expected to cross the threshold\n";
  s += "  probe: " + std::to_string(f.plan.boxes.size()) + " boxes of " + std::to_string(f.plan.edge) + "^3 at " +
       std::to_string(f.plan.frames.size()) + " frame(s), " + std::to_string(f.plan.voxels) + " voxels, modelled cost " +
       fmt(f.modelledCost / kModelUnitsPerSecond, "%.2f") + " core-s (cap " + fmt(f.capCost / kModelUnitsPerSecond, "%.2f") +
       " core-s)" + (!run ? std::string() : f.fromCache ? ", read from the sidecar" : ", took " + fmt(f.seconds, "%.2f") + " s") + "\n";
  if (f.censusPopulation > 0)
    s += "  pilot census: " + std::to_string(f.censusSampled) + " leaf pilots of " + std::to_string(f.censusPopulation) +
         " (both band limits, every probed frame): the adaptive settings' mix of levels\n";
  if (f.plan.shrunk)
    s += "  the budget bound: boxes of " + std::to_string(f.plan.edge) + "^3 instead of 16^3, " +
         std::to_string(f.plan.boxes.size() / std::max<size_t>(1, f.plan.frames.size())) + " per frame\n";
  s += "  candidates (cheapest first; uniform ones measured, adaptive scored per leaf; 1 and 2 samples per axis and adaptive "
       "bounded by the census too), estimated RMS "
       "(95% bound) of";
  for (const auto& t : r.targets) s += " " + t.grid;
  s += ":";
  for (size_t i : byCost(f)) {
    const CandidateFigures& c = f.candidates[i];
    s += " " + c.name;
    for (const auto& t : r.targets)
      for (const auto& g : c.grids)
        if (g.grid == t.grid) s += " " + fmt(g.rmse) + " (" + fmt(g.bound) + ")";
    s += ";";
  }
  s += "\n  reference 4^3 vs 6^3 double:";
  for (const auto& t : r.targets)
    for (const auto& g : f.referenceGap)
      if (g.grid == t.grid) s += " " + g.grid + " " + fmt(g.rmse);
  return s;
}

std::string expectedErrorText(const TargetResolution* r) {
  if (!r) return "not measured";
  std::string s;
  for (const auto& g : r->choice.grids) s += (s.empty() ? "" : ", ") + g.grid + " RMSE <= " + fmt(g.bound) + " (probe)";
  return s;
}

std::vector<std::pair<std::string, std::string>> resolutionMetadata(const TargetResolution* r) {
  std::vector<std::pair<std::string, std::string>> m = {{"vdbake:expected_error", expectedErrorText(r)}};
  if (!r) return m;
  m.push_back({"vdbake:target_error", formatTargets(r->targets)});
  m.push_back({"vdbake:target_choice", r->choice.candidate});
  m.push_back({"vdbake:target_probe", describeResolution(*r, false)});
  return m;
}

}  // namespace vdbake
