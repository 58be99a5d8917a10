// SIMD 3x3x3 stage of Worley noise (worley.h), compiled once per Highway target and dispatched
// at run time. Like noise_simd.cpp it splits positions into 64-bit cells and fractions in double
// lanes, and does the per-cell work in float lanes (16 wide on AVX-512).
//
// The 27-cell search is exact for most points; for each lane it also evaluates the bound of
// worley.h (how far any cell beyond the cube must be) and flags the lanes where the bound does
// not prove the K-th distance final. worley.cpp redoes those lanes with the scalar shell search,
// whose float operations are these, in the same order, so a lane's bits do not depend on which
// path computed it.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/worley_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>
#include <limits>

#include "noise/hash.h"
#include "noise/worley.h"
#include "noise/worley_leaf.h"

HWY_BEFORE_NAMESPACE();
// Own namespace: noise_simd.cpp defines SplitStage, Mix32, TargetName in vdbake::noise.
namespace vdbake::noise::worley_simd {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using detail::kWorleyChunk;

/// Fractions and the hash keys of the cells at offsets -1, 0, 1 on each axis.
struct CellBatch {
  alignas(64) float frac[3][kWorleyChunk];
  alignas(64) uint32_t key[3][3][kWorleyChunk];
};

void SplitStage(const double* const pos[3], size_t n, const NoiseTransform& xf, const int64_t period[3],
                CellBatch& b) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const hn::Rebind<int32_t, decltype(dd)> di;
  const hn::Rebind<uint32_t, decltype(dd)> du;
  const auto limit = hn::Set(dd, kMaxLatticeCoord);
  const auto two_m32 = hn::Set(dd, 0x1p-32);
  const auto two_32 = hn::Set(dd, 0x1p32);
  const auto two_31 = hn::Set(dd, 0x1p31);
  const auto zero = hn::Zero(dd);
  for (int a = 0; a < 3; ++a) {
    const auto s = hn::Set(dd, xf.scale[a]);
    const auto o = hn::Set(dd, xf.offset[a]);
    const bool periodic = period[a] > 0;
    const auto p = hn::Set(dd, static_cast<double>(period[a]));
    for (size_t i = 0; i < n; i += hn::Lanes(dd)) {
      auto u = hn::Add(hn::Mul(hn::LoadU(dd, pos[a] + i), s), o);
      u = hn::IfThenElseZero(hn::Eq(u, u), u);  // NaN -> 0
      u = hn::Min(hn::Max(u, hn::Neg(limit)), limit);
      auto c = hn::Floor(u);
      hn::StoreU(hn::DemoteTo(df, hn::Sub(u, c)), df, b.frac[a] + i);
      if (periodic) {
        // c mod period, exactly: the rounded quotient is off by at most one, fixed below.
        c = hn::Sub(c, hn::Mul(p, hn::Floor(hn::Div(c, p))));
        c = hn::IfThenElse(hn::Lt(c, zero), hn::Add(c, p), c);
        c = hn::IfThenElse(hn::Ge(c, p), hn::Sub(c, p), c);
      }
      for (int d = -1; d <= 1; ++d) {
        auto cd = hn::Add(c, hn::Set(dd, static_cast<double>(d)));
        if (periodic) {
          cd = hn::IfThenElse(hn::Lt(cd, zero), hn::Add(cd, p), cd);
          cd = hn::IfThenElse(hn::Ge(cd, p), hn::Sub(cd, p), cd);
        }
        // The split of hash.h's splitLattice(): biased low 32 bits and the high part.
        const auto hi = hn::Floor(hn::Mul(cd, two_m32));
        const auto lo = hn::Sub(hn::Sub(cd, hn::Mul(hi, two_32)), two_31);
        const auto klo = hn::BitCast(du, hn::DemoteTo(di, lo));
        const auto khi = hn::BitCast(du, hn::DemoteTo(di, hi));
        const auto key = hn::Xor(hn::Mul(klo, hn::Set(du, kPrimeLo[a])), hn::Mul(khi, hn::Set(du, kPrimeHi[a])));
        hn::StoreU(key, du, b.key[a][d + 1] + i);
      }
    }
  }
}

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using DU = hn::RebindToUnsigned<DF>;
using VF = hn::Vec<DF>;
using VU = hn::Vec<DU>;

HWY_INLINE VU Mix32(VU h) {
  const DU du;
  h = hn::Xor(h, hn::ShiftRight<16>(h));
  h = hn::Mul(h, hn::Set(du, 0x7feb352du));
  h = hn::Xor(h, hn::ShiftRight<15>(h));
  h = hn::Mul(h, hn::Set(du, 0x846ca68bu));
  return hn::Xor(h, hn::ShiftRight<16>(h));
}

