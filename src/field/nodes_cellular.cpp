// Cellular kinds: `worley` (one layer of Worley noise) and `worley_fractal` (an fBm sum of
// Worley layers). Both call noise::evaluateWorley once per octave per block.

#include <cmath>

#include "field/fractal.h"
#include "field/param_builders.h"
#include "field/registry.h"
#include "noise/precision.h"
#include "noise/worley.h"

namespace vdbake::field {
namespace {

using noise::WorleyParams;

struct LatticeSettings {
  Vec3 frequency{4, 4, 4};
  Vec3 offset{0, 0, 0};
  uint32_t seed = 0;
};

class WorleyNode final : public FieldNode {
 public:
  WorleyNode(LatticeSettings lattice, WorleyParams params) : mParams(params) {
    for (int a = 0; a < 3; ++a) {
      mTransform.scale[a] = lattice.frequency[a];
      mTransform.offset[a] = lattice.offset[a];
    }
    mTransform.seed = lattice.seed;
  }
  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    noise::evaluateWorley(p.precision, mParams, p.x, p.y, p.z, kBlockSize, mTransform, out);
  }
  Interval bounds(const BoundsContext&) const override {
    const noise::WorleyRange r = noise::worleyOutputRange(mParams);
    return {r.lo, r.hi};
  }
  double cost(double) const override { return kWorleyCost; }

 private:
  static constexpr double kWorleyCost = 3.0;  // 27 cells searched (fractal.cpp's basisCost)
  WorleyParams mParams;
  noise::NoiseTransform mTransform;
};

/// out = sum_i gain^i * worley(p * frequency * lacunarity^i + shift_i), optionally / sum gain^i.
class WorleyFractalNode final : public FieldNode {
 public:
  WorleyFractalNode(LatticeSettings lattice, WorleyParams params, int octaves, double lacunarity,
                    double gain, bool normalize)
      : mParams(params), mOctaves(octaves), mGain(gain) {
    // The octaves' frequencies, shifts and seeds are those of every other fractal kind.
    mOctaveSpec.frequency = lattice.frequency;
    mOctaveSpec.shift = lattice.offset;
    mOctaveSpec.seed = lattice.seed;
    mOctaveSpec.lacunarity = lacunarity;
    double sum = 0.0, w = 1.0;
    for (int o = 0; o < octaves; ++o, w *= gain) sum += w;
    mScale = normalize ? 1.0 / sum : 1.0;
  }
  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    alignas(64) double octave[kBlockSize];
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = 0.0;
    double weight = mScale;
    for (int o = 0; o < mOctaves; ++o, weight *= mGain) {
      noise::evaluateWorley(p.precision, mParams, p.x, p.y, p.z, kBlockSize, octaveTransform(mOctaveSpec, o, p.time),
                            octave);
      for (size_t i = 0; i < kBlockSize; ++i) out[i] += weight * octave[i];
    }
  }
  Interval bounds(const BoundsContext&) const override {
    const noise::WorleyRange r = noise::worleyOutputRange(mParams);
    Interval sum = Interval::point(0);
    double weight = mScale;
    for (int o = 0; o < mOctaves; ++o, weight *= mGain) sum = sum + Interval{r.lo, r.hi} * weight;
    return sum;
  }
  double cost(double) const override { return 3.0 * mOctaves; }  // no band limit: every octave

