// Animated flame density, the "noise + distortion + gradient, multiplied and colored" shader
// construction in 3D: fBm scrolled upward over time, its domain distorted by a second fBm,
// added to a vertical gradient that tapers with height, sharpened, with an optional rim.

#include <cmath>

#include "field/fractal.h"
#include "field/kernel_costs.h"
#include "field/param_builders.h"
#include "field/registry.h"

namespace vdbake::field {
namespace {

/// Seed steps so the flame noise and the two distortion noises are independent.
constexpr uint32_t kDistortSeedX = 0x1b873593u;
constexpr uint32_t kDistortSeedY = 0xcc9e2d51u;
/// The tutorial's `saturate((Result + Edge) * 10)`: how steeply the rim mask rises.
constexpr double kRimSteepness = 10.0;
/// How much the flame narrows from base to tip: radius(h) = radius * (1 - kTaper h).
constexpr double kTaper = 0.7;

struct FlameParams {
  Vec3 base;
  double radius, height, speed, distortion, noiseAmount, sharpness, rim, rimStrength;
};

class FlameNode final : public FieldNode {
 public:
  FlameNode(FlameParams f, FractalSpec noise, FractalSpec distort) : mF(f), mNoise(noise) {
    // Everything scrolls upward with the flame: positions move down through the noise.
    mNoise.velocity = {0, 0, f.speed};
    mDistortX = distort;
    mDistortX.velocity = {0, 0, f.speed};
    mDistortX.seed = distort.seed + kDistortSeedX;
    mDistortY = mDistortX;
    mDistortY.seed = distort.seed + kDistortSeedY;
  }

  double cost(double spacing) const override {  // three fBm (two distortions, the noise) and the shape
    return 2 * fractalSampleCost(FractalKind::kFbm, mDistortX, spacing) + fractalSampleCost(FractalKind::kFbm, mNoise, spacing) +
           kernel_cost::kFlameShape;
  }

  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    alignas(64) double dx[kBlockSize], dy[kBlockSize];
    const EvalSettings& settings = ctx.settings();
    evaluateFractal(FractalKind::kFbm, mDistortX, p, settings, dx);
    evaluateFractal(FractalKind::kFbm, mDistortY, p, settings, dy);
    BlockPositions& q = scratchPositions();
    for (size_t i = 0; i < kBlockSize; ++i) {
      q.x[i] = p.x[i] + mF.distortion * dx[i];
      q.y[i] = p.y[i] + mF.distortion * dy[i];
      q.z[i] = p.z[i];
    }
    evaluateFractal(FractalKind::kFbm, mNoise, q, settings, out);
    // With 0 octaves the noise and its range are 0: no noise, rather than 0 * (1 / 0) = NaN.
    const double noiseHi = fractalRange(FractalKind::kFbm, mNoise).hi;
    const double noiseScale = noiseHi > 0 ? 1.0 / noiseHi : 0.0;
    for (size_t i = 0; i < kBlockSize; ++i) {
      const double h = (p.z[i] - mF.base[2]) / mF.height;
      const double r = mF.radius * (1.0 - kTaper * std::clamp(h, 0.0, 1.0));
      const double ux = p.x[i] - mF.base[0], uy = p.y[i] - mF.base[1];
      const double radial = (ux * ux + uy * uy) / (r * r);
      // Gradient (1 at the base, 0 at the tip) times the radial falloff roughened by noise:
      // bright at the base of the core, dim and ragged towards the edges, and fading to nothing
      // at the tip (the noise too, so the flame has no flat lid where h reaches 1).
      const double inner = (1.0 - radial) + mF.noiseAmount * out[i] * noiseScale;
      const double fade = 1.0 - h;
      double fire = std::pow(std::clamp(fade * inner, 0.0, 1.0), mF.sharpness);
      if (mF.rim > 0) {
        // The tutorial's rim: the shape grown by `rim`, minus the fire, left as an edge band.
        const double rim = fade * std::clamp((inner + mF.rim) * kRimSteepness, 0.0, 1.0) - fire;
        fire += mF.rimStrength * std::max(rim, 0.0);
      }
      out[i] = (h < 0.0 || h > 1.0) ? 0.0 : std::clamp(fire, 0.0, 1.0);
    }
  }

