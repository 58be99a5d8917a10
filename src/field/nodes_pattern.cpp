// Regular patterns: constant, stripes, checkerboards. Pure arithmetic on double positions, one
// loop over the block each (the compiler vectorises them).

#include <cmath>

#include "field/kernel_costs.h"
#include "field/param_builders.h"
#include "field/registry.h"
#include "noise/sine.h"

namespace vdbake::field {
namespace {

constexpr double kPi = 3.14159265358979323846;

const double* axisCoords(const BlockPositions& p, int axis) {
  return axis == 0 ? p.x : axis == 1 ? p.y : p.z;
}

class ConstantNode final : public FieldNode {
 public:
  explicit ConstantNode(double value) : mValue(value) {}
  void evaluate(const BlockContext&, double* out) const override {
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = mValue;
  }
  Interval bounds(const BoundsContext&) const override { return Interval::point(mValue); }

 private:
  double mValue;
};

/// The lecture's stripe: hard `sin(pi x / w) > 0 ? 1 : 0`, or smooth `(1 + sin(pi x / w)) / 2`.
/// Colors come from the grid's ramp (0 -> c1, 1 -> c0 in the lecture's naming).
class StripesNode final : public FieldNode {
 public:
  StripesNode(int axis, double width, double phase, bool smooth)
      : mAxis(axis), mScale(kPi / width), mPhase(phase), mSmooth(smooth) {}
  void evaluate(const BlockContext& ctx, double* out) const override {
    const double* c = axisCoords(ctx.positions(), mAxis);
    for (size_t i = 0; i < kBlockSize; ++i) out[i] = c[i] * mScale + mPhase;
    noise::sinInPlace(out, kBlockSize);
    if (mSmooth) {
      for (size_t i = 0; i < kBlockSize; ++i) out[i] = 0.5 + 0.5 * out[i];
    } else {
      for (size_t i = 0; i < kBlockSize; ++i) out[i] = out[i] > 0.0 ? 1.0 : 0.0;
    }
  }
  Interval bounds(const BoundsContext& box) const override {
    const double a = box.lo[mAxis] * mScale + mPhase, b = box.hi[mAxis] * mScale + mPhase;
    const Interval s = sinInterval({std::min(a, b), std::max(a, b)});
    if (mSmooth) return {0.5 + 0.5 * s.lo, 0.5 + 0.5 * s.hi};
    return {s.lo > 0 ? 1.0 : 0.0, s.hi > 0 ? 1.0 : 0.0};
  }

 private:
  int mAxis;
  double mScale, mPhase;
  bool mSmooth;
};

/// 0 or 1: the parity of floor(v). floor(v) - 2 floor(v / 2) is exact for every integer a double
/// holds (and several times cheaper than fmod), so far cells get the right color too.
inline double parity(double v) {
  const double f = std::floor(v);
  return f - 2.0 * std::floor(f * 0.5);
}

/// 1 where floor(x/s) + floor(y/s) [+ floor(z/s)] is even, else 0.
class CheckerNode final : public FieldNode {
 public:
  CheckerNode(int dims, double size) : mDims(dims), mInvSize(1.0 / size) {}
  double cost(double) const override { return kernel_cost::kCheckerAxis * mDims; }  // two floors an axis
  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    for (size_t i = 0; i < kBlockSize; ++i) {
      // Each floor is reduced to its parity first, so the sum stays a small exact integer.
      double sum = parity(p.x[i] * mInvSize) + parity(p.y[i] * mInvSize);
      if (mDims == 3) sum += parity(p.z[i] * mInvSize);
      out[i] = sum == 0.0 || sum == 2.0 ? 1.0 : 0.0;
    }
  }
  Interval bounds(const BoundsContext& box) const override {
    // Constant when the box lies inside one cell on every axis the board uses.
    for (int a = 0; a < mDims; ++a)
      if (std::floor(box.lo[a] * mInvSize) != std::floor(box.hi[a] * mInvSize)) return {0, 1};
    double sum = 0;
    for (int a = 0; a < mDims; ++a) sum += parity(box.lo[a] * mInvSize);
    return Interval::point(sum == 0.0 || sum == 2.0 ? 1.0 : 0.0);
  }

 private:
  int mDims;
  double mInvSize;
};

}  // namespace

void registerPatternKinds(std::vector<NodeKind>& kinds) {
  {
    NodeKind k;
    k.name = "constant";
    k.doc = "The same value everywhere.";
    k.range = "[value, value]";
    k.params = {floatParam("value", 0.0, -1e30, 1e30, "the value")};
    k.factory = [](const ParamValues& v, const BuildContext&) {
      return std::make_unique<ConstantNode>(v.number("value"));
    };
    kinds.push_back(std::move(k));
  }
  {
    NodeKind k;
    k.name = "stripes";
    k.doc = "Stripes along an axis: sin(pi*x/width) > 0 (hard) or (1 + sin(pi*x/width))/2 (smooth).";
    k.range = "[0, 1]";
    k.params = {choiceParam("axis", "x", {"x", "y", "z"}, "axis the stripes vary along"),
                floatParam("width", 0.1, 1e-9, 1e30, "width of one stripe in world units"),
                floatParam("phase", 0.0, -1e30, 1e30, "phase shift in radians"),
                boolParam("smooth", false, "smooth sinusoidal stripes instead of hard ones")};
    k.factory = [](const ParamValues& v, const BuildContext&) {
      return std::make_unique<StripesNode>(axisIndex(v.string("axis")), v.number("width"),
                                           v.number("phase"), v.boolean("smooth"));
    };
    kinds.push_back(std::move(k));
  }
  {
    NodeKind k;
    k.name = "checker";
    k.doc = "Checkerboard: 1 where the sum of floor(coord/size) over 2 or 3 axes is even, else 0.";
    k.range = "[0, 1]";
    k.params = {intParam("dims", 3, 2, 3, "2: columns along z (x, y only); 3: a 3D checkerboard"),
                floatParam("size", 0.25, 1e-9, 1e30, "edge of one cell in world units")};
    k.factory = [](const ParamValues& v, const BuildContext&) {
      return std::make_unique<CheckerNode>(static_cast<int>(v.integer("dims")), v.number("size"));
    };
    kinds.push_back(std::move(k));
  }
}

}  // namespace vdbake::field
