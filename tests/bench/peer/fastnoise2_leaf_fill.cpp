// FastNoise2 as a benchmark peer: fills the 8^3 leaves of a vdbake bench domain (the unit cube at
// RES^3, every leaf) with one FastNoise2 generator and prints the compute time. Built only by
// scripts/bench_peer against a FastNoise2 build the user passes (never by CMake's default build:
// the project does not depend on FastNoise2). docs/bench_peer.md explains the matching.
//
//   fastnoise2_leaf_fill --case fbm|simplex_fbm|worley|store --simd SSE41|AVX2|AVX512
//                        --threads N --resolution RES --frequency F
//                        [--octaves N --lacunarity L --gain G] [--jitter J] [--fresh-leaves 1]
//
// Prints one line: `fastnoise2 case=.. simd=<the level it runs> threads=N leaves=N seconds=S
// mvox_per_s=R checksum=C min=.. max=..`. Exit 2 on bad arguments or an unsupported SIMD level.
//
// Matching vdbake (the script passes the recipe's own values):
// - Positions are voxel centres, (i + 0.5) / RES on each axis, the points vdbake samples; the
//   generator's feature scale is 1 / frequency, so a leaf spans the same number of noise cells.
// - One leaf is one GenUniformGrid3D call of 8x8x8 samples. FastNoise2 stores x fastest and an
//   OpenVDB leaf stores z fastest, so the call gets the axes swapped (its x is our z): the buffer
//   then holds the leaf in OpenVDB order. It takes a start position and a step, not indices.
// - Compute only: each thread reuses one 512-float buffer. vdbake's evaluate phase writes into
//   freshly allocated leaves, and first-touching 64 MiB of new pages is about a quarter of its
//   time here (perf: clear_page_erms); `--fresh-leaves 1` makes the peer pay the same, one new
//   2 KiB buffer per leaf, all kept until the end as a grid keeps its leaves. Threads take leaves
//   from a shared counter in runs of 16, as a work-stealing pool would.
// - `--case store` is the ceiling: no noise, each leaf's 512 floats only stored (a constant), into
//   the same buffers (`--fresh-leaves 1`: first touch plus stores). No generator is made, so the
//   figure is the same at every --simd.

#include <FastNoise/FastNoise.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace {

struct Options {
  std::string kind = "fbm";
  std::string simd = "AVX2";
  int threads = 1;
  int resolution = 256;
  float frequency = 4.0f;
  int octaves = 8;
  float lacunarity = 2.0f;
  float gain = 0.5f;
  float jitter = 1.0f;
  bool freshLeaves = false;
};

[[noreturn]] void usage(const std::string& why) {
  std::fprintf(stderr, "fastnoise2_leaf_fill: %s\n", why.c_str());
  std::exit(2);
}

double number(const char* flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v)) usage(std::string(flag) + ": not a number: " + text);
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) usage(flag + " needs a value");
    const char* v = argv[++i];
    if (flag == "--case") o.kind = v;
    else if (flag == "--simd") o.simd = v;
    else if (flag == "--threads") o.threads = static_cast<int>(number(argv[i - 1], v));
    else if (flag == "--resolution") o.resolution = static_cast<int>(number(argv[i - 1], v));
    else if (flag == "--frequency") o.frequency = static_cast<float>(number(argv[i - 1], v));
    else if (flag == "--octaves") o.octaves = static_cast<int>(number(argv[i - 1], v));
    else if (flag == "--lacunarity") o.lacunarity = static_cast<float>(number(argv[i - 1], v));
    else if (flag == "--gain") o.gain = static_cast<float>(number(argv[i - 1], v));
    else if (flag == "--jitter") o.jitter = static_cast<float>(number(argv[i - 1], v));
    else if (flag == "--fresh-leaves") o.freshLeaves = number(argv[i - 1], v) != 0;
    else usage("unknown flag " + flag);
  }
  if (o.threads < 1 || o.threads > 256) usage("--threads must be 1 to 256");
  if (o.resolution < 8 || o.resolution % 8 != 0 || o.resolution > 2048) usage("--resolution must be a multiple of 8, 8 to 2048");
  if (!(o.frequency > 0)) usage("--frequency must be positive");
  if (o.octaves < 1 || o.octaves > 64) usage("--octaves must be 1 to 64");
  return o;
}

FastSIMD::FeatureSet featureSet(const std::string& name) {
  if (name == "SSE41") return FastSIMD::FeatureSet::SSE41;
  if (name == "AVX2") return FastSIMD::FeatureSet::AVX2;
  if (name == "AVX512") return FastSIMD::FeatureSet::AVX512;
  usage("--simd must be SSE41, AVX2 or AVX512, not " + name);
}

const char* featureSetName(FastSIMD::FeatureSet set) {
  switch (set) {
    case FastSIMD::FeatureSet::SSE41: return "SSE41";
    case FastSIMD::FeatureSet::SSE42: return "SSE42";
    case FastSIMD::FeatureSet::AVX: return "AVX";
    case FastSIMD::FeatureSet::AVX2: return "AVX2";
    case FastSIMD::FeatureSet::AVX512: return "AVX512";
    default: return "other";
  }
}

