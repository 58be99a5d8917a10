// Noise-based kinds: value noise, Perlin, fBm, turbulence, the multifractals, marble and wood.
// The sums themselves live in fractal.cpp; this file declares the kinds and their parameters.

#include <cmath>
#include <cstdio>

#include "field/fractal.h"
#include "field/param_groups.h"
#include "field/param_builders.h"
#include "field/registry.h"
#include "noise/sine.h"

namespace vdbake::field {
namespace {

using noise::Basis;

constexpr ParamKey<std::string> kMode{"mode"}, kInterpolation{"interpolation"}, kAxis{"axis"};
constexpr ParamKey<bool> kNormalize{"normalize"};

/// One fractal kind (or a single octave) with a fixed spec, scaled and offset on the way out.
class FractalNode final : public FieldNode {
 public:
  FractalNode(FractalKind kind, FractalSpec spec, double scale = 1.0, double bias = 0.0)
      : mKind(kind), mSpec(spec), mScale(scale), mBias(bias) {}
  void evaluate(const BlockContext& ctx, double* out) const override {
    evaluateFractal(mKind, mSpec, ctx.positions(), ctx.settings(), out);
    if (mScale != 1.0 || mBias != 0.0)
      for (size_t i = 0; i < kBlockSize; ++i) out[i] = out[i] * mScale + mBias;
  }
  Interval bounds(const BoundsContext& box) const override {
    const FractalSpec spec = bandLimitedSpec(mKind, mSpec, box.bandLimitSpacing);
    const Interval r = mKind == FractalKind::kFbm ? fbmRangeInBox(spec, box.lo, box.hi, box.time, box.tight)
                                                  : fractalRange(mKind, spec);
    return r * mScale + mBias;
  }
  double cost(double spacing) const override { return fractalSampleCost(mKind, mSpec, spacing); }

 private:
  FractalKind mKind;
  FractalSpec mSpec;
  double mScale, mBias;
};

/// Marble: (1 + sin(k1 * x + turbulence(k2 * p) / w)) / 2.
/// Marble and wood: (1 + sin(phase(p) + scale * fBm(p))) / 2 about an axis. They share the fBm,
/// its cost, and the bound of the sine from the phase's interval and the fBm's range.
class FbmSineNode : public FieldNode {
 public:
  FbmSineNode(FractalSpec fbm, int axis) : mSpec(fbm), mAxis(axis) {}
  double cost(double spacing) const override { return fractalSampleCost(FractalKind::kFbm, mSpec, spacing); }

 protected:
  /// The values' interval where the phase lies in `phase` and fBm is scaled by `fbmScale`.
  Interval sineBounds(Interval phase, double fbmScale) const {
    const Interval s = sinInterval(phase + fractalRange(FractalKind::kFbm, mSpec) * fbmScale);
    return {0.5 * (1 + s.lo), 0.5 * (1 + s.hi)};
  }

  FractalSpec mSpec;
  int mAxis;
};

class MarbleNode final : public FbmSineNode {
 public:
  MarbleNode(FractalSpec turbulence, int axis, double k1, double w)
      : FbmSineNode(turbulence, axis), mK1(k1), mInvW(1.0 / w) {}
  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    evaluateFractal(FractalKind::kFbm, mSpec, p, ctx.settings(), out);
    const double* c = mAxis == 0 ? p.x : mAxis == 1 ? p.y : p.z;
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = mK1 * c[i] + out[i] * mInvW;
    noise::sinInPlace(out, kBlockSize);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = 0.5 * (1.0 + out[i]);
  }
  Interval bounds(const BoundsContext& box) const override {
    return sineBounds(Interval{box.lo[mAxis], box.hi[mAxis]} * mK1, mInvW);
  }

