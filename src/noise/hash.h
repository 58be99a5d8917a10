// Lattice hashing shared (bit for bit) by the SIMD kernels and the scalar reference.
#pragma once

#include <cmath>
#include <cstdint>

namespace vdbake::noise {

// Odd multipliers per axis for the low and high 32-bit halves of a lattice index. Large primes
// with well-spread bits (from the FastNoise / Teschner family) so neighbouring cells decorrelate.
// The fourth axis (4D noise: time / loops) takes xxHash's PRIME32_5 and PRIME32_4; the first
// three are unchanged, so 3D noise keeps its bits.
constexpr uint32_t kPrimeLo[4] = {0x8da6b343u, 0xd8163841u, 0xcb1ab31fu, 0x165667b1u};
constexpr uint32_t kPrimeHi[4] = {0x9e3779b1u, 0x85ebca77u, 0xc2b2ae3du, 0x27d4eb2fu};

/// Lowbias32 finaliser (Wellons): two multiply-xorshift rounds, full avalanche in 32 bits.
constexpr uint32_t mix32(uint32_t h) {
  h ^= h >> 16;
  h *= 0x7feb352du;
  h ^= h >> 15;
  h *= 0x846ca68bu;
  h ^= h >> 16;
  return h;
}

/// Seed as it enters the per-corner hash: mixed once so nearby seeds give unrelated noise.
constexpr uint32_t mixSeed(uint32_t seed) { return mix32(seed * 0x9e3779b9u + 0x632be5abu); }

/// A lattice index split the way the kernels see it: `lo` is the low 32 bits biased by 2^31
/// (so it fits a signed lane), `hi` the high part.
struct LatticeIndex {
  int32_t lo;
  int32_t hi;
};

/// Splits an exact integer-valued double (|c| <= 2^52) into its lattice index halves.
inline LatticeIndex splitLattice(double c) {
  const double hi = std::floor(c * 0x1p-32);
  const double lo = c - hi * 0x1p32 - 0x1p31;
  return {static_cast<int32_t>(lo), static_cast<int32_t>(hi)};
}

/// The contribution of one axis to a corner hash.
constexpr uint32_t axisKey(int axis, LatticeIndex c) {
  return static_cast<uint32_t>(c.lo) * kPrimeLo[axis] ^ static_cast<uint32_t>(c.hi) * kPrimeHi[axis];
}

/// The lattice index of an integer cell |c| <= 2^53, computed in integer arithmetic (the SIMD
/// kernels get the same halves from double arithmetic; tests compare the two).
constexpr LatticeIndex latticeIndexOf(int64_t c) {
  // Arithmetic shift = floor division by 2^32 (g++ guarantees it; C++20 requires it).
  const int64_t hi = c >> 32;
  // Low 32 bits minus 2^31 (mod 2^32) is the low word with its top bit flipped.
  const uint32_t lo = static_cast<uint32_t>(static_cast<uint64_t>(c)) ^ 0x80000000u;
  return {static_cast<int32_t>(lo), static_cast<int32_t>(hi)};
}

/// c modulo period (> 0), in [0, period) also for negative c.
constexpr int64_t wrapPeriod(int64_t c, uint32_t period) {
  const int64_t r = c % static_cast<int64_t>(period);
  return r < 0 ? r + period : r;
}

/// Moves a lattice index by d cells (|d| small), carrying into the high half.
inline LatticeIndex stepLattice(LatticeIndex c, int32_t d) {
  const int32_t lo = static_cast<int32_t>(static_cast<uint32_t>(c.lo) + static_cast<uint32_t>(d));
  int32_t hi = c.hi;
  if (d > 0 && lo < c.lo) ++hi;
  if (d < 0 && lo > c.lo) --hi;
  return {lo, hi};
}

/// Value in [-1, 1) from the top 24 bits of a hash.
constexpr float hashToValue(uint32_t h) {
  return static_cast<float>(h >> 8) * (1.0f / 8388608.0f) - 1.0f;
}

/// Perlin's improved-noise gradient for hash h (top 4 bits pick one of 12 edges, 4 repeated),
/// dotted with the offset (x, y, z).
template <typename T>
inline T gradientDot(uint32_t h, T x, T y, T z) {
  const uint32_t g = h >> 28;
  const T u = g < 8 ? x : y;
  const T v = g < 4 ? y : (g == 12 || g == 14 ? x : z);
  return ((g & 1) ? -u : u) + ((g & 2) ? -v : v);
}

/// The gradient vector gradientDot() dots with: g[a] in {-1, 0, 1}, two of them non-zero.
template <typename T>
inline void gradientVector(uint32_t h, T g[3]) {
  const uint32_t k = h >> 28;
  const T su = (k & 1) ? T(-1) : T(1), sv = (k & 2) ? T(-1) : T(1);
  const bool vx = k == 12 || k == 14;
  g[0] = (k < 8 ? su : T(0)) + (vx ? sv : T(0));
  g[1] = (k < 8 ? T(0) : su) + (k < 4 ? sv : T(0));
  g[2] = (k >= 4 && !vx) ? sv : T(0);
}

/// 4D gradient noise: one of the 32 edge gradients of the 4D hypercube (one axis 0, the other
/// three +-1), dotted with (x, y, z, w). The top two hash bits pick the zero axis, bits 26..29 the
/// signs (the zero axis' sign bit is unused, so each of the 32 gradients is equally likely).
template <typename T>
inline T gradientDot4(uint32_t h, T x, T y, T z, T w) {
  const uint32_t zero = h >> 30;
  const T c[4] = {x, y, z, w};
  T t[4];
  for (uint32_t a = 0; a < 4; ++a)
    t[a] = zero == a ? T(0) : (((h >> (26 + a)) & 1) ? -c[a] : c[a]);
  return ((t[0] + t[1]) + t[2]) + t[3];
}

/// The gradient gradientDot4() dots with: g[a] in {-1, 0, 1}, exactly one of them 0.
template <typename T>
inline void gradientVector4(uint32_t h, T g[4]) {
  for (uint32_t a = 0; a < 4; ++a)
    g[a] = (h >> 30) == a ? T(0) : (((h >> (26 + a)) & 1) ? T(-1) : T(1));
}

}  // namespace vdbake::noise
