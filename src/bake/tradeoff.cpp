#include "bake/tradeoff.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <openvdb/openvdb.h>

#include "bake/baker.h"

namespace vdbake {
namespace {

struct Baked {
  BakeResult result;
  std::vector<openvdb::FloatGrid::ConstPtr> grids;  ///< float grids, by name order of the recipe
};

Baked bakeWith(const Recipe& recipe, const Quality& q, const TradeoffOptions& o) {
  BakeOptions b;
  b.threads = o.threads;
  b.region = o.region;
  b.quality = q;
  // Bakes are deterministic; bake at least 3 times (quick ones up to 5 times or about 0.5 s) and
  // keep the fastest time, so scheduling noise on a busy machine does not decide the ranking. A
  // bake of over 2 s (the double-kernel references) is timed once: its noise is small against
  // its length, and repeats would triple the command's run time.
  constexpr double kTimeOnceSeconds = 2.0;
  Baked out;
  out.result = bake(recipe, b);
  double best = out.result.stats.seconds, total = best;
  for (int rep = 1; rep < 5 && (rep < 3 || total < 0.5) && best < kTimeOnceSeconds; ++rep) {
    const double s = bake(recipe, b).stats.seconds;
    best = std::min(best, s);
    total += s;
  }
  out.result.stats.seconds = best;
  for (const auto& g : out.result.grids)
    if (auto f = openvdb::gridConstPtrCast<openvdb::FloatGrid>(g)) out.grids.push_back(f);
  return out;
}

openvdb::FloatGrid::ConstPtr findGrid(const Baked& b, const std::string& name) {
  for (const auto& g : b.grids)
    if (g->getName() == name) return g;
  return nullptr;
}

void compare(const openvdb::FloatGrid& ref, const openvdb::FloatGrid* test, const VoxelRange& r, TradeoffRow* row) {
  auto ra = ref.getConstAccessor();
  openvdb::FloatGrid::ConstAccessor ta = test ? test->getConstAccessor() : ref.getConstAccessor();
  double sum2 = 0, maxAbs = 0, peak = 0;
  uint64_t n = 0, gained = 0, lost = 0;
  for (int64_t z = r.lo[2]; z <= r.hi[2]; ++z)
    for (int64_t y = r.lo[1]; y <= r.hi[1]; ++y)
      for (int64_t x = r.lo[0]; x <= r.hi[0]; ++x) {
        const openvdb::Coord c(static_cast<int>(x), static_cast<int>(y), static_cast<int>(z));
        float rv = 0, tv = 0;
        const bool ron = ra.probeValue(c, rv);
        bool ton = false;
        if (test) ton = ta.probeValue(c, tv);
        const double a = ron ? rv : 0.0, b = ton ? tv : 0.0;
        const double d = b - a;
        sum2 += d * d;
        maxAbs = std::max(maxAbs, std::abs(d));
        peak = std::max(peak, std::abs(a));
        gained += ton && !ron;
        lost += ron && !ton;
        ++n;
      }
  row->rmse = n ? std::sqrt(sum2 / static_cast<double>(n)) : 0.0;
  row->maxAbs = maxAbs;
  row->psnr = row->rmse > 0 && peak > 0 ? 20.0 * std::log10(peak / row->rmse) : std::numeric_limits<double>::infinity();
  row->gained = gained;
  row->lost = lost;
}

void addRows(const Recipe& recipe, const std::string& name, const Baked& ref, const Baked& test, uint64_t voxels,
             const VoxelRange& region, std::vector<TradeoffRow>* rows) {
  for (const auto& rg : ref.grids) {
    TradeoffRow row;
    row.setting = name;
    row.grid = rg->getName();
    row.seconds = test.result.stats.seconds;
    row.nsPerVoxel = voxels ? test.result.stats.seconds * 1e9 / static_cast<double>(voxels) : 0.0;
    row.speedup = test.result.stats.seconds > 0 ? ref.result.stats.seconds / test.result.stats.seconds : 0.0;
    for (const auto& spec : recipe.grids)
      if (spec.name == row.grid) row.thresholded = spec.hasThreshold;
    const auto tg = findGrid(test, row.grid);
    compare(*rg, tg.get(), region, &row);
    rows->push_back(row);
  }
}

}  // namespace

TradeoffSetting supersampleSetting(int k, const std::string& name) {
  TradeoffSetting s;
  s.name = name;
  s.quality.preset = "custom";
  s.quality.supersample = k;
  s.quality.bandLimit = false;
  return s;
}

std::vector<TradeoffSetting> defaultTradeoffSettings() {
  std::vector<TradeoffSetting> out;
  for (const char* p : {"draft", "preview", "final"}) {
    TradeoffSetting s;
    s.name = p;
    qualityPreset(p, &s.quality);
    out.push_back(s);
  }
  // The precision lever at the same sampling as preview and final: what double kernels buy and cost.
  for (const char* p : {"preview", "final"}) {
    TradeoffSetting s;
    s.name = std::string(p) + "-double";
    qualityPreset(p, &s.quality);
    s.quality.preset = "custom";
    s.quality.precision = noise::Precision::kDouble;
    out.push_back(s);
  }
  out.push_back(supersampleSetting(2, "ss2"));
  out.push_back(supersampleSetting(3, "ss3"));
  TradeoffSetting band;
  band.name = "bandlimit";
  band.quality.preset = "custom";
  band.quality.bandLimit = true;
  out.push_back(band);
  return out;
}

VoxelRange defaultTradeoffRegion(const Domain& d, bool* shrunk) {
  VoxelRange r = VoxelRange::whole(d);
  if (shrunk) *shrunk = false;
  if (d.voxelCount() <= uint64_t{96} * 96 * 96) return r;
  if (shrunk) *shrunk = true;
  for (int a = 0; a < 3; ++a) {
    const int64_t n = std::min<int64_t>(64, d.dims[a]);
    r.lo[a] = (d.dims[a] - n) / 2;
    r.hi[a] = r.lo[a] + n - 1;
  }
  return r;
}

TradeoffReport measureTradeoff(const Recipe& recipe, const std::vector<TradeoffSetting>& settings,
                               const TradeoffOptions& options) {
  const VoxelRange& r = options.region;
  for (int a = 0; a < 3; ++a)
    if (r.hi[a] < r.lo[a]) throw std::invalid_argument("tradeoff: empty region");
  if (options.referenceSamples < 1) throw std::invalid_argument("tradeoff: reference samples must be at least 1");
  TradeoffReport report;
  report.region = r;
  report.voxels = 1;
  for (int a = 0; a < 3; ++a) report.voxels *= static_cast<uint64_t>(r.extent(a));

  const int k = options.referenceSamples;
  // The references are double throughout (double kernels as well as double sums), so the float
  // rows' error includes their kernels' rounding.
  auto reference = [](int samples, const std::string& name) {
    TradeoffSetting s = supersampleSetting(samples, name);
    s.quality.precision = noise::Precision::kDouble;
    return s;
  };
  const Baked ref = bakeWith(recipe, reference(k, "reference").quality, options);
  std::map<std::string, Baked> baked;  // by setting name, for the precision gaps
  for (const auto& s : settings) {
    Baked b = bakeWith(recipe, s.quality, options);
    addRows(recipe, s.name, ref, b, report.voxels, r, &report.rows);
    baked.emplace(s.name, std::move(b));
  }
  const std::string suffix = "-double";
  for (const auto& [name, doubled] : baked) {
    if (name.size() <= suffix.size() || name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0) continue;
    const auto single = baked.find(name.substr(0, name.size() - suffix.size()));
    if (single == baked.end()) continue;
    for (const auto& g : single->second.grids) {
      TradeoffRow diff;
      compare(*g, findGrid(doubled, g->getName()).get(), r, &diff);
      report.precisionGaps.push_back({single->first, g->getName(), diff.rmse, diff.maxAbs});
    }
  }
  if (k > 2) {
    const std::string name = "reference-" + std::to_string(k - 2);
    addRows(recipe, name, ref, bakeWith(recipe, reference(k - 2, name).quality, options), report.voxels, r,
            &report.rows);
  }
  addRows(recipe, "reference-" + std::to_string(k), ref, ref, report.voxels, r, &report.rows);
  return report;
}

}  // namespace vdbake
