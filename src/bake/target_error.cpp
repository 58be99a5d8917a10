#include "bake/target_error.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include <openvdb/openvdb.h>

#include "bake/baker.h"
#include "bake/cost_model.h"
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

Quality referenceQuality(int k) { return sampled(k, false, noise::Precision::kDouble); }

/// Per grid of one box: squared error sums per channel, and threshold flips.
struct BoxError {
  std::vector<std::array<double, 3>> sse;  ///< per recipe grid
  std::vector<uint64_t> flips;
};

template <typename GridT>
void accumulate(const GridT& ref, const GridT* test, const VoxelRange& r, std::array<double, 3>* sse, uint64_t* flips) {
  using V = typename GridT::ValueType;
  auto ra = ref.getConstAccessor();
  std::unique_ptr<typename GridT::ConstAccessor> ta;
  if (test) ta = std::make_unique<typename GridT::ConstAccessor>(test->getConstAccessor());
  for (int64_t z = r.lo[2]; z <= r.hi[2]; ++z)
    for (int64_t y = r.lo[1]; y <= r.hi[1]; ++y)
      for (int64_t x = r.lo[0]; x <= r.hi[0]; ++x) {
        const openvdb::Coord c(static_cast<int>(x), static_cast<int>(y), static_cast<int>(z));
        V rv = openvdb::zeroVal<V>(), tv = openvdb::zeroVal<V>();
        const bool ron = ra.probeValue(c, rv);
        const bool ton = ta && ta->probeValue(c, tv);
        if (!ron) rv = openvdb::zeroVal<V>();
        if (!ton) tv = openvdb::zeroVal<V>();
        if constexpr (std::is_same_v<V, float>) {
          const double d = static_cast<double>(tv) - static_cast<double>(rv);
          (*sse)[0] += d * d;
        } else {
          for (int a = 0; a < 3; ++a) {
            const double d = static_cast<double>(tv[a]) - static_cast<double>(rv[a]);
            (*sse)[a] += d * d;
          }
        }
        *flips += ron != ton;
      }
}

BoxError compareBox(const Recipe& recipe, const BakeResult& ref, const BakeResult& test, const VoxelRange& r) {
  BoxError e;
  e.sse.assign(recipe.grids.size(), {0.0, 0.0, 0.0});
  e.flips.assign(recipe.grids.size(), 0);
  for (size_t g = 0; g < recipe.grids.size() && g < ref.grids.size(); ++g) {
    if (auto f = openvdb::gridConstPtrCast<openvdb::FloatGrid>(ref.grids[g])) {
      accumulate(*f, openvdb::gridConstPtrCast<openvdb::FloatGrid>(test.grids[g]).get(), r, &e.sse[g], &e.flips[g]);
    } else if (auto v = openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(ref.grids[g])) {
      accumulate(*v, openvdb::gridConstPtrCast<openvdb::Vec3SGrid>(test.grids[g]).get(), r, &e.sse[g], &e.flips[g]);
    }
    if (!recipe.grids[g].hasThreshold) e.flips[g] = 0;  // no threshold: activity is not a decision
  }
  return e;
}

/// Settings baked on every box: the reference, the convergence reference, then the candidates.
std::vector<Quality> probeSettings(const std::vector<TargetCandidate>& candidates) {
  std::vector<Quality> s = {referenceQuality(kReferenceSamples), referenceQuality(kConvergenceSamples)};
  for (const auto& c : candidates) s.push_back(c.quality);
  return s;
}

/// Errors of settings 1.. against setting 0 on one box.
std::vector<BoxError> measureBox(const Recipe& recipe, const ProbeBox& box, const std::vector<Quality>& settings) {
  BakeOptions o;
  o.threads = 1;  // boxes run in parallel instead: one box is a handful of leaves
  o.frame = box.frame;
  o.region = box.range;
  o.quality = settings[0];
  const BakeResult ref = bake(recipe, o);
  std::vector<BoxError> out;
  for (size_t s = 1; s < settings.size(); ++s) {
    o.quality = settings[s];
    out.push_back(compareBox(recipe, ref, bake(recipe, o), box.range));
  }
  return out;
}

