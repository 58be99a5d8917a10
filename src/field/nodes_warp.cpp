// Domain distortion: a field sampled at p + amplitude * d(p), where d is three decorrelated
// fBm (the classic "fBm distorted by fBm") or any three fields. Warps chain: the source may be
// a warp itself.

#include <cmath>
#include <memory>
#include <optional>

#include "field/fractal.h"
#include "field/param_builders.h"
#include "field/param_groups.h"
#include "field/program.h"
#include "field/registry.h"
#include "util/suggest.h"

namespace vdbake::field {
namespace {

/// Per-thread positions and scratch for each level of nested warps, reused across blocks.
struct WarpLevel {
  BlockPositions positions;
  ProgramScratch scratch;
};

class WarpDepth {
 public:
  WarpDepth() {
    if (tLevels.size() <= tDepth) tLevels.push_back(std::make_unique<WarpLevel>());
    mLevel = tLevels[tDepth++].get();
  }
  ~WarpDepth() { --tDepth; }
  WarpLevel& level() { return *mLevel; }

 private:
  static thread_local std::vector<std::unique_ptr<WarpLevel>> tLevels;
  static thread_local size_t tDepth;
  WarpLevel* mLevel;
};
thread_local std::vector<std::unique_ptr<WarpLevel>> WarpDepth::tLevels;
thread_local size_t WarpDepth::tDepth = 0;

/// Seed step between the three displacement components so they are independent noises.
constexpr uint32_t kComponentSeedStep = 0x68e31da4u;

class WarpNode final : public FieldNode {
 public:
  /// `vector` holds three field indices, or is empty for the built-in fBm displacement.
  WarpNode(int source, double amplitude, FractalSpec displacement, std::vector<int> vector)
      : mSource(source), mAmplitude(amplitude), mVector(std::move(vector)) {
    for (int a = 0; a < 3; ++a) {
      mDisplacement[a] = displacement;
      mDisplacement[a].seed = displacement.seed + kComponentSeedStep * static_cast<uint32_t>(a + 1);
    }
    mRemoteDependencies = {source};
    mDependencies = mVector;
  }
  void link(const Program& program) override { mProgram = &program; }
  /// The source evaluated at the displaced points, plus three fBm displacements (or the
  /// vector fields', which the program counts as dependencies).
  double cost(double spacing) const override {
    double c = mProgram ? mProgram->fieldCost(mSource, spacing) : FieldNode::cost(spacing);
    if (mVector.empty())
      for (const FractalSpec& d : mDisplacement) c += fractalSampleCost(FractalKind::kFbm, d, spacing);
    return c;
  }

  void evaluate(const BlockContext& ctx, double* out) const override {
    const BlockPositions& p = ctx.positions();
    WarpDepth depth;
    BlockPositions& q = depth.level().positions;
    const double* from[3] = {p.x, p.y, p.z};
    double* to[3] = {q.x, q.y, q.z};
    alignas(64) double d[kBlockSize];
    for (int a = 0; a < 3; ++a) {
      const double* da = d;
      if (mVector.empty()) evaluateFractal(FractalKind::kFbm, mDisplacement[a], p, ctx.settings(), d);
      else da = ctx.field(mVector[a]);
      for (size_t i = 0; i < kBlockSize; ++i) to[a][i] = from[a][i] + mAmplitude * da[i];
    }
    mProgram->evaluateField(mSource, q, ctx.settings(), depth.level().scratch, out);
  }

  /// The source's interval over the box grown by the largest displacement.
  Interval bounds(const BoundsContext& ctx) const override {
    BoundsContext grown = ctx;
    for (int a = 0; a < 3; ++a) {
      const Interval d = mVector.empty() ? fractalRange(FractalKind::kFbm, mDisplacement[a]) : ctx.fields[mVector[a]];
      const double reach = std::fabs(mAmplitude) * std::max(std::fabs(d.lo), std::fabs(d.hi));
      if (!std::isfinite(reach)) return Interval::everything();
      grown.lo[a] -= reach;
      grown.hi[a] += reach;
    }
    return mProgram->fieldBounds(mSource, grown);
  }

 private:
  int mSource;
  double mAmplitude;
  FractalSpec mDisplacement[3];
  std::vector<int> mVector;
  const Program* mProgram = nullptr;
};

int resolve(const BuildContext& ctx, const ParamValues& v, const std::string& param) {
  const std::string& name = v.string(param);
  const std::optional<int> index = ctx.lookup.find ? ctx.lookup.find(name) : std::nullopt;
  if (!index) throw ParamError(param, "no field `" + name + "`" + didYouMean(name, ctx.lookup.names));
  return *index;
}

}  // namespace

void registerWarpKinds(std::vector<NodeKind>& kinds) {
  NodeKind k;
  k.name = "warp";
  k.doc = "Domain distortion: `source` sampled at p + amplitude * d(p); d is three decorrelated fBm, "
          "or the fields vector_x, vector_y, vector_z.";
  k.range = "the range of `source`";
  k.params.push_back(requiredStringParam("source", "the field to distort (may itself be a warp)"));
  k.params.push_back(softRange(floatParam("amplitude", 0.1, -1e7, 1e7, "displacement scale in world units"), 0, 1));
  for (const char* axis : {"vector_x", "vector_y", "vector_z"})
    k.params.push_back(optionalParam(stringParam(axis, "a field giving this displacement component (all three, or none for fBm)")));
  // The built-in displacement is an fBm sum like any other, declared by the same groups.
  SpecGroups displacement = {basisGroup(fractalBasisNames(), "basis of the fBm displacement"), latticeGroup(2.0),
                             octavesGroup(4, 0), fbmGainGroup()};
  for (const auto& p : displacement.params()) k.params.push_back(p);
  k.factory = [displacement](const ParamValues& v, const BuildContext& ctx) -> FieldNodePtr {
    const FractalSpec s = readSpec(displacement, v, ctx);
    std::vector<int> vector;
    const int given = v.has("vector_x") + v.has("vector_y") + v.has("vector_z");
    if (given != 0 && given != 3)
      throw ParamError(v.has("vector_x") ? "vector_x" : v.has("vector_y") ? "vector_y" : "vector_z",
                       "give all three of vector_x, vector_y, vector_z, or none");
    if (given == 3)
      for (const char* axis : {"vector_x", "vector_y", "vector_z"}) vector.push_back(resolve(ctx, v, axis));
    return std::make_unique<WarpNode>(resolve(ctx, v, "source"), v.number("amplitude"), s, std::move(vector));
  };
  kinds.push_back(std::move(k));
}

}  // namespace vdbake::field