 private:
  double mK1, mInvW;
};

/// Wood: (1 + sin(k * sqrt(u^2 + v^2) + amplitude * fBm(p))) / 2, rings around `axis` through
/// `center` (u, v the two other axes).
class WoodNode final : public FbmSineNode {
 public:
  WoodNode(FractalSpec fbm, int axis, Vec3 center, double ringFrequency, double amplitude)
      : FbmSineNode(fbm, axis), mCenter(center), mRing(ringFrequency), mAmplitude(amplitude) {}
  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    evaluateFractal(FractalKind::kFbm, mSpec, p, ctx.settings(), out);
    const double* axes[3] = {p.x, p.y, p.z};
    const int a = (mAxis + 1) % 3, b = (mAxis + 2) % 3;
    for (size_t i = 0; i < kBlockSize; ++i) {
      const double u = axes[a][i] - mCenter[a], v = axes[b][i] - mCenter[b];
      out[i] = mRing * std::sqrt(u * u + v * v) + mAmplitude * out[i];
    }
    noise::sinInPlace(out, kBlockSize);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = 0.5 * (1.0 + out[i]);
  }
  Interval bounds(const BoundsContext& box) const override {
    // Distance from the trunk axis over the box: nearest and farthest point in the two other axes.
    const int a = (mAxis + 1) % 3, b = (mAxis + 2) % 3;
    double near2 = 0, far2 = 0;
    for (int k : {a, b}) {
      const double lo = box.lo[k] - mCenter[k], hi = box.hi[k] - mCenter[k];
      const double n = lo > 0 ? lo : hi < 0 ? -hi : 0.0;
      const double f = std::max(std::fabs(lo), std::fabs(hi));
      near2 += n * n;
      far2 += f * f;
    }
    return sineBounds(Interval{std::sqrt(near2), std::sqrt(far2)} * mRing, mAmplitude);
  }

 private:
  Vec3 mCenter;
  double mRing, mAmplitude;
};

// ---- parameters -------------------------------------------------------------------------------

std::string rangeText(Interval r) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.6g, %.6g]", r.lo, r.hi);
  return buf;
}

// ---- kinds ------------------------------------------------------------------------------------

NodeKind singleNoiseKind(std::string name, std::string doc, std::string range,
                         std::vector<ParamSpec> extra, std::function<Basis(const ParamValues&)> basis) {
  const SpecGroups groups = {latticeGroup(4.0)};
  NodeKind k;
  k.name = std::move(name);
  k.doc = std::move(doc);
  k.range = std::move(range);
  k.params = concatParams({std::move(extra), groups.params()});
  k.params.push_back(choiceParam(kMode, "signed", {"signed", "unsigned", "abs"},
                                 "signed: raw noise; unsigned: (noise + 1) / 2; abs: |noise|"));
  k.factory = [basis, groups](const ParamValues& v, const BuildContext& ctx) {
    FractalSpec single;
    single.basis = basis(v);
    single.octaves = 1;
    FractalSpec s = readSpec(groups, v, ctx, single);
    const std::string& mode = v.get(kMode);
    s.shape = mode == "abs" ? BasisShape::kAbs : BasisShape::kSigned;
    return std::make_unique<FractalNode>(FractalKind::kFbm, s, mode == "unsigned" ? 0.5 : 1.0,
                                         mode == "unsigned" ? 0.5 : 0.0);
  };
  return k;
}

