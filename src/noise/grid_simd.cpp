// The leaf-grid fast path of the 3D Perlin kernel, per Highway target. A bake samples voxel
// centres of an 8x8x8 leaf: x depends only on i >> 6, y on (i >> 3) & 7, z on i & 7. So each
// axis has 8 distinct coordinates, and the double-precision split, the corner keys (with their
// carries and periods) and the fades need computing 8 times per axis instead of 512 times.
// Profile (callgrind, fbm8): the per-point split and key/fade work were ~40% of the Perlin
// kernel's instructions; here they cost ~2%.
//
// Every per-lane value is produced by the same Highway operations as the general path in
// noise_simd.cpp (SplitLattice, AxisKeys, Quintic, GradientDot, Lerp in the same order; the
// hash's first xorshift applied per key before combining, which gives the same bits), so the
// output is bit-identical to it; a test checks that on every target.

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "noise/grid_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include <algorithm>

#include "noise/lattice_simd-inl.h"

HWY_BEFORE_NAMESPACE();
namespace vdbake::noise {
namespace HWY_NAMESPACE {

/// Per-lane data of one axis over the 64-lane pattern of a leaf (entry e stands for lane
/// index i with i & 63 == e). The x axis only fills entries 0..7 (one per x slab).
struct AxisTable {
  alignas(64) float f0[64];   ///< fraction in the cell
  alignas(64) float f1[64];   ///< fraction - 1 (offset from the upper corner)
  alignas(64) float w[64];    ///< quintic fade of the fraction
  alignas(64) uint32_t k0[64];  ///< hash key of the cell, pre-shifted (see Mix32Tail)
  alignas(64) uint32_t k1[64];  ///< hash key of the next cell, pre-shifted
};

/// k ^ (k >> 16): mix32's first step, applied to a key before it is xor-combined.
HWY_INLINE VU PreShift(VU k) { return hn::Xor(k, hn::ShiftRight<16>(k)); }
constexpr uint32_t preShift(uint32_t k) { return k ^ (k >> 16); }

/// How an axis' 8 values spread over the 64 lane entries e = i & 63 of a leaf: x one per slab
/// (entries 0..7 only), y by row ((e >> 3) & 7), z along each row (e & 7).
enum class Spread { kSlab, kRow, kColumn };

/// to[e] = from[j(e)], j as `spread` says; from holds the 8 values twice (16 entries). Block
/// copies and fills, not an element loop: at AVX-512 that loop was a large part of an octave.
template <typename T>
HWY_INLINE void SpreadAxis(Spread spread, const T* from, T* to) {
  switch (spread) {
    case Spread::kSlab:
      std::copy_n(from, 8, to);
      return;
    case Spread::kRow:
      for (int j = 0; j < 8; ++j) std::fill_n(to + 8 * j, 8, from[j]);
      return;
    case Spread::kColumn:
      for (int e = 0; e < 64; e += 16) std::copy_n(from, 16, to + e);
      return;
  }
}

/// Splits one axis' 8 coordinates and spreads them over the lane entries.
void BuildAxis(int axis, const double* coords, const NoiseTransform& xf, Spread spread, AxisTable& t) {
  const DF df;
  const DI di;
  // 16 points (the 8 coordinates twice) so every target's vectors divide the count.
  constexpr size_t kN = detail::kPad;
  static_assert(kN == 16, "SpreadAxis copies the 8 values twice");
  alignas(64) double pos[kN];
  for (size_t j = 0; j < kN; ++j) pos[j] = coords[j & 7];
  LatticeBatch<1> b;
  const double* const p[1] = {pos};
  SplitLattice<1>(p, kN, &xf.scale[axis], &xf.offset[axis], &xf.period[axis], b);
  const AxisWrap wrap = MakeWrap(xf.period[axis]);
  alignas(64) float f0[kN], f1[kN], w[kN];
  alignas(64) uint32_t k0[kN], k1[kN];
  const DU du;
  for (size_t j = 0; j < kN; j += hn::Lanes(df)) {
    VU k[2];
    AxisKeys(axis, hn::LoadU(di, b.lo[0] + j), hn::LoadU(di, b.hi[0] + j), wrap, 0, 2, k);
    const VF f = hn::LoadU(df, b.frac[0] + j);
    hn::StoreU(f, df, f0 + j);
    hn::StoreU(hn::Sub(f, hn::Set(df, 1.0f)), df, f1 + j);
    hn::StoreU(Quintic(f), df, w + j);
    hn::StoreU(PreShift(k[0]), du, k0 + j);
    hn::StoreU(PreShift(k[1]), du, k1 + j);
  }
  SpreadAxis(spread, f0, t.f0);
  SpreadAxis(spread, f1, t.f1);
  SpreadAxis(spread, w, t.w);
  SpreadAxis(spread, k0, t.k0);
  SpreadAxis(spread, k1, t.k1);
}

/// The hash of every corner, voxel by voxel: the path for leaves whose x slabs share no lattice
/// points (the highest octaves, a cell or more per voxel).
void PerlinGridPerVoxel(const AxisTable& tx, const AxisTable& ty, const AxisTable& tz,
                        uint32_t seed, float* out) {
  const DF df;
  const DU du;
  for (size_t i = 0; i < detail::kChunk; i += hn::Lanes(df)) {
    const size_t ix = i >> 6, e = i & 63;
    // x is constant over a vector (at most 16 lanes inside one 64-voxel slab).
    const VU sx[2] = {hn::Set(du, seed ^ tx.k0[ix]), hn::Set(du, seed ^ tx.k1[ix])};
    const VF fx[2] = {hn::Set(df, tx.f0[ix]), hn::Set(df, tx.f1[ix])};
    const VF wx = hn::Set(df, tx.w[ix]);
    const VU ky[2] = {hn::LoadU(du, ty.k0 + e), hn::LoadU(du, ty.k1 + e)};
    const VU kz[2] = {hn::LoadU(du, tz.k0 + e), hn::LoadU(du, tz.k1 + e)};
    const VF fy[2] = {hn::LoadU(df, ty.f0 + e), hn::LoadU(df, ty.f1 + e)};
    const VF fz[2] = {hn::LoadU(df, tz.f0 + e), hn::LoadU(df, tz.f1 + e)};
    VF c[8];
    for (int cz = 0; cz < 2; ++cz)
      for (int cy = 0; cy < 2; ++cy) {
        const VU kyz = hn::Xor(ky[cy], kz[cz]);
        for (int cx = 0; cx < 2; ++cx)
          c[cx + 2 * cy + 4 * cz] = GradientDot(Mix32Tail(hn::Xor(sx[cx], kyz)), fx[cx], fy[cy], fz[cz]);
      }
    const VF w[3] = {wx, hn::LoadU(df, ty.w + e), hn::LoadU(df, tz.w + e)};
    hn::StoreU(Trilinear(c, w), df, out + i);
  }
}

/// Lattice first. The 8 x slabs of a leaf touch few distinct lattice planes x = X while a cell
/// is wider than a voxel (fbm8 at 256^3: 2 or 3 in octaves 1-5, 5 or 6 in octave 6, 9 in
/// octave 7 and 16 in octave 8, against the 16 slab corners hashed voxel by voxel). Per distinct plane and (y, z) corner, every lane's
/// corner hash and the parts of its gradient dot that do not involve x are tabulated once; each
/// voxel then only finishes the dot with its x offset and interpolates.
///
/// A plane is identified by its key (seed ^ x key): the hash depends on nothing else, so equal
/// keys share a table by construction (periodic wrap included). The finished dot is the same
/// Highway operations on the same values as GradientDot() on each target:
/// - AVX-512: (gx * x + gy * y) + gz * z; the table holds gx, gy * y and gz * z.
/// - otherwise: FlipSign(u) + FlipSign(v), u and v two of x, y, z. The table holds the term not
///   involving x (or the whole sum when x is not used) and, for x, a mask and a sign such that
///   (x & mask) ^ sign is x's signed term, or -0 (adding -0 leaves any float unchanged) when the
///   gradient has no x component. Float addition commutes, so the order of u and v is free.
/// Beyond this many planes per voxel is cheaper: a plane's table costs about a sixteenth of the
/// per-voxel hashing, and finishing the dots about half of it (operation counts, AVX-512).
constexpr int kMaxPlanes = 7;

struct PlaneTable {
  alignas(64) float t[4][3][64];  ///< [cy + 2 cz][part][lane entry e = i & 63]
};

/// Tabulates plane key `sx` (seed and x key, pre-shifted) over the 64 (y, z) entries.
HWY_INLINE void BuildPlane(uint32_t sx, const AxisTable& ty, const AxisTable& tz, PlaneTable& p) {
  const DF df;
  const DI di;
  const DU du;
  const VU s = hn::Set(du, sx);
  for (int cz = 0; cz < 2; ++cz)
    for (int cy = 0; cy < 2; ++cy) {
      float(*const t)[64] = p.t[cy + 2 * cz];
      const uint32_t* const ky = cy ? ty.k1 : ty.k0;
      const uint32_t* const kz = cz ? tz.k1 : tz.k0;
      const float* const py = cy ? ty.f1 : ty.f0;
      const float* const pz = cz ? tz.f1 : tz.f0;
      for (size_t e = 0; e < 64; e += hn::Lanes(df)) {
        const VU h = Mix32Tail(hn::Xor(s, hn::Xor(hn::LoadU(du, ky + e), hn::LoadU(du, kz + e))));
        const VF y = hn::LoadU(df, py + e);
        const VF z = hn::LoadU(df, pz + e);
#if HWY_TARGET <= HWY_AVX3
        alignas(64) static constexpr float kGx[16] = {1, -1, 1, -1, 1, -1, 1, -1, 0, 0, 0, 0, 1, 0, -1, 0};
        alignas(64) static constexpr float kGy[16] = {1, 1, -1, -1, 0, 0, 0, 0, 1, -1, 1, -1, 1, -1, 1, -1};
        alignas(64) static constexpr float kGz[16] = {0, 0, 0, 0, 1, 1, -1, -1, 1, 1, -1, -1, 0, 1, 0, -1};
        const auto k = hn::IndicesFromVec(df, hn::BitCast(di, hn::ShiftRight<28>(h)));
        hn::Store(hn::TableLookupLanes(hn::Load(df, kGx), k), df, t[0] + e);
        hn::Store(hn::Mul(hn::TableLookupLanes(hn::Load(df, kGy), k), y), df, t[1] + e);
        hn::Store(hn::Mul(hn::TableLookupLanes(hn::Load(df, kGz), k), z), df, t[2] + e);
#else
        // GradientDot's selects: u = g < 8 ? x : y, v = g < 4 ? y : (g is 12 or 14 ? x : z).
        const VI g = hn::BitCast(di, hn::ShiftRight<28>(h));
        const auto lt8 = hn::RebindMask(df, hn::Lt(g, hn::Set(di, 8)));
        const auto lt4 = hn::RebindMask(df, hn::Lt(g, hn::Set(di, 4)));
        const auto xsel = hn::RebindMask(
            df, hn::Or(hn::Eq(g, hn::Set(di, 12)), hn::Eq(g, hn::Set(di, 14))));
        const VU gu = hn::BitCast(du, g);
        const VU su = hn::ShiftLeft<31>(hn::And(gu, hn::Set(du, 1u)));
        const VU sv = hn::ShiftLeft<30>(hn::And(gu, hn::Set(du, 2u)));
        const VF yu = FlipSign(y, su);
        // The term without x: v (y or z) when u = x; u = y when v = x; else the sum y + z.
        const VF rest = hn::IfThenElse(lt8, FlipSign(hn::IfThenElse(lt4, y, z), sv),
                                       hn::IfThenElse(xsel, yu, hn::Add(yu, FlipSign(z, sv))));
        const auto usesX = hn::Or(lt8, xsel);
        const VU mask = hn::BitCast(du, hn::VecFromMask(df, usesX));
        const VU sign = hn::IfThenElse(hn::RebindMask(du, lt8), su,
                                       hn::IfThenElse(hn::RebindMask(du, xsel), sv, hn::Set(du, 0x80000000u)));
        hn::Store(hn::BitCast(df, mask), df, t[0] + e);
        hn::Store(hn::BitCast(df, sign), df, t[1] + e);
        hn::Store(rest, df, t[2] + e);
#endif
      }
    }
}

/// GradientDot() of a tabulated corner with x offset `x`, lanes e .. e + Lanes - 1.
HWY_INLINE VF FinishDot(const float (*t)[64], size_t e, VF x) {
  const DF df;
#if HWY_TARGET <= HWY_AVX3
  return hn::Add(hn::Add(hn::Mul(hn::Load(df, t[0] + e), x), hn::Load(df, t[1] + e)),
                 hn::Load(df, t[2] + e));
#else
  const DU du;
  const VU xb = hn::Xor(hn::And(hn::BitCast(du, x), hn::BitCast(du, hn::Load(df, t[0] + e))),
                        hn::BitCast(du, hn::Load(df, t[1] + e)));
  return hn::Add(hn::BitCast(df, xb), hn::Load(df, t[2] + e));
#endif
}

/// The lattice-first leaf; false (nothing written) when its slabs touch more than kMaxPlanes
/// distinct x planes.
bool PerlinGridLatticeFirst(const AxisTable& tx, const AxisTable& ty, const AxisTable& tz,
                            uint32_t seed, float* out) {
  uint32_t keys[kMaxPlanes];
  int planes = 0;
  uint8_t plane[8][2];  // [slab][cx] -> table
  for (int ix = 0; ix < 8; ++ix)
    for (int cx = 0; cx < 2; ++cx) {
      const uint32_t k = seed ^ (cx ? tx.k1[ix] : tx.k0[ix]);
      int j = 0;
      while (j < planes && keys[j] != k) ++j;
      if (j == planes) {
        if (planes == kMaxPlanes) return false;
        keys[planes++] = k;
      }
      plane[ix][cx] = static_cast<uint8_t>(j);
    }
  PlaneTable tables[kMaxPlanes];
  for (int j = 0; j < planes; ++j) BuildPlane(keys[j], ty, tz, tables[j]);
  const DF df;
  for (size_t i = 0; i < detail::kChunk; i += hn::Lanes(df)) {
    const size_t ix = i >> 6, e = i & 63;
    const VF fx[2] = {hn::Set(df, tx.f0[ix]), hn::Set(df, tx.f1[ix])};
    VF c[8];
    for (int m = 0; m < 8; ++m)
      c[m] = FinishDot(tables[plane[ix][m & 1]].t[m >> 1], e, fx[m & 1]);
    const VF w[3] = {hn::Set(df, tx.w[ix]), hn::LoadU(df, ty.w + e), hn::LoadU(df, tz.w + e)};
    hn::StoreU(Trilinear(c, w), df, out + i);
  }
  return true;
}

/// Perlin over the leaf grid with axis coordinates ax[0..7], ay[0..7], az[0..7]; out in leaf
/// order (z fastest).
void PerlinGrid(const double* const axes[3], const NoiseTransform& xf, float* out) {
  AxisTable tx, ty, tz;
  BuildAxis(0, axes[0], xf, Spread::kSlab, tx);
  BuildAxis(1, axes[1], xf, Spread::kRow, ty);
  BuildAxis(2, axes[2], xf, Spread::kColumn, tz);
  const uint32_t seed = preShift(mixSeed(xf.seed));
  if (!PerlinGridLatticeFirst(tx, ty, tz, seed, out)) PerlinGridPerVoxel(tx, ty, tz, seed, out);
}

/// sum[i] += weight * double(raw[i]), i < n: an octave's weighted contribution to a fractal
/// sum, in double at the target's width (the same bits at every width and in the scalar tail:
/// one rounding per product and per sum, no FMA).
void AccumulateWeighted(const float* raw, size_t n, double weight, double* sum) {
  const hn::ScalableTag<double> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const auto w = hn::Set(dd, weight);
  const size_t whole = n / hn::Lanes(dd) * hn::Lanes(dd);
  for (size_t i = 0; i < whole; i += hn::Lanes(dd)) {
    const auto v = hn::PromoteTo(dd, hn::LoadU(df, raw + i));
    hn::StoreU(hn::Add(hn::LoadU(dd, sum + i), hn::Mul(w, v)), dd, sum + i);
  }
  for (size_t i = whole; i < n; ++i) sum[i] += weight * static_cast<double>(raw[i]);
}

/// PerlinGrid() weighted into a sum, the octave's samples never leaving L1.
void PerlinGridAccumulate(const double* const axes[3], const NoiseTransform& xf, double weight,
                          double* sum) {
  alignas(64) float raw[detail::kChunk];
  PerlinGrid(axes, xf, raw);
  AccumulateWeighted(raw, detail::kChunk, weight, sum);
}

}  // namespace HWY_NAMESPACE
}  // namespace vdbake::noise
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace vdbake::noise::detail {

HWY_EXPORT(PerlinGrid);
HWY_EXPORT(PerlinGridAccumulate);
HWY_EXPORT(AccumulateWeighted);

void perlinGridChunk(const double* const axes[3], const NoiseTransform& xf, float* out) {
  HWY_DYNAMIC_DISPATCH(PerlinGrid)(axes, xf, out);
}

void perlinGridAccumulate(const double* const axes[3], const NoiseTransform& xf, double weight,
                          double* sum) {
  HWY_DYNAMIC_DISPATCH(PerlinGridAccumulate)(axes, xf, weight, sum);
}

void accumulateWeighted(const float* raw, size_t n, double weight, double* sum) {
  HWY_DYNAMIC_DISPATCH(AccumulateWeighted)(raw, n, weight, sum);
}

}  // namespace vdbake::noise::detail
#endif  // HWY_ONCE