/// Unsigned integer below 2^24 to float, exactly.
HWY_INLINE VF ToFloat(VU v) { return hn::ConvertTo(DF(), hn::BitCast(DI(), v)); }

template <WorleyMetric M>
HWY_INLINE VF Axis(VF o) {
  if constexpr (M == WorleyMetric::kEuclidean) return hn::Mul(o, o);
  else return hn::Abs(o);
}

template <WorleyMetric M>
HWY_INLINE VF Combine(VF a, VF b) {
  if constexpr (M == WorleyMetric::kChebyshev) return hn::Max(a, b);
  else return hn::Add(a, b);
}

/// Per-call constants, converted to float exactly as worley.cpp converts them.
struct StageConstants {
  uint32_t seed;
  float jitter, halfJitter, bias, weights[4], stepAt, stepLo, stepInv;
  StageConstants(const WorleyParams& p, uint32_t rawSeed)
      : seed(mixSeed(rawSeed)),
        jitter(static_cast<float>(p.jitter)),
        halfJitter(static_cast<float>(p.jitter) * 0.5f),
        bias(static_cast<float>(p.bias)),
        weights{static_cast<float>(p.weights[0]), static_cast<float>(p.weights[1]),
                static_cast<float>(p.weights[2]), static_cast<float>(p.weights[3])},
        stepAt(static_cast<float>(p.stepAt)),
        stepLo(static_cast<float>(p.stepAt - 0.5 * p.stepWidth)),
        stepInv(p.stepWidth > 0.0 ? static_cast<float>(1.0 / p.stepWidth) : 0.0f) {}
};

template <WorleyMetric M, int K>
HWY_INLINE VF Finish(const WorleyParams& params, const StageConstants& sc, const VF best[K], VU hash) {
  const DF df;
  const DU du;
  VF d[4];
  for (int i = 0; i < K; ++i) {
    if constexpr (M == WorleyMetric::kEuclidean) d[i] = params.squared ? best[i] : hn::Sqrt(best[i]);
    else d[i] = params.squared ? hn::Mul(best[i], best[i]) : best[i];
  }
  VF v = hn::Zero(df);
  switch (params.output) {
    case WorleyOutput::kF1: v = d[0]; break;
    case WorleyOutput::kF2: v = d[K > 1 ? 1 : 0]; break;
    case WorleyOutput::kF3: v = d[K > 2 ? 2 : 0]; break;
    case WorleyOutput::kF4: v = d[K > 3 ? 3 : 0]; break;
    case WorleyOutput::kF2MinusF1: v = hn::Sub(d[K > 1 ? 1 : 0], d[0]); break;
    case WorleyOutput::kCombination:
      v = hn::Set(df, sc.bias);
      for (int i = 0; i < K; ++i) v = hn::Add(v, hn::Mul(hn::Set(df, sc.weights[i]), d[i]));
      break;
    case WorleyOutput::kCellId:
      v = hn::Mul(ToFloat(hn::ShiftRight<8>(Mix32(hn::Xor(hash, hn::Set(du, kWorleyIdSalt))))),
                  hn::Set(df, 0x1p-24f));
      break;
    case WorleyOutput::kCellValue:
      v = hn::Sub(hn::Mul(ToFloat(hn::ShiftRight<8>(Mix32(hn::Xor(hash, hn::Set(du, kWorleyValueSalt))))),
                          hn::Set(df, 1.0f / 8388608.0f)),
                  hn::Set(df, 1.0f));
      break;
  }
  if (!params.step) return v;
  const VF one = hn::Set(df, 1.0f);
  if (!(params.stepWidth > 0.0)) return hn::IfThenElseZero(hn::Ge(v, hn::Set(df, sc.stepAt)), one);
  VF t = hn::Mul(hn::Sub(v, hn::Set(df, sc.stepLo)), hn::Set(df, sc.stepInv));
  t = hn::Min(hn::Max(t, hn::Zero(df)), one);
  return hn::Mul(hn::Mul(t, t), hn::Sub(hn::Set(df, 3.0f), hn::Mul(hn::Set(df, 2.0f), t)));
}

