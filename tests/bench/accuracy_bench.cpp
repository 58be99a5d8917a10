// Measurements behind docs/accuracy.md, for scripts/accuracy_targets and scripts/fit_cost_model
// (not a ctest test: it times bakes). Interleaved rounds, medians; one thread per bake, timed in
// process CPU seconds (the machine may be shared: wall time would count the others' load).
//
//   accuracy_bench targets RES ROUNDS E1,E2,... RECIPE...
//     per recipe: the 6^3 double reference of the whole RES^3 domain, then every uniform k = 1..5
//     (band limit on, off) and every adaptive candidate; the RMSE of the density grid against the
//     reference and the median CPU seconds of the bake (plan, evaluate, assemble; no file); then
//     for each E the --target-error choice (probed as `bake` probes, no sidecar; the first frame
//     of an animated recipe), its RMSE and CPU seconds.
//   accuracy_bench costs RES ROUNDS [--samples K] [--cull] RECIPE...
//     per recipe: the cost model's units per voxel at K^3 samples (default 1), every octave, float
//     kernels, and the median CPU ns per evaluated voxel of that bake (plan, evaluate, assemble),
//     every leaf evaluated unless --cull (then the bounds pass skips what it proves empty).
//   accuracy_bench leaves RES band|every RECIPE
//     per evaluated leaf of the first frame: its pilot roughness (-1: culled) and the density SSE
//     against the 6^3 double reference at each adaptive level (1, 2, 4 samples per axis): where
//     a pilot reads a leaf smoother than it is.
// Output: tab-separated lines; a line starting with # is a comment.

#include <openvdb/openvdb.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "bake/adaptive.h"
#include "bake/bake_settings.h"
#include "bake/baker.h"
#include "bake/cost_model.h"
#include "bake/target_error.h"
#include "job/target_resolution.h"

