// Vector noise, one component per field: the analytic gradient of fBm, and curl noise (a
// divergence-free velocity, the curl of three decorrelated fBm potentials). A `velocity` or
// `gradient` grid takes the three component fields.

#include <cmath>

#include "field/kernel_costs.h"
#include "field/fractal.h"
#include "field/param_groups.h"
#include "field/octave_schedule.h"
#include "field/param_builders.h"
#include "field/registry.h"

namespace vdbake::field {
namespace {

/// Largest |d fBm / d axis| in world units: sum over the octaves evaluateFbmGradient sums of
/// weight x Lipschitz x the octave's frequency along the axis.
double gradientBound(const FractalSpec& s, int axis) {
  const double lipschitz = usesEvolve(s) ? noise::basisLipschitz(evolvingBasis(s.basis)) : noise::basisLipschitz(s.basis);
  const OctaveSchedule octaves(s);
  double sum = 0;
  for (int o = 0; o < octaves.count(); ++o)
    sum += octaves.fbmWeight(o) * lipschitz * std::fabs(octaves.transform(o, 0).scale[axis]);
  return sum;
}

/// Seed step between the three potentials of curl noise, so they are independent.
constexpr uint32_t kPotentialSeedStep = 0x3c6ef372u;

/// An fBm with its analytic gradient against the value alone, in the cost model.
constexpr double kGradientCost = kernel_cost::kGradient;  // field/kernel_costs.h

/// d fBm / d axis in world units, from the kernels' analytic gradients.
class GradientNode final : public FieldNode {
 public:
  GradientNode(FractalSpec spec, int axis, double amplitude) : mSpec(spec), mAxis(axis), mAmplitude(amplitude) {}
  void evaluate(const BlockContext& ctx, double* out) const override {
    alignas(64) double value[kBlockSize], d[3][kBlockSize];
    double* const grads[3] = {d[0], d[1], d[2]};
    evaluateFbmGradient(mSpec, ctx.positions(), ctx.settings(), value, grads);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = mAmplitude * d[mAxis][i];
  }
  double cost(double spacing) const override { return kGradientCost * fractalSampleCost(FractalKind::kFbm, mSpec, spacing); }
  Interval bounds(const BoundsContext&) const override {
    const double b = std::fabs(mAmplitude) * gradientBound(mSpec, mAxis);
    return {-b, b};
  }

 private:
  FractalSpec mSpec;
  int mAxis;
  double mAmplitude;
};

/// Component `axis` of curl(psi_0, psi_1, psi_2): e.g. x = d psi_2/dy - d psi_1/dz. Mixed
/// partial derivatives commute, so the divergence of the three components is exactly zero.
class CurlNode final : public FieldNode {
 public:
  CurlNode(FractalSpec spec, int axis, double amplitude) : mAmplitude(amplitude) {
    // The component needs the potentials of the other two axes.
    const int a = (axis + 1) % 3, b = (axis + 2) % 3;
    mPlus = spec;  // d psi_b / d axis_a
    mPlus.seed = spec.seed + kPotentialSeedStep * static_cast<uint32_t>(b + 1);
    mMinus = spec;  // d psi_a / d axis_b
    mMinus.seed = spec.seed + kPotentialSeedStep * static_cast<uint32_t>(a + 1);
    mAxisA = a;
    mAxisB = b;
  }
  void evaluate(const BlockContext& ctx, double* out) const override {
    alignas(64) double value[kBlockSize], dp[3][kBlockSize], dm[3][kBlockSize];
    double* const gp[3] = {dp[0], dp[1], dp[2]};
    double* const gm[3] = {dm[0], dm[1], dm[2]};
    evaluateFbmGradient(mPlus, ctx.positions(), ctx.settings(), value, gp);
    evaluateFbmGradient(mMinus, ctx.positions(), ctx.settings(), value, gm);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = mAmplitude * (dp[mAxisA][i] - dm[mAxisB][i]);
  }
  double cost(double spacing) const override {  // two fBm gradients
    return kGradientCost * (fractalSampleCost(FractalKind::kFbm, mPlus, spacing) + fractalSampleCost(FractalKind::kFbm, mMinus, spacing));
  }
  Interval bounds(const BoundsContext&) const override {
    const double b = std::fabs(mAmplitude) * (gradientBound(mPlus, mAxisA) + gradientBound(mMinus, mAxisB));
    return {-b, b};
  }

 private:
  FractalSpec mPlus, mMinus;
  int mAxisA = 0, mAxisB = 0;  // the derivative axes of the two potentials
  double mAmplitude;
};

constexpr ParamKey<std::string> kComponent{"component"};
constexpr ParamKey<double> kAmplitude{"amplitude"};

/// The fBm sum with the bases that have an analytic gradient.
SpecGroups vectorGroups() {
  return {basisGroup({"perlin", "simplex", "value_linear", "value_cubic"}, "noise with an analytic gradient"),
          latticeGroup(2.0), octavesGroup(3, 0), fbmGainGroup()};
}

template <typename NodeT>
NodeKind vectorKind(const char* name, const char* doc, const char* range) {
  const SpecGroups groups = vectorGroups();
  NodeKind k;
  k.name = name;
  k.doc = doc;
  k.range = range;
  std::vector<ParamSpec> sum = groups.params();
  k.params = {sum.front(), choiceParam(kComponent, "x", {"x", "y", "z"}, "which component this field is")};
  k.params.insert(k.params.end(), sum.begin() + 1, sum.end());
  k.params.push_back(softRange(floatParam(kAmplitude, 1.0, -1e12, 1e12, "scale of the output"), 0, 2));
  k.factory = [groups](const ParamValues& v, const BuildContext& ctx) -> FieldNodePtr {
    return std::make_unique<NodeT>(readSpec(groups, v, ctx), axisIndex(v.get(kComponent)), v.get(kAmplitude));
  };
  return k;
}

}  // namespace

void registerVectorKinds(std::vector<NodeKind>& kinds) {
  kinds.push_back(vectorKind<GradientNode>(
      "noise_gradient", "One component of the analytic world-space gradient of fBm (not finite differences).",
      "|d| <= amplitude * sum_i w_i L f_i, L the basis Lipschitz constant, f_i the octave frequency"));
  kinds.push_back(vectorKind<CurlNode>(
      "curl_noise", "One component of curl noise: the curl of three independent fBm potentials, divergence-free.",
      "|c| <= 2 * amplitude * sum_i w_i L f_i (two gradient terms)"));
}

}  // namespace vdbake::field