template <WorleyMetric M, int K>
void SearchStage(const WorleyParams& params, const CellBatch& b, size_t n, const StageConstants& sc,
                 float* out, uint8_t* wide) {
  const DF df;
  const DU du;
  const size_t lanes = hn::Lanes(df);
  const VU seed = hn::Set(du, sc.seed);
  const VU salt = hn::Set(du, kWorleyJitterSalt);
  const VF jitter = hn::Set(df, sc.jitter);
  const VF halfJitter = hn::Set(df, sc.halfJitter);
  const VF half = hn::Set(df, 0.5f);
  const VF scale = hn::Set(df, 0x1p-21f);
  const VF inf = hn::Set(df, std::numeric_limits<float>::infinity());
  const VU low11 = hn::Set(du, 0x7ffu), low10 = hn::Set(du, 0x3ffu);
  alignas(64) uint32_t flags[hn::MaxLanes(du)];
  for (size_t i = 0; i < n; i += lanes) {
    VF offset[3][3];  // cell centre minus point, offsets -1, 0, 1 (as (d + 0.5) - f in worley.cpp)
    VF frac[3];
    for (int a = 0; a < 3; ++a) {
      frac[a] = hn::LoadU(df, b.frac[a] + i);
      for (int d = 0; d < 3; ++d) offset[a][d] = hn::Sub(hn::Set(df, static_cast<float>(d - 1) + 0.5f), frac[a]);
    }
    VF best[K];
    for (int k = 0; k < K; ++k) best[k] = inf;
    VU hash = hn::Zero(du);
    for (int dz = 0; dz < 3; ++dz) {
      const VU kz = hn::Xor(seed, hn::LoadU(du, b.key[2][dz] + i));
      for (int dy = 0; dy < 3; ++dy) {
        const VU kyz = hn::Xor(kz, hn::LoadU(du, b.key[1][dy] + i));
        for (int dx = 0; dx < 3; ++dx) {
          const VU h = Mix32(hn::Xor(kyz, hn::LoadU(du, b.key[0][dx] + i)));
          const VU h2 = Mix32(hn::Xor(h, salt));
          const VF rx = hn::Mul(ToFloat(hn::ShiftRight<11>(h)), scale);
          const VF ry = hn::Mul(ToFloat(hn::ShiftRight<11>(h2)), scale);
          const VF rz = hn::Mul(ToFloat(hn::Or(hn::ShiftLeft<10>(hn::And(h, low11)), hn::And(h2, low10))), scale);
          const VF ox = hn::Add(offset[0][dx], hn::Mul(jitter, hn::Sub(rx, half)));
          const VF oy = hn::Add(offset[1][dy], hn::Mul(jitter, hn::Sub(ry, half)));
          const VF oz = hn::Add(offset[2][dz], hn::Mul(jitter, hn::Sub(rz, half)));
          const VF m = Combine<M>(Combine<M>(Axis<M>(oz), Axis<M>(oy)), Axis<M>(ox));
          hash = hn::IfThenElse(hn::RebindMask(du, hn::Lt(m, best[0])), h, hash);
          VF v = m;
          for (int k = 0; k < K; ++k) {
            const VF lo = hn::Min(best[k], v);
            v = hn::Max(best[k], v);
            best[k] = lo;
          }
        }
      }
    }
    // Nearest possible distance of any cell beyond the cube: offsets +-2 on some axis.
    VF reach = inf;
    for (int a = 0; a < 3; ++a)
      for (float s : {-2.0f, 2.0f}) {
        const VF centre = hn::Sub(hn::Set(df, s + 0.5f), frac[a]);
        const VF gap = hn::Max(hn::Zero(df), hn::Sub(hn::Abs(centre), halfJitter));
        reach = hn::Min(reach, Axis<M>(gap));
      }
    hn::Store(hn::IfThenElseZero(hn::RebindMask(du, hn::Lt(reach, best[K - 1])), hn::Set(du, 1u)), du, flags);
    for (size_t l = 0; l < lanes; ++l) wide[i + l] = static_cast<uint8_t>(flags[l]);
    hn::StoreU(Finish<M, K>(params, sc, best, hash), df, out + i);
  }
}

template <WorleyMetric M>
void SearchStageK(const WorleyParams& params, const CellBatch& b, size_t n, const StageConstants& sc,
                  float* out, uint8_t* wide) {
  switch (worleyNeededK(params)) {
    case 1: SearchStage<M, 1>(params, b, n, sc, out, wide); break;
    case 2: SearchStage<M, 2>(params, b, n, sc, out, wide); break;
    case 3: SearchStage<M, 3>(params, b, n, sc, out, wide); break;
    default: SearchStage<M, 4>(params, b, n, sc, out, wide); break;
  }
}

