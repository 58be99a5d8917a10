// Micro-benchmarks: every node kind of the registry on one 8^3 block, once per SIMD target the
// CPU supports and Highway compiled, plus the bake pipeline (vdbake::bake, no file output) on
// recipes/bench/fbm8.toml at small sizes. Not a ctest test; docs/bench.md explains the numbers.
//
//   build/tests/bench_nodes                              all benchmarks
//   build/tests/bench_nodes --benchmark_filter=node/fbm  one kind, every target
//   build/tests/bench_nodes --vdbake-target              print the dispatched SIMD target, exit
//
// Names: node/KIND/TARGET (samples/s = voxels evaluated per second, one block = 512 samples),
// bake/fbm8/RES/threads:N (Mvox/s of the bake without file output), octaves/fbm/N/gain:G/PRECISION
// (fBm at high octave counts: no denormal stall; float against double kernels),
// write/fbm8/RES/{parallel,serial}/threads:N (the .vdb write of that bake into /dev/shm without
// fsync: vdbake's parallel leaf writer against OpenVDB's serial one, same bytes).

#include <benchmark/benchmark.h>
#include <hwy/targets.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bake/baker.h"
#include "field/fractal.h"
#include "field/registry.h"
#include "io/atomic_file.h"
#include "io/vdb_file.h"
#include "noise/noise.h"
#include "noise/precision.h"
#include "recipe/recipe.h"

#ifndef VDBAKE_SOURCE_DIR
#error "VDBAKE_SOURCE_DIR must name the source tree (for recipes/bench/fbm8.toml)"
#endif