 private:
  FractalSpec mOctaveSpec;  ///< frequency, shift, seed and lacunarity of the octaves
  WorleyParams mParams;
  int mOctaves;
  double mGain, mScale;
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

std::vector<ParamSpec> latticeParams() {
  return {vec3Param("frequency", {4, 4, 4}, 0.0, 1e12,
                    "cells per world unit; one number or [fx, fy, fz]"),
          vec3Param("shift", {0, 0, 0}, -1e15, 1e15, "translation in noise space (cells)"),
          intParam("seed", 0, 0, 4294967295, "added to the recipe seed")};
}

/// The parameters of one Worley layer, shared by both kinds.
std::vector<ParamSpec> cellParams() {
  std::vector<ParamSpec> p = latticeParams();
  p.push_back(floatParam("jitter", 1.0, 0.0, 1.0,
                         "how far feature points stray from cell centres: 0 regular grid, 1 anywhere in the cell"));
  p.push_back(choiceParam("metric", "euclidean", {"euclidean", "manhattan", "chebyshev", "minkowski"},
                          "distance: round, diamond, box cells, or minkowski with exponent minkowski_p"));
  p.push_back(floatParam("minkowski_p", 3.0, noise::kMinMinkowskiP, noise::kMaxMinkowskiP,
                         "exponent of the minkowski metric (1 manhattan, 2 euclidean, large chebyshev); "
                         "scalar path, several times slower"));
  p.push_back(choiceParam("distance", "plain", {"plain", "squared"},
                          "plain distances, or squared (softer near features, sharper ridges)"));
  p.push_back(choiceParam("output", "f1",
                          {"f1", "f2", "f3", "f4", "f2_minus_f1", "combination", "cell_id", "cell_value"},
                          "k-th nearest distance, F2 - F1 (cell borders), bias + c1 F1 + .. + c4 F4, "
                          "or a random per cell in [0, 1) / [-1, 1)"));
  p.push_back(floatParam("c1", 1.0, -1e6, 1e6, "output = combination: weight of F1 (1 - F1: c1 = -1, bias = 1)"));
  p.push_back(floatParam("c2", 0.0, -1e6, 1e6, "output = combination: weight of F2"));
  p.push_back(floatParam("c3", 0.0, -1e6, 1e6, "output = combination: weight of F3"));
  p.push_back(floatParam("c4", 0.0, -1e6, 1e6, "output = combination: weight of F4"));
  p.push_back(floatParam("bias", 0.0, -1e6, 1e6, "output = combination: added constant"));
  return p;
}

LatticeSettings readLattice(const ParamValues& v, const BuildContext& ctx) {
  LatticeSettings s;
  s.frequency = v.vec3("frequency");
  s.offset = v.vec3("shift");
  s.seed = ctx.recipeSeed + static_cast<uint32_t>(v.integer("seed"));
  return s;
}

WorleyParams readCell(const ParamValues& v) {
  WorleyParams w;
  noise::parseWorleyMetric(v.string("metric"), &w.metric);
  w.minkowskiP = v.number("minkowski_p");
  w.jitter = v.number("jitter");
  w.squared = v.string("distance") == "squared";
  noise::parseWorleyOutput(v.string("output"), &w.output);
  w.weights[0] = v.number("c1");
  w.weights[1] = v.number("c2");
  w.weights[2] = v.number("c3");
  w.weights[3] = v.number("c4");
  w.bias = v.number("bias");
  return w;
}

}  // namespace

void registerCellularKinds(std::vector<NodeKind>& kinds) {
  {
    NodeKind k;
    k.name = "worley";
    k.doc = "Worley (cellular) noise: distances to the nearest jittered feature points, one per cell; "
            "exact for every jitter and metric, periodic on request.";
    k.range = kWorleyRange;
    k.params = cellParams();
    k.params.push_back(boolParam("step", false, "replace the output by a step: 0 below step_at, 1 above"));
    k.params.push_back(floatParam("step_at", 0.1, -1e6, 1e6, "where the step rises (e.g. F2 - F1 = 0.05: cell borders)"));
    k.params.push_back(floatParam("step_width", 0.0, 0.0, 1e6,
                                  "0: hard step; > 0: smoothstep over step_at -+ step_width/2 (anti-aliased)"));
    for (const char* axis : {"x", "y", "z"})
      k.params.push_back(intParam(std::string("period_") + axis, 0, 0, 2147483647,
                                  std::string("tile along ") + axis +
                                      " every this many cells (tile size period / frequency); 0: no tiling"));
    k.factory = [](const ParamValues& v, const BuildContext& ctx) {
      WorleyParams w = readCell(v);
      w.step = v.boolean("step");
      w.stepAt = v.number("step_at");
      w.stepWidth = v.number("step_width");
      w.period[0] = v.integer("period_x");
      w.period[1] = v.integer("period_y");
      w.period[2] = v.integer("period_z");
      return std::make_unique<WorleyNode>(readLattice(v, ctx), w);
    };
    kinds.push_back(std::move(k));
  }
  {
    NodeKind k;
    k.name = "worley_fractal";
    k.doc = "fBm of Worley noise: sum of gain^i * worley(p * frequency * lacunarity^i), each octave "
            "shifted and reseeded.";
    k.range = "the worley output range times sum(gain^i) (times 1 with normalize); e.g. euclidean f1, "
              "jitter 1: [0, 1.7321 * sum(gain^i)]";
    k.params = cellParams();
    k.params.push_back(intParam("octaves", 3, 1, static_cast<int64_t>(kMaxOctaves), "number of octaves"));
    k.params.push_back(floatParam("lacunarity", 2.0, 1.0, 16.0,
                                  "frequency ratio between octaves (octaves are shifted, so 2 is safe)"));
    k.params.push_back(floatParam("gain", 0.5, 0.0, 1.0, "amplitude ratio between octaves"));
    k.params.push_back(boolParam("normalize", false, "divide by sum(gain^i), keeping the single-layer range"));
    k.factory = [](const ParamValues& v, const BuildContext& ctx) {
      return std::make_unique<WorleyFractalNode>(readLattice(v, ctx), readCell(v),
                                                 static_cast<int>(v.integer("octaves")),
                                                 v.number("lacunarity"), v.number("gain"),
                                                 v.boolean("normalize"));
    };
    kinds.push_back(std::move(k));
  }
}

}  // namespace vdbake::field