void WorleyChunk(const WorleyParams& params, const double* const pos[3], size_t n, const NoiseTransform& xf,
                 float* out, uint8_t* wide) {
  CellBatch batch;
  SplitStage(pos, n, xf, params.period, batch);
  const StageConstants sc(params, xf.seed);
  switch (params.metric) {
    case WorleyMetric::kManhattan: SearchStageK<WorleyMetric::kManhattan>(params, batch, n, sc, out, wide); break;
    case WorleyMetric::kChebyshev: SearchStageK<WorleyMetric::kChebyshev>(params, batch, n, sc, out, wide); break;
    default: SearchStageK<WorleyMetric::kEuclidean>(params, batch, n, sc, out, wide); break;
  }
}

/// A planned leaf (worley_leaf.h): per x index and run of the leaf order's low 6 bits, the
/// measure of every kept feature is one add (or max) of its tabled shares, then the same
/// insertion and Finish as SearchStage. Up to 4 vectors at a time share each broadcast x share.
template <WorleyMetric M, int K>
void LeafStage(const WorleyParams& params, const detail::WorleyLeafPlan& plan, const StageConstants& sc,
               float* out) {
  const DF df;
  constexpr size_t kGroup = 4;
  const size_t lanes = hn::Lanes(df);
  const size_t group = std::min(kGroup, 64 / lanes);
  const VF inf = hn::Set(df, std::numeric_limits<float>::infinity());
  const VU noHash = hn::Zero(DU());
  for (size_t i = 0; i < 8; ++i)
    for (size_t jk = 0; jk < 64; jk += group * lanes) {
      VF best[kGroup][K];
      for (size_t g = 0; g < kGroup; ++g)
        for (int k = 0; k < K; ++k) best[g][k] = inf;
      for (int c = 0; c < plan.count; ++c) {
        const VF x = hn::Set(df, plan.x[c][i]);
        for (size_t g = 0; g < kGroup; ++g) {
          if (g >= group) break;
          VF v = Combine<M>(hn::Load(df, plan.zy[c] + jk + g * lanes), x);
          for (int k = 0; k < K; ++k) {
            const VF lo = hn::Min(best[g][k], v);
            v = hn::Max(best[g][k], v);
            best[g][k] = lo;
          }
        }
      }
      for (size_t g = 0; g < group; ++g)
        hn::StoreU(Finish<M, K>(params, sc, best[g], noHash), df, out + i * 64 + jk + g * lanes);
    }
}

template <WorleyMetric M>
void LeafStageK(const WorleyParams& params, const detail::WorleyLeafPlan& plan, const StageConstants& sc,
                float* out) {
  switch (worleyNeededK(params)) {
    case 1: LeafStage<M, 1>(params, plan, sc, out); break;
    case 2: LeafStage<M, 2>(params, plan, sc, out); break;
    case 3: LeafStage<M, 3>(params, plan, sc, out); break;
    default: LeafStage<M, 4>(params, plan, sc, out); break;
  }
}

void WorleyLeafChunk(const WorleyParams& params, const detail::WorleyLeafPlan& plan, uint32_t seed, float* out) {
  const StageConstants sc(params, seed);
  switch (params.metric) {
    case WorleyMetric::kManhattan: LeafStageK<WorleyMetric::kManhattan>(params, plan, sc, out); break;
    case WorleyMetric::kChebyshev: LeafStageK<WorleyMetric::kChebyshev>(params, plan, sc, out); break;
    default: LeafStageK<WorleyMetric::kEuclidean>(params, plan, sc, out); break;
  }
}

const char* TargetName() { return hwy::TargetName(HWY_TARGET); }

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise::worley_simd
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vdbake::noise {
namespace worley_simd {
HWY_EXPORT(WorleyChunk);
HWY_EXPORT(WorleyLeafChunk);
HWY_EXPORT(TargetName);
}  // namespace worley_simd

namespace detail {

void worleySimdChunk(const WorleyParams& params, const double* const pos[3], size_t n,
                     const NoiseTransform& xf, float* out, uint8_t* needsWideSearch) {
  using namespace worley_simd;
  HWY_DYNAMIC_DISPATCH(WorleyChunk)(params, pos, n, xf, out, needsWideSearch);
}

void worleyLeafChunk(const WorleyParams& params, const WorleyLeafPlan& plan, uint32_t seed, float* out) {
  using namespace worley_simd;
  HWY_DYNAMIC_DISPATCH(WorleyLeafChunk)(params, plan, seed, out);
}

const char* worleyActiveTarget() {
  using namespace worley_simd;
  return HWY_DYNAMIC_DISPATCH(TargetName)();
}

}  // namespace detail
}  // namespace vdbake::noise
#endif  // HWY_ONCE
