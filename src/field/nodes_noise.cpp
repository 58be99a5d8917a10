// Noise-based kinds: value noise, Perlin, fBm, turbulence, marble, wood. Each calls the batch
// kernels in noise/noise.h once per octave per block.

#include <cmath>

#include "field/param_builders.h"
#include "field/registry.h"
#include "noise/noise.h"

namespace vdbake::field {
namespace {

using noise::Basis;

/// How a single noise value is presented: raw, remapped to [0, 1], or folded by abs().
enum class NoiseMode { kSigned, kUnsigned, kAbs };

NoiseMode parseMode(const std::string& s) {
  return s == "unsigned" ? NoiseMode::kUnsigned : s == "abs" ? NoiseMode::kAbs : NoiseMode::kSigned;
}

/// Octave i is shifted by i times this (lattice units of that octave). With lacunarity exactly
/// 2 every octave's lattice would otherwise coincide, and Perlin fBm would be exactly 0 at every
/// integer point; irrational-ratio shifts decorrelate them.
constexpr double kOctaveShift[3] = {17.6651254, 23.4012836, 19.1577731};
/// Per-octave seed step (golden-ratio increment) so octaves also draw different lattice values.
constexpr uint32_t kOctaveSeedStep = 0x9e3779b9u;

struct FractalParams {
  Basis basis = Basis::kPerlin;
  Vec3 frequency{4, 4, 4};
  Vec3 offset{0, 0, 0};
  int octaves = 4;
  double lacunarity = 2.0;
  double gain = 0.5;
  uint32_t seed = 0;
};

/// out = sum_i gain^i * basis(p * frequency * lacunarity^i + shift_i), with |basis| if `absolute`.
void fractalSum(const FractalParams& f, const BlockPositions& p, bool absolute, double* out) {
  alignas(64) float octave[kBlockSize];
  for (size_t i = 0; i < kBlockSize; ++i) out[i] = 0.0;
  double scale = 1.0, weight = 1.0;
  for (int o = 0; o < f.octaves; ++o) {
    noise::NoiseTransform xf;
    for (int a = 0; a < 3; ++a) {
      xf.scale[a] = f.frequency[a] * scale;
      xf.offset[a] = f.offset[a] * scale + kOctaveShift[a] * o;
    }
    xf.seed = f.seed + kOctaveSeedStep * static_cast<uint32_t>(o);
    noise::evaluate(f.basis, p.x, p.y, p.z, kBlockSize, xf, octave);
    if (absolute) {
      for (size_t i = 0; i < kBlockSize; ++i) out[i] += weight * std::fabs(octave[i]);
    } else {
      for (size_t i = 0; i < kBlockSize; ++i) out[i] += weight * octave[i];
    }
    scale *= f.lacunarity;
    weight *= f.gain;
  }
}

/// Sum of gain^i over the octaves: the factor on the basis bound.
double weightSum(const FractalParams& f) {
  double sum = 0.0, w = 1.0;
  for (int o = 0; o < f.octaves; ++o, w *= f.gain) sum += w;
  return sum;
}

class NoiseNode final : public FieldNode {
 public:
  NoiseNode(FractalParams f, NoiseMode mode) : mParams(f), mMode(mode) { mParams.octaves = 1; }
  void evaluate(const BlockContext& ctx, double* out) const override {
    fractalSum(mParams, ctx.positions(), mMode == NoiseMode::kAbs, out);
    if (mMode == NoiseMode::kUnsigned)
      for (size_t i = 0; i < kBlockSize; ++i) out[i] = 0.5 * (out[i] + 1.0);
  }

 private:
  FractalParams mParams;
  NoiseMode mMode;
};

class FractalNode final : public FieldNode {
 public:
  FractalNode(FractalParams f, bool turbulence, bool normalize)
      : mParams(f), mTurbulence(turbulence), mScale(normalize ? 1.0 / weightSum(f) : 1.0) {}
  void evaluate(const BlockContext& ctx, double* out) const override {
    fractalSum(mParams, ctx.positions(), mTurbulence, out);
    if (mScale != 1.0)
      for (size_t i = 0; i < kBlockSize; ++i) out[i] *= mScale;
  }