/// Whole-domain figures of one setting from the boxes' errors: per frame, the SSE scaled by the
/// box weights over the domain's voxels; the worst frame.
std::vector<GridFigure> figuresOf(const Recipe& recipe, const ProbePlan& plan, const std::vector<std::vector<BoxError>>& perBox,
                                  size_t setting) {
  std::vector<GridFigure> out;
  const double voxels = static_cast<double>(recipe.domain.voxelCount());
  for (size_t g = 0; g < recipe.grids.size(); ++g) {
    GridFigure f;
    f.grid = recipe.grids[g].name;
    for (int64_t frame : plan.frames) {
      std::array<double, 3> sse = {0, 0, 0};
      double flips = 0;
      for (size_t b = 0; b < plan.boxes.size(); ++b) {
        if (plan.boxes[b].frame != frame) continue;
        const BoxError& e = perBox[b][setting];
        for (int a = 0; a < 3; ++a) sse[a] += plan.boxes[b].weight * e.sse[g][a];
        flips += plan.boxes[b].weight * static_cast<double>(e.flips[g]);
      }
      f.rmse = std::max(f.rmse, std::sqrt(*std::max_element(sse.begin(), sse.end()) / voxels));
      f.flips = std::max(f.flips, flips);
    }
    out.push_back(f);
  }
  return out;
}

std::string fmt(double v, const char* format = "%.3g") {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

}  // namespace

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
  for (int k : {1, 2, 4})
    for (bool band : {true, false}) {
      TargetCandidate c;
      c.name = "ss" + std::to_string(k) + (band ? "-band" : "");
      c.quality = sampled(k, band, noise::Precision::kFloat);
      c.voxelCost = voxelCost(recipe, c.quality);
      out.push_back(c);
    }
  std::stable_sort(out.begin(), out.end(),
                   [](const TargetCandidate& a, const TargetCandidate& b) { return a.voxelCost < b.voxelCost; });
  return out;
}

