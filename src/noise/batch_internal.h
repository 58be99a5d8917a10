// Internal to src/noise: the per-chunk entry points of the SIMD translation units (each
// dispatches to the best Highway target of the CPU) and the chunking that feeds them.
#pragma once

#include <algorithm>
#include <cstddef>

#include "noise/block_size.h"
#include "noise/noise.h"

namespace vdbake::noise::detail {

/// Points per SIMD call: one 8x8x8 leaf. The stages keep their scratch on the stack.
constexpr size_t kChunk = kBlockSize;
/// Widest float vector (AVX-512): every target's lane count divides it, so chunks padded to a
/// multiple of it need no scalar remainder loop.
constexpr size_t kPad = 16;

// Each takes n <= kChunk points, n a multiple of kPad; pos[a] are the axis arrays.
void latticeChunk(Basis basis, const double* const pos[3], size_t n, const NoiseTransform& xf,
                  float* out);                                          // noise_simd.cpp
void simplexChunk(const double* const pos[3], size_t n, const NoiseTransform& xf,
                  float* out);                                          // simplex_simd.cpp
void simplexGradientChunk(const double* const pos[3], size_t n, const NoiseTransform& xf,
                          float* const out[4]);                         // simplex_simd.cpp
void latticeGradientChunk(Basis basis, const double* const pos[3], size_t n,
                          const NoiseTransform& xf, float* const out[4]);  // gradient_simd.cpp
void noise4Chunk(Basis4 basis, const double* const pos[4], size_t n, const NoiseTransform4& xf,
                 float* out);                                           // noise4_simd.cpp
void noise4GradientChunk(Basis4 basis, const double* const pos[4], size_t n,
                         const NoiseTransform4& xf, float* const out[5]);  // noise4_simd.cpp
const char* targetName();                                               // noise_simd.cpp
/// Perlin at the kChunk points of a leaf grid (noise::LeafGrid): axes[a] holds its 8 coordinates.
void perlinGridChunk(const double* const axes[3], const NoiseTransform& xf, float* out);  // grid_simd.cpp
/// Simplex at the kChunk points of a leaf grid, the skew per leaf (simplex_simd.cpp); false,
/// nothing written, far from the origin (the caller then takes the point-by-point path).
bool simplexGridChunk(const double* const axes[3], const NoiseTransform& xf, float* out);
/// sum[i] += weight * perlin(leaf point i) over the kChunk points of a leaf grid.
void perlinGridAccumulate(const double* const axes[3], const NoiseTransform& xf, double weight,
                          double* sum);  // grid_simd.cpp
/// sum[i] += weight * double(raw[i]), i < n.
void accumulateWeighted(const float* raw, size_t n, double weight, double* sum);  // grid_simd.cpp

/// Calls chunk(pos, count, out) over n points with D input axes and O output arrays: whole
/// chunks in place, the tail through zero-padded scratch (so every call sees a multiple of kPad).
template <int D, int O, typename Chunk>
void forEachChunk(const double* const pos[D], size_t n, float* const out[O], Chunk&& chunk) {
  size_t i = 0;
  for (; i + kChunk <= n; i += kChunk) {
    const double* p[D];
    float* o[O];
    for (int a = 0; a < D; ++a) p[a] = pos[a] + i;
    for (int k = 0; k < O; ++k) o[k] = out[k] + i;
    chunk(p, kChunk, o);
  }
  const size_t rest = n - i;
  if (rest == 0) return;
  // Only the padding lanes are zeroed: a short call (the fractal bounds' 64-point lattices)
  // would otherwise spend most of its time clearing 12 KiB it never reads.
  const size_t padded = (rest + kPad - 1) / kPad * kPad;
  alignas(64) double px[D][kChunk];
  alignas(64) float po[O][kChunk];
  const double* p[D];
  float* o[O];
  for (int a = 0; a < D; ++a) {
    std::copy_n(pos[a] + i, rest, px[a]);
    std::fill(px[a] + rest, px[a] + padded, 0.0);
    p[a] = px[a];
  }
  for (int k = 0; k < O; ++k) o[k] = po[k];
  chunk(p, padded, o);
  for (int k = 0; k < O; ++k) std::copy_n(po[k], rest, out[k] + i);
}

}  // namespace vdbake::noise::detail