 private:
  FractalParams mParams;
  bool mTurbulence;
  double mScale;
};

/// Marble: (1 + sin(k1 * x + turbulence(k2 * p) / w)) / 2.
class MarbleNode final : public FieldNode {
 public:
  MarbleNode(FractalParams f, int axis, double k1, double w)
      : mParams(f), mAxis(axis), mK1(k1), mInvW(1.0 / w) {}
  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    fractalSum(mParams, p, true, out);
    const double* c = mAxis == 0 ? p.x : mAxis == 1 ? p.y : p.z;
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = 0.5 * (1.0 + std::sin(mK1 * c[i] + out[i] * mInvW));
  }

 private:
  FractalParams mParams;
  int mAxis;
  double mK1, mInvW;
};

/// Wood: (1 + sin(k * sqrt(u^2 + v^2) + amplitude * fBm(p))) / 2, rings around `axis` through
/// `center` (u, v the two other axes).
class WoodNode final : public FieldNode {
 public:
  WoodNode(FractalParams f, int axis, Vec3 center, double ringFrequency, double amplitude)
      : mParams(f), mAxis(axis), mCenter(center), mRing(ringFrequency), mAmplitude(amplitude) {}
  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    fractalSum(mParams, p, false, out);
    const double* axes[3] = {p.x, p.y, p.z};
    const int a = (mAxis + 1) % 3, b = (mAxis + 2) % 3;
    for (size_t i = 0; i < kBlockSize; ++i) {
      const double u = axes[a][i] - mCenter[a], v = axes[b][i] - mCenter[b];
      out[i] = 0.5 * (1.0 + std::sin(mRing * std::sqrt(u * u + v * v) + mAmplitude * out[i]));
    }
  }

 private:
  FractalParams mParams;
  int mAxis;
  Vec3 mCenter;
  double mRing, mAmplitude;
};

// ---- registration ---------------------------------------------------------------------------

std::vector<std::string> basisChoices() {
  return {"perlin", "value_cell", "value_linear", "value_cubic"};
}

/// Parameters every noise kind shares.
std::vector<ParamSpec> latticeParams(double defaultFrequency) {
  return {vec3Param("frequency", {defaultFrequency, defaultFrequency, defaultFrequency}, 0.0, 1e12,
                    "lattice cells per world unit; one number or [fx, fy, fz]"),
          vec3Param("offset", {0, 0, 0}, -1e15, 1e15, "shift in noise space (lattice units)"),
          intParam("seed", 0, 0, 4294967295, "added to the recipe seed")};
}

/// Parameters of the fractal sum (fbm, turbulence, marble, wood).
std::vector<ParamSpec> fractalParams(double defaultFrequency, int defaultOctaves) {
  std::vector<ParamSpec> p = latticeParams(defaultFrequency);
  p.insert(p.begin(), choiceParam("basis", "perlin", basisChoices(), "noise summed per octave"));
  p.push_back(intParam("octaves", defaultOctaves, 1, 30, "number of octaves"));
  p.push_back(floatParam("lacunarity", 2.0, 1.0, 16.0,
                         "frequency ratio between octaves (octaves are shifted, so 2 is safe)"));
  p.push_back(floatParam("gain", 0.5, 0.0, 1.0, "amplitude ratio between octaves"));
  return p;
}

FractalParams readFractal(const ParamValues& v, const BuildContext& ctx, bool withOctaves) {
  FractalParams f;
  if (withOctaves) {
    noise::parseBasis(v.string("basis"), &f.basis);
    f.octaves = static_cast<int>(v.integer("octaves"));
    f.lacunarity = v.number("lacunarity");
    f.gain = v.number("gain");
  }
  f.frequency = v.vec3("frequency");
  f.offset = v.vec3("offset");
  f.seed = ctx.recipeSeed + static_cast<uint32_t>(v.integer("seed"));
  return f;
}

ParamSpec modeParam() {
  return choiceParam("mode", "signed", {"signed", "unsigned", "abs"},
                     "signed: raw noise; unsigned: (noise + 1) / 2; abs: |noise|");
}

NodeKind noiseKind(std::string name, Basis basis, std::string doc, std::string range) {
  NodeKind k;
  k.name = std::move(name);
  k.doc = std::move(doc);
  k.range = std::move(range);
  k.params = latticeParams(4.0);
  k.params.push_back(modeParam());
  k.factory = [basis](const ParamValues& v, const BuildContext& ctx) {
    FractalParams f = readFractal(v, ctx, false);
    f.basis = basis;
    return std::make_unique<NoiseNode>(f, parseMode(v.string("mode")));
  };
  return k;
}

}  // namespace