namespace vdbake {
namespace {

using field::BlockPositions;
using field::kBlockSize;

/// The expression benchmarked for kind `expr`: trigonometry, a sqrt (r), a power, a select and a
/// smoothstep, about what the bundled recipes glue with.
constexpr const char* kExpr = "(1 + sin(6*x + 3*y*z)) / 2 * smoothstep(0.2, 0.9, r) + (z > 0.5 ? pow(x, 2) : 0)";

/// One leaf of the fbm8 domain (unit cube at 256^3), the block starting at voxel (128, 64, 32).
BlockPositions benchBlock() {
  BlockPositions p;
  const double h = 1.0 / 256.0;
  for (size_t i = 0; i < kBlockSize; ++i) {
    p.x[i] = (128 + static_cast<double>(i >> 6) + 0.5) * h;
    p.y[i] = (64 + static_cast<double>((i >> 3) & 7) + 0.5) * h;
    p.z[i] = (32 + static_cast<double>(i & 7) + 0.5) * h;
  }
  return p;
}

field::FieldNodePtr makeDefaultNode(const field::NodeKind& kind) {
  field::ParamValues values;
  if (kind.name == "warp")  // samples another field through a Program: no standalone node
    throw std::runtime_error("warp needs a source field; its cost is its source's plus three fBm");
  for (const auto& p : kind.params) {
    if (p.optional) continue;  // absent unless a recipe sets it
    if (p.type == field::ParamType::kString && kind.name == "expr")
      values.set(p.name, std::string(kExpr));
    else
      values.set(p.name, p.defaultValue);
  }
  field::BuildContext ctx;
  ctx.lookup.find = [](std::string_view) { return std::optional<int>(); };  // no other fields
  return kind.factory(values, ctx);
}

void nodeBenchmark(benchmark::State& state, const field::NodeKind* kind, int64_t target) {
  hwy::SetSupportedTargetsForTest(target);
  if (std::string(noise::activeTarget()) != hwy::TargetName(target)) {
    state.SkipWithError("could not force the SIMD target");
    hwy::SetSupportedTargetsForTest(0);
    return;
  }
  field::FieldNodePtr node;
  try {
    node = makeDefaultNode(*kind);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    hwy::SetSupportedTargetsForTest(0);
    return;
  }
  const BlockPositions pos = benchBlock();
  const field::EvalSettings settings;
  const field::BlockContext ctx(pos, settings, nullptr);
  alignas(64) double out[kBlockSize];
  for (auto _ : state) {
    node->evaluate(ctx, out);
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();
  }
  const double samples = static_cast<double>(state.iterations()) * kBlockSize;
  state.SetItemsProcessed(static_cast<int64_t>(samples));
  state.counters["samples/s"] = benchmark::Counter(samples, benchmark::Counter::kIsRate);
  state.counters["ns/sample"] =
      benchmark::Counter(samples, benchmark::Counter::kIsRate | benchmark::Counter::kInvert,
                         benchmark::Counter::kIs1000);
  state.SetLabel(noise::activeTarget());
  hwy::SetSupportedTargetsForTest(0);
}

/// fBm of `octaves` Perlin octaves at `gain` on the bench block, at a precision. Denormals: the
/// octave weights gain^o are doubles (gain 0.05: 0.05^30 = 9e-40 would be subnormal as a float,
/// not as a double) and the kernels work on cell fractions in [0, 1), so high octave counts cost
/// time in proportion and should not stall; ns/octave shows whether they do.
void octaveBenchmark(benchmark::State& state, double octaves, double gain, noise::Precision precision) {
  field::FractalSpec spec;
  spec.octaves = octaves;
  spec.gain = gain;
  const BlockPositions pos = benchBlock();
  field::EvalSettings settings;
  settings.precision = precision;
  alignas(64) double out[kBlockSize];
  for (auto _ : state) {
    field::evaluateFractal(field::FractalKind::kFbm, spec, pos, settings, out);
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();
  }
  const double samples = static_cast<double>(state.iterations()) * kBlockSize;
  state.counters["ns/sample"] =
      benchmark::Counter(samples, benchmark::Counter::kIsRate | benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
  state.counters["ns/octave"] = benchmark::Counter(samples * std::ceil(octaves), benchmark::Counter::kIsRate |
                                                   benchmark::Counter::kInvert, benchmark::Counter::kIs1000);
  state.SetLabel(std::string(noise::precisionName(precision)) + " " + noise::activeTarget());
}

void bakeBenchmark(benchmark::State& state, int resolution, int threads) {
  const std::string path = std::string(VDBAKE_SOURCE_DIR) + "/recipes/bench/fbm8.toml";
  Recipe recipe;
  try {
    recipe = loadRecipe(path, {"domain.resolution=" + std::to_string(resolution)});
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  BakeOptions options;
  options.threads = threads;
  double evaluate = 0, assemble = 0;
  for (auto _ : state) {
    BakeResult r = bake(recipe, options);
    evaluate += r.stats.evaluateSeconds;
    assemble += r.stats.assembleSeconds;
    benchmark::DoNotOptimize(r.grids.data());
  }
  const double n = static_cast<double>(state.iterations());
  const double voxels = n * static_cast<double>(recipe.domain.voxelCount());
  state.SetItemsProcessed(static_cast<int64_t>(voxels));
  state.counters["Mvox/s"] = benchmark::Counter(voxels * 1e-6, benchmark::Counter::kIsRate);
  state.counters["evaluate_ms"] = evaluate / n * 1e3;
  state.counters["assemble_ms"] = assemble / n * 1e3;
  state.SetLabel(noise::activeTarget());
}

/// fbm8 baked once per resolution (the write benchmarks share it).
const BakeResult& fbm8Bake(int resolution) {
  static std::map<int, BakeResult> baked;
  auto it = baked.find(resolution);
  if (it == baked.end()) {
    const Recipe recipe = loadRecipe(std::string(VDBAKE_SOURCE_DIR) + "/recipes/bench/fbm8.toml",
                                     {"domain.resolution=" + std::to_string(resolution)});
    it = baked.emplace(resolution, bake(recipe, BakeOptions{})).first;
  }
  return it->second;
}

void writeBenchmark(benchmark::State& state, int resolution, VdbWriteOptions options, int threads) {
  const BakeResult* baked = nullptr;
  try {
    baked = &fbm8Bake(resolution);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  setDurableWrites(false);  // the write itself, not the disk's fsync
  const std::string path = "/dev/shm/vdbake_bench_write.vdb";
  const openvdb::MetaMap meta;
  for (auto _ : state) writeVdb(path, baked->grids, meta, options);
  std::remove(path.c_str());
  setDurableWrites(true);
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(resolution) * resolution * resolution);
}

void registerAll() {
  std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  for (const field::NodeKind& kind : field::registry())
    for (int64_t target : targets)
      benchmark::RegisterBenchmark(("node/" + kind.name + "/" + hwy::TargetName(target)).c_str(),
                                   nodeBenchmark, &kind, target);
  // Octave counts (8 is the baseline; 30+ where amplitudes fall below float resolution) and the
  // precision lever; names octaves/fbm/N/gain:G/PRECISION.
  for (double gain : {0.5, 0.05})
    for (double octaves : {8.0, 30.0, 64.0})
      for (noise::Precision precision : {noise::Precision::kFloat, noise::Precision::kDouble}) {
        char name[96];
        std::snprintf(name, sizeof name, "octaves/fbm/%g/gain:%g/%s", octaves, gain,
                      std::string(noise::precisionName(precision)).c_str());
        benchmark::RegisterBenchmark(name, octaveBenchmark, octaves, gain, precision);
      }
  for (int resolution : {64, 128})
    for (int threads : {1, 2})
      benchmark::RegisterBenchmark(("bake/fbm8/" + std::to_string(resolution) + "/threads:" +
                                    std::to_string(threads)).c_str(),
                                   bakeBenchmark, resolution, threads)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  // serial: OpenVDB's own leaf writes with Blosc, the baseline; parallel: ours, with Blosc and
  // with the active mask alone (what `auto` picks for this noise).
  const std::pair<const char*, VdbWriteOptions> writers[] = {
      {"serial", {VdbCompression::kBlosc, LeafWrites::kSerial}},
      {"parallel", {VdbCompression::kBlosc, LeafWrites::kParallel}},
      {"parallel-none", {VdbCompression::kNone, LeafWrites::kParallel}}};
  for (int resolution : {128, 256})
    for (const auto& [name, options] : writers)
      for (int threads : {1, 2})
        benchmark::RegisterBenchmark(("write/fbm8/" + std::to_string(resolution) + "/" + name + "/threads:" +
                                      std::to_string(threads)).c_str(),
                                     writeBenchmark, resolution, options, threads)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
}

}  // namespace
}  // namespace vdbake

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i)
    if (std::strcmp(argv[i], "--vdbake-target") == 0) {
      std::printf("%s\n", vdbake::noise::activeTarget());
      return 0;
    }
  openvdb::initialize();
  std::string targets;
  for (int64_t t : hwy::SupportedAndGeneratedTargets()) targets += std::string(hwy::TargetName(t)) + " ";
  benchmark::AddCustomContext("vdbake_simd_dispatched", vdbake::noise::activeTarget());
  benchmark::AddCustomContext("vdbake_simd_benchmarked", targets);
  vdbake::registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