ProbeFigures measureProbes(const Recipe& recipe, const std::vector<int64_t>& frames, int threads) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<TargetCandidate> candidates = targetCandidates(recipe);
  const std::vector<Quality> settings = probeSettings(candidates);
  double perVoxel = 0;
  for (const Quality& q : settings) perVoxel += voxelCost(recipe, q);
  ProbeFigures f;
  // The budget: a share of the cheapest bake the probe can choose, for every frame baked, or the
  // floor (a small fixed cost), whichever is more.
  f.capCost = std::max(kProbeShare * static_cast<double>(frames.size()) *
                           bakeCost(recipe, candidates.front().quality, recipe.domain.voxelCount()),
                       kProbeFloorSeconds * kModelUnitsPerSecond);
  const uint64_t maxVoxels = perVoxel > 0 ? static_cast<uint64_t>(f.capCost / perVoxel) : UINT64_MAX;
  // Non-empty: kept by the reference's plan (widest sampling reach, every octave) or a band-limited
  // candidate's (their bounds describe fewer octaves).
  std::vector<Quality> plannedWith = {settings[0]};
  for (const auto& c : candidates)
    if (c.quality.bandLimit) plannedWith.push_back(c.quality);
  f.plan = planProbes(recipe, frames, plannedWith, maxVoxels);
  f.modelledCost = perVoxel * static_cast<double>(f.plan.voxels);

  // Boxes in parallel, each bake single-threaded; results land by box index, so the sums below
  // run in one order whatever the thread count.
  std::vector<std::vector<BoxError>> perBox(f.plan.boxes.size());
  const unsigned workers = std::max(1u, std::min<unsigned>(threads > 0 ? static_cast<unsigned>(threads)
                                                                        : std::max(1u, std::thread::hardware_concurrency()),
                                                           static_cast<unsigned>(std::max<size_t>(1, perBox.size()))));
  std::vector<std::exception_ptr> errors(workers);
  std::vector<std::thread> pool;
  for (unsigned w = 0; w < workers; ++w)
    pool.emplace_back([&, w] {
      try {
        for (size_t b = w; b < perBox.size(); b += workers) perBox[b] = measureBox(recipe, f.plan.boxes[b], settings);
      } catch (...) {
        errors[w] = std::current_exception();
      }
    });
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);

  f.referenceGap = figuresOf(recipe, f.plan, perBox, 0);
  for (size_t c = 0; c < candidates.size(); ++c) f.candidates.push_back({candidates[c].name, figuresOf(recipe, f.plan, perBox, c + 1)});
  f.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return f;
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
      if (c.grids[grids[i]].rmse * kSafetyMargin < smallest[i]) {
        smallest[i] = c.grids[grids[i]].rmse * kSafetyMargin;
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
  for (size_t c = 0; c < figures.candidates.size(); ++c) {
    bool meets = true;
    for (size_t i = 0; i < targets.size(); ++i)
      meets = meets && figures.candidates[c].grids[grids[i]].rmse * kSafetyMargin <= targets[i].rmse;
    if (!meets) continue;
    TargetChoice choice;
    choice.candidate = figures.candidates[c].name;
    for (const auto& cand : candidates)
      if (cand.name == choice.candidate) choice.quality = cand.quality;
    for (size_t i = 0; i < targets.size(); ++i) {
      const GridFigure& g = figures.candidates[c].grids[grids[i]];
      choice.grids.push_back({targets[i].grid, targets[i].rmse, g.rmse, g.rmse * kSafetyMargin, g.flips});
    }
    return choice;
  }
  std::string reachable;
  for (size_t i = 0; i < targets.size(); ++i)
    reachable += (i ? ", " : "") + targets[i].grid + " " + fmt(smallest[i]) + " (" + smallestBy[i] + ")";
  throw RecipeError("--target-error " + formatTargets(targets) + ": no candidate setting reaches it; the smallest reachable error is " +
                    reachable + ", probe estimate x safety margin " + fmt(kSafetyMargin));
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

std::string describeResolution(const TargetResolution& r) {
  const ProbeFigures& f = r.figures;
  std::string s = "target error " + formatTargets(r.targets) + ": chose " + r.choice.candidate + " (" +
                  std::to_string(r.choice.quality.supersample) + "^3 samples, " +
                  (r.choice.quality.bandLimit ? "band limited" : "every octave") + ", float kernels)\n";
  for (const auto& g : r.choice.grids)
    s += "  " + g.grid + ": probe estimate " + fmt(g.estimate) + " RMS x safety margin " + fmt(kSafetyMargin) + " = " +
         fmt(g.bound) + " <= " + fmt(g.target) + "; about " + fmt(g.flips, "%.0f") + " voxels expected to cross the threshold\n";
  s += "  probe: " + std::to_string(f.plan.boxes.size()) + " boxes of " + std::to_string(f.plan.edge) + "^3 at " +
       std::to_string(f.plan.frames.size()) + " frame(s), " + std::to_string(f.plan.voxels) + " voxels, modelled cost " +
       fmt(f.modelledCost / kModelUnitsPerSecond, "%.2f") + " core-s (cap " + fmt(f.capCost / kModelUnitsPerSecond, "%.2f") +
       " core-s), " + (f.fromCache ? std::string("read from the sidecar") : "took " + fmt(f.seconds, "%.2f") + " s") + "\n";
  if (f.plan.shrunk)
    s += "  the budget bound: boxes of " + std::to_string(f.plan.edge) + "^3 instead of 16^3, " +
         std::to_string(f.plan.boxes.size() / std::max<size_t>(1, f.plan.frames.size())) + " per frame\n";
  s += "  candidates (cheapest first), estimated RMS of";
  for (const auto& t : r.targets) s += " " + t.grid;
  s += ":";
  for (const auto& c : f.candidates) {
    s += " " + c.name;
    for (const auto& t : r.targets)
      for (const auto& g : c.grids)
        if (g.grid == t.grid) s += " " + fmt(g.rmse);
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
  m.push_back({"vdbake:target_probe", describeResolution(*r)});
  return m;
}

}  // namespace vdbake