void registerNoiseKinds(std::vector<NodeKind>& kinds) {
  {
    NodeKind k;
    k.name = "value_noise";
    k.doc = "Value noise: hashed lattice values, nearest (cell), trilinear or tricubic.";
    k.range = "signed: [-1, 1] (cell, linear), [-1.953125, 1.953125] (cubic overshoot)";
    k.params = latticeParams(4.0);
    k.params.insert(k.params.begin(), choiceParam("interpolation", "linear",
                                                  {"cell", "linear", "cubic"},
                                                  "cell: nearest lattice value; linear; cubic"));
    k.params.push_back(modeParam());
    k.factory = [](const ParamValues& v, const BuildContext& ctx) {
      FractalParams f = readFractal(v, ctx, false);
      const std::string& interp = v.string("interpolation");
      f.basis = interp == "cell"    ? Basis::kValueCell
                : interp == "cubic" ? Basis::kValueCubic
                                    : Basis::kValueLinear;
      return std::make_unique<NoiseNode>(f, parseMode(v.string("mode")));
    };
    kinds.push_back(std::move(k));
  }
  kinds.push_back(noiseKind("perlin", Basis::kPerlin,
                            "Perlin gradient noise (12 edge gradients, quintic fade).",
                            "signed: [-1.0364, 1.0364]"));
  for (bool turbulence : {false, true}) {
    NodeKind k;
    k.name = turbulence ? "turbulence" : "fbm";
    k.doc = turbulence ? "Turbulence: sum of gain^i * |basis(p * frequency * lacunarity^i)|."
                       : "fBm: sum of gain^i * basis(p * frequency * lacunarity^i).";
    k.range = turbulence ? "[0, B * sum(gain^i)], B the basis bound (perlin 1.0364)"
                         : "[-B * sum(gain^i), B * sum(gain^i)], B the basis bound";
    k.params = fractalParams(4.0, 4);
    k.params.push_back(boolParam("normalize", false, "divide by sum(gain^i), keeping the basis range"));
    k.factory = [turbulence](const ParamValues& v, const BuildContext& ctx) {
      return std::make_unique<FractalNode>(readFractal(v, ctx, true), turbulence,
                                           v.boolean("normalize"));
    };
    kinds.push_back(std::move(k));
  }
  {
    NodeKind k;
    k.name = "marble";
    k.doc = "Marble: (1 + sin(k1 * x + turbulence(k2 * p) / w)) / 2 (k2 is `frequency`).";
    k.range = "[0, 1]";
    k.params = fractalParams(4.0, 6);
    k.params.push_back(choiceParam("axis", "x", {"x", "y", "z"}, "axis the veins run across"));
    k.params.push_back(floatParam("k1", 8.0, -1e12, 1e12, "stripe frequency (radians per world unit)"));
    k.params.push_back(floatParam("w", 0.2, 1e-9, 1e12, "turbulence divisor: smaller, wilder veins"));
    k.factory = [](const ParamValues& v, const BuildContext& ctx) {
      return std::make_unique<MarbleNode>(readFractal(v, ctx, true), axisIndex(v.string("axis")),
                                          v.number("k1"), v.number("w"));
    };
    kinds.push_back(std::move(k));
  }
  {
    NodeKind k;
    k.name = "wood";
    k.doc = "Wood: (1 + sin(ring_frequency * sqrt(u^2 + v^2) + amplitude * fBm(p))) / 2, rings around an axis.";
    k.range = "[0, 1]";
    k.params = fractalParams(2.0, 4);
    k.params.push_back(choiceParam("axis", "z", {"x", "y", "z"}, "axis of the trunk"));
    k.params.push_back(vec3Param("center", {0, 0, 0}, -1e15, 1e15, "a point on the trunk axis"));
    k.params.push_back(floatParam("ring_frequency", 60.0, -1e12, 1e12, "radians per world unit of radius"));
    k.params.push_back(floatParam("amplitude", 1.0, -1e12, 1e12, "weight of the fBm distortion (radians)"));
    k.factory = [](const ParamValues& v, const BuildContext& ctx) {
      return std::make_unique<WoodNode>(readFractal(v, ctx, true), axisIndex(v.string("axis")),
                                        v.vec3("center"), v.number("ring_frequency"),
                                        v.number("amplitude"));
    };
    kinds.push_back(std::move(k));
  }
}

}  // namespace vdbake::field
