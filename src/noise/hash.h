// Lattice hashing shared (bit for bit) by the SIMD kernels and the scalar reference.
#pragma once

#include <cmath>
#include <cstdint>

namespace vdbake::noise {

// Odd multipliers per axis for the low and high 32-bit halves of a lattice index. Large primes
// with well-spread bits (from the FastNoise / Teschner family) so neighbouring cells decorrelate.
constexpr uint32_t kPrimeLo[3] = {0x8da6b343u, 0xd8163841u, 0xcb1ab31fu};
constexpr uint32_t kPrimeHi[3] = {0x9e3779b1u, 0x85ebca77u, 0xc2b2ae3du};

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

}  // namespace vdbake::noise