NodeKind fbmKind(bool turbulence) {
  SpecGroups groups = {basisGroup()};
  if (!turbulence) groups.add(shapeGroup());  // turbulence is |n| by definition
  groups.add(latticeGroup(4.0)).add(octavesGroup(4, 0)).add(fbmGainGroup()).add(fbmHGroup());
  NodeKind k;
  k.name = turbulence ? "turbulence" : "fbm";
  k.doc = turbulence ? "Turbulence: sum of w_i |basis(p * frequency * lacunarity^i)|, w_i = gain^i (or lacunarity^(-H i))."
                     : "fBm: sum of w_i basis(p * frequency * lacunarity^i), w_i = gain^i (or lacunarity^(-H i)).";
  k.range = turbulence ? "[0, B sum(w_i)], B the basis bound (perlin 1.0364); normalize: [0, B]"
                       : "[-B sum(w_i), B sum(w_i)], B the basis bound; normalize: [-B, B]";
  k.params = groups.params();
  k.params.push_back(boolParam(kNormalize, false, "divide by sum(w_i), keeping the basis range"));
  k.factory = [turbulence, groups](const ParamValues& v, const BuildContext& ctx) {
    FractalSpec s = readSpec(groups, v, ctx);
    if (turbulence) s.shape = BasisShape::kAbs;
    double scale = 1.0;
    if (v.get(kNormalize)) {
      FractalSpec unit = s;
      unit.shape = BasisShape::kAbs;
      const Interval r = fractalRange(FractalKind::kFbm, unit);
      const double sum = r.hi / shapedBasisRange(unit).hi;
      scale = sum > 0 ? 1.0 / sum : 1.0;
    }
    return std::make_unique<FractalNode>(FractalKind::kFbm, s, scale);
  };
  return k;
}

/// One of Musgrave's multifractal kinds: its defaults, named where the kind is registered.
struct Multifractal {
  Multifractal(const char* name, FractalKind kind, const char* doc) : name(name), kind(kind), doc(doc) {}
  Multifractal& withH(double h) { return H = h, *this; }
  Multifractal& withOffset(double o) { return offset = o, *this; }
  /// Hybrid and ridged weight each octave by the previous ones through a gain.
  Multifractal& withGain(double g) { return gain = g, hasGain = true, *this; }
  /// Ridged folds its octaves itself: no basis_mode.
  Multifractal& withoutShape() { return hasShape = false, *this; }

  const char* name;
  FractalKind kind;
  const char* doc;
  double H = 1.0, offset = 1.0, gain = 1.0;
  bool hasGain = false, hasShape = true;
};

NodeKind multifractalKind(const Multifractal& m) {
  SpecGroups groups = {basisGroup()};
  if (m.hasShape) groups.add(shapeGroup());
  groups.add(latticeGroup(4.0)).add(octavesGroup(6, 1)).add(musgraveGroup(m.H, m.offset));
  if (m.hasGain) groups.add(musgraveGainGroup(m.gain));
  NodeKind k;
  k.name = m.name;
  k.doc = m.doc;
  // The default-parameter range, as interval arithmetic gives it; `vdbake list` shows it.
  FractalSpec def;
  def.H = m.H;
  def.offset = m.offset;
  def.gain = m.gain;
  def.octaves = 6;
  k.range = "grows with octaves (unbounded in principle); e.g. perlin, 6 octaves, defaults: " +
            rangeText(fractalRange(m.kind, def)) + "; clamp with expr if needed";
  k.params = groups.params();
  k.factory = [kind = m.kind, groups](const ParamValues& v, const BuildContext& ctx) {
    return std::make_unique<FractalNode>(kind, readSpec(groups, v, ctx));
  };
  return k;
}

}  // namespace