namespace {

using namespace vdbake;

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// The frame measured: the first of an animated recipe, else 0.
int64_t firstFrame(const Recipe& r) { return r.animation.enabled ? r.animation.first : 0; }

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Bakes with one thread; stats.seconds is then the bake's CPU seconds.
BakeResult bakeAt(const Recipe& r, const Quality& q, bool cull = true) {
  const double start = cpuSeconds();
  BakeOptions o;
  o.threads = 1;
  o.cull = cull;
  o.frame = firstFrame(r);
  o.quality = q;
  BakeResult b = bake(r, o);
  b.stats.seconds = cpuSeconds() - start;
  return b;
}

/// Density RMSE over the whole domain against `ref`, inactive = 0.
double rmse(const Recipe& r, const BakeResult& ref, const BakeResult& test) {
  size_t g = 0;
  while (r.grids[g].name != "density") ++g;
  auto a = openvdb::gridConstPtrCast<openvdb::FloatGrid>(ref.grids[g])->getConstAccessor();
  auto b = openvdb::gridConstPtrCast<openvdb::FloatGrid>(test.grids[g])->getConstAccessor();
  double sse = 0;
  for (int z = 0; z < r.domain.dims[2]; ++z)
    for (int y = 0; y < r.domain.dims[1]; ++y)
      for (int x = 0; x < r.domain.dims[0]; ++x) {
        float va = 0, vb = 0;
        if (!a.probeValue({x, y, z}, va)) va = 0;
        if (!b.probeValue({x, y, z}, vb)) vb = 0;
        sse += (double(vb) - double(va)) * (double(vb) - double(va));
      }
  return std::sqrt(sse / static_cast<double>(r.domain.voxelCount()));
}

std::vector<double> parseList(const std::string& s) {
  std::vector<double> out;
  size_t start = 0;
  while (start < s.size()) {
    const size_t end = std::min(s.find(',', start), s.size());
    out.push_back(std::strtod(s.substr(start, end - start).c_str(), nullptr));
    start = end + 1;
  }
  return out;
}

int targets(int res, int rounds, const std::vector<double>& es, const std::vector<std::string>& recipes) {
  for (const std::string& path : recipes) {
    const Recipe r = loadRecipe(path, {"domain.resolution=" + std::to_string(res)});
    const auto t0 = std::chrono::steady_clock::now();
    const BakeResult ref = bakeAt(r, referenceQuality());
    std::printf("reference\t%s\t%d\t%.2f\t%.2f\n", r.name.c_str(), res, ref.stats.seconds,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::fflush(stdout);
    std::vector<TargetCandidate> settings = targetCandidates(r);
    // The --target-error choices, probed as a bake would (frames {0}, all cores, no sidecar).
    std::vector<std::pair<double, std::string>> chosen;
    for (double e : es) {
      try {
        const TargetResolution res1 = job::resolveTargetError(r, {firstFrame(r)}, {ErrorTarget{"density", e}}, job::ResolveOptions{});
        chosen.push_back({e, res1.choice.candidate});
        std::printf("probe\t%s\t%g\t%s\t%.3g\t%.2f\n", r.name.c_str(), e, res1.choice.candidate.c_str(),
                    res1.choice.grids[0].estimate, res1.figures.seconds);
      } catch (const std::exception& ex) {
        chosen.push_back({e, ""});
        std::printf("refused\t%s\t%g\t%s\n", r.name.c_str(), e, ex.what());
      }
      std::fflush(stdout);
    }
    std::map<std::string, std::vector<double>> times;
    std::map<std::string, double> errors;
    std::map<std::string, uint64_t> samples;
    for (int round = 0; round < rounds; ++round)
      for (const TargetCandidate& c : settings) {
        const BakeResult b = bakeAt(r, c.quality);
        times[c.name].push_back(b.stats.seconds);
        if (!round) {
          errors[c.name] = rmse(r, ref, b);
          samples[c.name] = b.stats.samplesEvaluated;
        }
      }
    for (const TargetCandidate& c : settings)
      std::printf("setting\t%s\t%s\t%.4g\t%.5f\t%.3f\n", r.name.c_str(), c.name.c_str(), errors[c.name], median(times[c.name]),
                  static_cast<double>(samples[c.name]) / static_cast<double>(r.domain.voxelCount()));
    for (const auto& [e, name] : chosen)
      if (!name.empty())
        std::printf("choice\t%s\t%g\t%s\t%.4g\t%.5f\n", r.name.c_str(), e, name.c_str(), errors[name], median(times[name]));
    std::fflush(stdout);
  }
  return 0;
}

int costs(int res, int rounds, int samples, bool cull, const std::vector<std::string>& recipes) {
  std::vector<Recipe> rs;
  std::vector<std::string> paths;
  for (const std::string& path : recipes) try {
      rs.push_back(loadRecipe(path, {"domain.resolution=" + std::to_string(res)}));
      paths.push_back(path);
    } catch (const std::exception& e) {  // e.g. a mesh recipe: the scene kinds are the CLI's
      std::printf("# skipped %s: %s\n", path.c_str(), e.what());
    }
  Quality q;
  q.preset = "custom";
  q.supersample = samples;
  std::vector<std::vector<double>> ns(rs.size());
  if (!rs.empty()) bakeAt(rs[0], q, cull);  // untimed: the process's first bake pays its start-up
  for (int round = 0; round < rounds; ++round)
    for (size_t i = 0; i < rs.size(); ++i) {
      const BakeResult b = bakeAt(rs[i], q, cull);
      ns[i].push_back(1e9 * b.stats.seconds / static_cast<double>(std::max<uint64_t>(1, b.stats.voxelsEvaluated)));
    }
  for (size_t i = 0; i < rs.size(); ++i)
    std::printf("cost\t%s\t%s\t%.4f\t%.2f\n", paths[i].c_str(), rs[i].name.c_str(), voxelCost(rs[i], q), median(ns[i]));
  return 0;
}

/// Per evaluated leaf of the whole domain: its pilot roughness (band limited or not) and the
/// density SSE against the 6^3 double reference at each adaptive level: where a pilot under-reads.
int leaves(int res, bool band, const std::string& path) {
  const Recipe r = loadRecipe(path, {"domain.resolution=" + std::to_string(res)});
  const BakeResult ref = bakeAt(r, referenceQuality());
  const VoxelRange all = VoxelRange::whole(r.domain);
  size_t g = 0;
  while (r.grids[g].name != "density") ++g;
  std::map<uint64_t, double> rough;
  std::vector<std::vector<BoxError>> errors;  // per level, per leaf (leavesOf order)
  for (int k : kAdaptiveLevels) {
    BakeOptions o;
    o.frame = firstFrame(r);
    o.quality = samplingQuality(r, "ss" + std::to_string(k) + (band ? "-band" : ""));
    o.recordRoughness = k == 1;
    const BakeResult b = bake(r, o);
    for (const auto& [leaf, v] : b.leafRoughness) rough[leaf] = v;
    errors.push_back(compareBox(r, ref, b, all));
  }
  const auto ids = leavesOf(r, all);
  for (size_t l = 0; l < ids.size(); ++l) {
    const auto it = rough.find(ids[l].first);
    std::printf("leaf\t%llu\t%.4g", static_cast<unsigned long long>(ids[l].first), it == rough.end() ? -1.0 : it->second);
    for (const auto& e : errors) std::printf("\t%.4g", e[l].sse[g][0]);
    std::printf("\n");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  openvdb::initialize();
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "targets" && argc > 5)
      return targets(std::atoi(argv[2]), std::atoi(argv[3]), parseList(argv[4]), std::vector<std::string>(argv + 5, argv + argc));
    if (mode == "leaves" && argc == 5) return leaves(std::atoi(argv[2]), std::string(argv[3]) == "band", argv[4]);
    if (mode == "costs" && argc > 4) {
      int samples = 1, i = 4;
      bool cull = false;
      for (; i < argc; ++i) {
        const std::string flag = argv[i];
        if (flag == "--samples" && i + 1 < argc) samples = std::atoi(argv[++i]);
        else if (flag == "--cull") cull = true;
        else break;
      }
      if (samples >= 1 && samples <= 6 && i < argc)
        return costs(std::atoi(argv[2]), std::atoi(argv[3]), samples, cull, std::vector<std::string>(argv + i, argv + argc));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "accuracy_bench: %s\n", e.what());
    return 1;
  }
  std::fprintf(stderr, "usage: accuracy_bench targets RES ROUNDS E1,E2,... RECIPE... | costs RES ROUNDS [--samples K] [--cull] RECIPE... | "
                       "leaves RES band|every RECIPE\n");
  return 2;
}