  /// 0 where the box lies below the base, above the tip, or so far from the axis that even the
  /// strongest noise cannot lift v above zero; [0, 1] elsewhere.
  Interval bounds(const BoundsContext& box) const override {
    const double hLo = (box.lo[2] - mF.base[2]) / mF.height, hHi = (box.hi[2] - mF.base[2]) / mF.height;
    if (hHi < 0.0 || hLo > 1.0) return Interval::point(0);
    // Nearest horizontal distance to the axis; the radius is widest (mF.radius) at the base.
    double near2 = 0;
    for (int a = 0; a < 2; ++a) {
      const double lo = box.lo[a] - mF.base[a], hi = box.hi[a] - mF.base[a];
      const double n = lo > 0 ? lo : hi < 0 ? -hi : 0.0;
      near2 += n * n;
    }
    const double radialFactor = 1.0 - near2 / (mF.radius * mF.radius);  // an upper bound of 1 - radial
    // inner = 1 - radial + noise, the noise term within [-noiseAmount, noiseAmount]; fire and
    // rim are both zero wherever inner + rim <= 0 (h is within [0, 1] here, so the fade is >= 0).
    const double innerMax = radialFactor + mF.noiseAmount + (mF.rim > 0 ? mF.rim : 0.0);
    return innerMax <= 0.0 ? Interval::point(0) : Interval{0, 1};
  }

 private:
  static BlockPositions& scratchPositions() {
    static thread_local BlockPositions positions;
    return positions;
  }

  FlameParams mF;
  FractalSpec mNoise, mDistortX, mDistortY;
};

}  // namespace

void registerFlameKinds(std::vector<NodeKind>& kinds) {
  NodeKind k;
  k.name = "flame";
  k.doc = "Animated flame density: fBm scrolled upward at `speed`, distorted by two more fBm, added to a "
          "tapering vertical gradient, raised to `sharpness`, with an optional rim. Uses time t.";
  k.range = "[0, 1]";
  k.params = {
      vec3Param("base", {0, 0, 0}, -1e15, 1e15, "centre of the burner (world)"),
      floatParam("radius", 0.35, 1e-9, 1e12, "flame radius at the base (world units)"),
      floatParam("height", 1.4, 1e-9, 1e12, "height of the tip above the base (world units)"),
      softRange(floatParam("speed", 1.2, -1e6, 1e6, "upward scroll of the noise (world units per second)"), 0, 5),
      softRange(vec3Param("frequency", {3, 3, 1.5}, 0.0, 1e12, "flame noise frequency (stretched upward by default)"), 0.1, 32),
      softRange(floatParam("octaves", 4, 0, kMaxOctaves, "flame noise octaves"), 1, 10),
      softRange(floatParam("noise_amount", 1.5, 0.0, 100.0, "how far the noise pushes the surface"), 0, 4),
      softRange(floatParam("distortion", 0.4, 0.0, 1e6, "domain distortion amplitude (world units)"), 0, 2),
      softRange(vec3Param("distortion_frequency", {1.5, 1.5, 1.5}, 0.0, 1e12, "frequency of the distortion noise"), 0.1, 32),
      softRange(floatParam("sharpness", 1.5, 0.01, 100.0, "exponent that tightens the flame's edge"), 0.5, 4),
      floatParam("rim", 0.0, 0.0, 10.0, "rim width added around the flame (0: none)"),
      floatParam("rim_strength", 0.5, 0.0, 10.0, "brightness of the rim"),
      intParam("seed", 0, 0, 4294967295, "added to the recipe seed"),
  };
  k.factory = [](const ParamValues& v, const BuildContext& ctx) {
    FlameParams f{v.vec3("base"),     v.number("radius"),       v.number("height"),
                  v.number("speed"),  v.number("distortion"),   v.number("noise_amount"),
                  v.number("sharpness"), v.number("rim"),       v.number("rim_strength")};
    FractalSpec noise;
    noise.frequency = v.vec3("frequency");
    noise.octaves = v.number("octaves");
    noise.seed = ctx.recipeSeed + static_cast<uint32_t>(v.integer("seed"));
    FractalSpec distort = noise;
    distort.frequency = v.vec3("distortion_frequency");
    distort.octaves = 3;
    return std::make_unique<FlameNode>(f, noise, distort);
  };
  kinds.push_back(std::move(k));
}

}  // namespace vdbake::field