void registerNoiseKinds(std::vector<NodeKind>& kinds) {
  kinds.push_back(singleNoiseKind(
      "value_noise", "Value noise: hashed lattice values, nearest (cell), trilinear or tricubic.",
      "signed: [-1, 1] (cell, linear), [-1.953125, 1.953125] (cubic overshoot)",
      {choiceParam(kInterpolation, "linear", {"cell", "linear", "cubic"}, "cell: nearest lattice value; linear; cubic")},
      [](const ParamValues& v) {
        const std::string& i = v.get(kInterpolation);
        return i == "cell" ? Basis::kValueCell : i == "cubic" ? Basis::kValueCubic : Basis::kValueLinear;
      }));
  kinds.push_back(singleNoiseKind("perlin", "Perlin gradient noise (12 edge gradients, quintic fade).",
                                  "signed: [-1.0364, 1.0364]", {},
                                  [](const ParamValues&) { return Basis::kPerlin; }));
  kinds.push_back(singleNoiseKind("simplex", "Simplex noise (4 corners, (0.5 - d^2)^4 falloff), cheaper and less axis-aligned than Perlin.",
                                  "signed: [-0.999, 0.999]", {},
                                  [](const ParamValues&) { return Basis::kSimplex; }));
  kinds.push_back(fbmKind(false));
  kinds.push_back(fbmKind(true));
  kinds.push_back(multifractalKind(Multifractal(
      "multifractal", FractalKind::kMultifractal,
      "Musgrave's multiplicative multifractal: product of (offset + w_i basis_i).")));
  kinds.push_back(multifractalKind(
      Multifractal("hetero_terrain", FractalKind::kHeteroTerrain,
                   "Heterogeneous terrain: each octave scaled by the value so far (smooth lows, rough highs).")
          .withOffset(0.5)));
  kinds.push_back(multifractalKind(
      Multifractal("hybrid_multifractal", FractalKind::kHybrid,
                   "Hybrid multifractal: additive octaves weighted by the previous ones (alpine hills; with basis_mode ridge: ridges).")
          .withH(0.25)
          .withOffset(0.7)
          .withGain(1.0)));
  kinds.push_back(multifractalKind(
      Multifractal("ridged_multifractal", FractalKind::kRidged,
                   "Ridged multifractal: octaves of (offset - |n|)^2 weighted by the previous octave.")
          .withGain(2.0)
          .withoutShape()));
  {
    NodeKind k;
    k.name = "marble";
    k.doc = "Marble: (1 + sin(k1 * x + turbulence(k2 * p) / w)) / 2 (k2 is `frequency`).";
    k.range = "[0, 1]";
    const SpecGroups groups = sumGroups(4.0, 6);
    static constexpr ParamKey<double> kK1{"k1"}, kW{"w"};
    k.params = groups.params();
    k.params.push_back(choiceParam(kAxis, "x", {"x", "y", "z"}, "axis the veins run across"));
    k.params.push_back(softRange(floatParam(kK1, 8.0, -1e12, 1e12, "stripe frequency (radians per world unit)"), 0, 32));
    k.params.push_back(softRange(floatParam(kW, 0.2, 1e-9, 1e12, "turbulence divisor: smaller, wilder veins"), 0.02, 2));
    k.factory = [groups](const ParamValues& v, const BuildContext& ctx) {
      FractalSpec s = readSpec(groups, v, ctx);
      s.shape = BasisShape::kAbs;
      return std::make_unique<MarbleNode>(s, axisIndex(v.get(kAxis)), v.get(kK1), v.get(kW));
    };
    kinds.push_back(std::move(k));
  }
  {
    NodeKind k;
    k.name = "wood";
    k.doc = "Wood: (1 + sin(ring_frequency * sqrt(u^2 + v^2) + amplitude * fBm(p))) / 2, rings around an axis.";
    k.range = "[0, 1]";
    const SpecGroups groups = sumGroups(2.0, 4);
    static constexpr ParamKey<Vec3> kCenter{"center"};
    static constexpr ParamKey<double> kRingFrequency{"ring_frequency"}, kAmplitude{"amplitude"};
    k.params = groups.params();
    k.params.push_back(choiceParam(kAxis, "z", {"x", "y", "z"}, "axis of the trunk"));
    k.params.push_back(softRange(vec3Param(kCenter, {0, 0, 0}, -1e15, 1e15, "a point on the trunk axis"), -1, 1));
    k.params.push_back(softRange(floatParam(kRingFrequency, 60.0, -1e12, 1e12, "radians per world unit of radius"), 0, 200));
    k.params.push_back(softRange(floatParam(kAmplitude, 1.0, -1e12, 1e12, "weight of the fBm distortion (radians)"), 0, 10));
    k.factory = [groups](const ParamValues& v, const BuildContext& ctx) {
      return std::make_unique<WoodNode>(readSpec(groups, v, ctx), axisIndex(v.get(kAxis)), v.get(kCenter),
                                        v.get(kRingFrequency), v.get(kAmplitude));
    };
    kinds.push_back(std::move(k));
  }
}

}  // namespace vdbake::field
