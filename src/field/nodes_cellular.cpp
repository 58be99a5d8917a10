// Cellular kinds: `worley` (one layer of Worley noise) and `worley_fractal` (an fBm sum of
// Worley layers). Both call noise::evaluateWorley once per octave per block.

#include <cmath>

#include "field/kernel_costs.h"
#include "field/fractal.h"
#include "field/octave_schedule.h"
#include "field/param_groups.h"
#include "field/param_builders.h"
#include "field/registry.h"
#include "noise/precision.h"
#include "noise/worley.h"

namespace vdbake::field {
namespace {

using noise::WorleyParams;

class WorleyNode final : public FieldNode {
 public:
  /// `lattice` places the cells: frequency, shift and seed.
  WorleyNode(const FractalSpec& lattice, WorleyParams params) : mParams(params) {
    for (int a = 0; a < 3; ++a) {
      mTransform.scale[a] = lattice.frequency[a];
      mTransform.offset[a] = lattice.shift[a];
    }
    mTransform.seed = lattice.seed;
  }
  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    noise::evaluateWorley(ctx.settings().precision, mParams, p.x, p.y, p.z, kBlockSize, mTransform, out);
  }
  Interval bounds(const BoundsContext&) const override {
    const noise::WorleyRange r = noise::worleyOutputRange(mParams);
    return {r.lo, r.hi};
  }
  double cost(double) const override {  // field/kernel_costs.h: F1 alone is the cheapest search
    switch (mParams.output) {
      case noise::WorleyOutput::kF1: return kernel_cost::kWorley;
      case noise::WorleyOutput::kCellId:
      case noise::WorleyOutput::kCellValue: return kernel_cost::kWorleyCell;
      default: return kernel_cost::kWorleyF2;
    }
  }

 private:
  WorleyParams mParams;
  noise::NoiseTransform mTransform;
};

/// out = sum_i w_i * worley(p * frequency * lacunarity^i + shift_i), w_i = gain^i with the last
/// octave faded by the fraction of `octaves`, optionally / sum w_i. The octaves (count, weights,
/// lattices) are the OctaveSchedule every other fractal sums.
class WorleyFractalNode final : public FieldNode {
 public:
  WorleyFractalNode(const FractalSpec& octaves, WorleyParams params, bool normalize)
      : mOctaveSpec(octaves), mParams(params) {
    const OctaveSchedule schedule(mOctaveSpec);
    double sum = 0.0;
    for (int o = 0; o < schedule.count(); ++o) sum += schedule.fbmWeight(o);
    // Octaves are at least 1, so the first weight (1) keeps the sum positive.
    mScale = normalize ? 1.0 / sum : 1.0;
  }
  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    const EvalSettings& e = ctx.settings();
    const OctaveSchedule schedule(mOctaveSpec);
    alignas(64) double octave[kBlockSize];
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = 0.0;
    for (int o = 0; o < schedule.count(); ++o) {
      noise::evaluateWorley(e.precision, mParams, p.x, p.y, p.z, kBlockSize, schedule.transform(o, e.time), octave);
      const double weight = mScale * schedule.fbmWeight(o);
      for (size_t i = 0; i < kBlockSize; ++i) out[i] += weight * octave[i];
    }
  }
  Interval bounds(const BoundsContext&) const override {
    const noise::WorleyRange r = noise::worleyOutputRange(mParams);
    const OctaveSchedule schedule(mOctaveSpec);
    Interval sum = Interval::point(0);
    for (int o = 0; o < schedule.count(); ++o) sum = sum + Interval{r.lo, r.hi} * (mScale * schedule.fbmWeight(o));
    return sum;
  }
  double cost(double) const override {  // no band limit: every octave
    return kernel_cost::kWorleyOctave * OctaveSchedule(mOctaveSpec).count();
  }

 private:
  FractalSpec mOctaveSpec;  ///< frequency, shift, seed, octaves, lacunarity and gain of the octaves
  WorleyParams mParams;
  double mScale;
};

// ---- registration ---------------------------------------------------------------------------