/// The generator for a case, created at (at most) `set`; FastNoise2 falls back to a lower level
/// when the CPU lacks `set`, which the caller detects through GetActiveFeatureSet.
FastNoise::SmartNode<> makeGenerator(const Options& o, FastSIMD::FeatureSet set) {
  const float scale = 1.0f / o.frequency;
  if (o.kind == "worley") {
    // F1 (distance index 0), plain euclidean (not its default squared), no size jitter.
    auto cells = FastNoise::New<FastNoise::CellularDistance>(set);
    cells->SetScale(scale);
    cells->SetDistanceFunction(FastNoise::DistanceFunction::Euclidean);
    cells->SetGridJitter(o.jitter);
    cells->SetDistanceIndex0(0);
    cells->SetReturnType(FastNoise::CellularDistance::ReturnType::Index0);
    return cells;
  }
  FastNoise::SmartNode<> basis;
  if (o.kind == "fbm") {
    auto perlin = FastNoise::New<FastNoise::Perlin>(set);
    perlin->SetScale(scale);
    basis = perlin;
  } else if (o.kind == "simplex_fbm") {
    auto simplex = FastNoise::New<FastNoise::Simplex>(set);
    simplex->SetScale(scale);
    basis = simplex;
  } else {
    usage("--case must be fbm, simplex_fbm or worley, not " + o.kind);
  }
  auto fbm = FastNoise::New<FastNoise::FractalFBm>(set);
  fbm->SetSource(basis);
  fbm->SetOctaveCount(o.octaves);
  fbm->SetLacunarity(o.lacunarity);
  fbm->SetGain(o.gain);
  return fbm;
}

struct Partial {
  double sum = 0;
  float lo = std::numeric_limits<float>::infinity();
  float hi = -std::numeric_limits<float>::infinity();
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const FastSIMD::FeatureSet want = featureSet(o.simd);
  const bool storeOnly = o.kind == "store";
  FastNoise::SmartNode<> gen = storeOnly ? FastNoise::SmartNode<>() : makeGenerator(o, want);
  if (!storeOnly && !gen) usage(o.simd + ": not compiled into this FastNoise2 build");
  if (!storeOnly && gen->GetActiveFeatureSet() != want)
    usage(o.simd + ": this CPU runs FastNoise2 at " + featureSetName(gen->GetActiveFeatureSet()) + " at most");

  const int perAxis = o.resolution / 8;
  const int leaves = perAxis * perAxis * perAxis;
  const float h = 1.0f / static_cast<float>(o.resolution);
  constexpr int kRun = 16;  // leaves taken per grab of the shared counter
  std::atomic<int> next{0};
  std::vector<Partial> partials(static_cast<size_t>(o.threads));
  std::vector<std::unique_ptr<float[]>> grid(o.freshLeaves ? static_cast<size_t>(leaves) : 0);

  auto work = [&](int t) {
    alignas(64) float reused[512];
    Partial p;
    for (int first; (first = next.fetch_add(kRun)) < leaves;) {
      for (int leaf = first; leaf < first + kRun && leaf < leaves; ++leaf) {
        float* buffer = reused;
        if (o.freshLeaves) {
          grid[static_cast<size_t>(leaf)].reset(new float[512]);  // uninitialised, as the fill writes it all
          buffer = grid[static_cast<size_t>(leaf)].get();
        }
        // Leaf order as vdbake's leaf list: x outermost, z innermost.
        const int lx = leaf / (perAxis * perAxis), ly = (leaf / perAxis) % perAxis, lz = leaf % perAxis;
        const float x0 = (static_cast<float>(lx * 8) + 0.5f) * h;
        const float y0 = (static_cast<float>(ly * 8) + 0.5f) * h;
        const float z0 = (static_cast<float>(lz * 8) + 0.5f) * h;
        if (storeOnly) {
          // A value that changes per leaf, so the stores cannot be hoisted or merged away.
          std::fill(buffer, buffer + 512, x0 + y0 + z0);
          p.lo = std::min(p.lo, buffer[0]);
          p.hi = std::max(p.hi, buffer[511]);
          p.sum += buffer[leaf & 511];
          continue;
        }
        // Swapped: FastNoise2's x (fastest) is OpenVDB's z.
        const FastNoise::OutputMinMax r = gen->GenUniformGrid3D(buffer, z0, y0, x0, 8, 8, 8, h, h, h, 0);
        p.lo = std::min(p.lo, r.min);
        p.hi = std::max(p.hi, r.max);
        p.sum += buffer[leaf & 511];  // one value per leaf keeps the fill observable
      }
    }
    partials[static_cast<size_t>(t)] = p;
  };

  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  for (int t = 1; t < o.threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  Partial total;
  for (const Partial& p : partials) {
    total.sum += p.sum;
    total.lo = std::min(total.lo, p.lo);
    total.hi = std::max(total.hi, p.hi);
  }
  const double voxels = static_cast<double>(leaves) * 512.0;
  std::printf("fastnoise2 case=%s simd=%s threads=%d fresh_leaves=%d leaves=%d seconds=%.6f mvox_per_s=%.3f checksum=%.6g min=%.4g max=%.4g\n",
              o.kind.c_str(), featureSetName(storeOnly ? want : gen->GetActiveFeatureSet()), o.threads, o.freshLeaves ? 1 : 0, leaves, seconds,
              voxels / seconds * 1e-6, total.sum, static_cast<double>(total.lo), static_cast<double>(total.hi));
  return 0;
}