/// The documented output ranges (worley.h derives them; tests check them).
constexpr const char* kWorleyRange =
    "f1..f4: [0, B_k] for jitter j with a = (1+j)/2, b = j/2, c = 1+j/2 and N the metric's norm: "
    "B1 = N(a,a,a), B2 = max(B1, N(c,b,b)), B3 = B4 = max(B1, N(c,a,b)); "
    "euclidean at j = 1: 1.7321 (f1, f2), 1.8708 (f3, f4), at j = 0: 0.8660, 1, 1.1180; "
    "manhattan: 1.5(1+j) for all k; chebyshev: (1+j)/2 (f1), 1+j/2 (f2..f4); "
    "minkowski: B1 = 3^(1/p)(1+j)/2; squared: B_k^2; f2_minus_f1: [0, B2]; "
    "combination: bias + sum of c_k * [0, B_k]; cell_id: [0, 1); cell_value: [-1, 1); "
    "with step: [0, 1]";

constexpr ParamKey<bool> kStep{"step"}, kNormalize{"normalize"};
constexpr ParamKey<double> kStepAt{"step_at"}, kStepWidth{"step_width"};
constexpr ParamKey<int64_t> kPeriodAxis[3] = {{"period_x"}, {"period_y"}, {"period_z"}};

}  // namespace

void registerCellularKinds(std::vector<NodeKind>& kinds) {
  {
    NodeKind k;
    k.name = "worley";
    k.doc = "Worley (cellular) noise: distances to the nearest jittered feature points, one per cell; "
            "exact for every jitter and metric, periodic on request.";
    k.range = kWorleyRange;
    const SpecGroups lattice = {placementGroup(4.0)};
    const ParamGroup<WorleyParams> cell = worleyGroup();
    k.params = concatParams({lattice.params(), cell.params});
    k.params.push_back(boolParam(kStep, false, "replace the output by a step: 0 below step_at, 1 above"));
    k.params.push_back(softRange(floatParam(kStepAt, 0.1, -1e6, 1e6, "where the step rises (e.g. F2 - F1 = 0.05: cell borders)"), 0, 1));
    k.params.push_back(softRange(floatParam(kStepWidth, 0.0, 0.0, 1e6,
                                            "0: hard step; > 0: smoothstep over step_at -+ step_width/2 (anti-aliased)"),
                                 0, 0.2));
    for (int a = 0; a < 3; ++a) {
      const std::string axis(1, "xyz"[a]);
      k.params.push_back(intParam(kPeriodAxis[a], 0, 0, 2147483647,
                                  "tile along " + axis + " every this many cells (tile size period / frequency); 0: no tiling"));
    }
    k.factory = [lattice, cell](const ParamValues& v, const BuildContext& ctx) {
      WorleyParams w;
      cell.apply(v, ctx, w);
      w.step = v.get(kStep);
      w.stepAt = v.get(kStepAt);
      w.stepWidth = v.get(kStepWidth);
      for (int a = 0; a < 3; ++a) w.period[a] = v.get(kPeriodAxis[a]);
      return std::make_unique<WorleyNode>(readSpec(lattice, v, ctx), w);
    };
    kinds.push_back(std::move(k));
  }
  {
    NodeKind k;
    k.name = "worley_fractal";
    k.doc = "fBm of Worley noise: sum of gain^i * worley(p * frequency * lacunarity^i), each octave "
            "shifted and reseeded; a fractional octave count fades the last one in.";
    k.range = "the worley output range times sum(w_i), w_i = gain^i faded like every fractal (times 1 with normalize); e.g. euclidean f1, "
              "jitter 1: [0, 1.7321 * sum(w_i)]";
    // The octaves are those of every other fractal: fractional, gain in [0, 2].
    const SpecGroups octaves = {placementGroup(4.0), octavesGroup(3, 1), fbmGainGroup()};
    const ParamGroup<WorleyParams> cell = worleyGroup();
    const std::vector<ParamSpec> sum = octaves.params();
    k.params = concatParams({{sum.begin(), sum.begin() + 3}, cell.params, {sum.begin() + 3, sum.end()}});
    k.params.push_back(boolParam(kNormalize, false, "divide by sum(w_i), keeping the single-layer range"));
    k.factory = [octaves, cell](const ParamValues& v, const BuildContext& ctx) {
      WorleyParams w;
      cell.apply(v, ctx, w);
      return std::make_unique<WorleyFractalNode>(readSpec(octaves, v, ctx), w, v.get(kNormalize));
    };
    kinds.push_back(std::move(k));
  }
}

}  // namespace vdbake::field
