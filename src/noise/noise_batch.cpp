// The public batch entry points of noise.h: split n points into SIMD chunks and route each basis
// to the translation unit that implements it.

#include <hwy/targets.h>

#include <algorithm>
#include <cctype>
#include <cstring>

#include "noise/batch_internal.h"
#include "noise/noise.h"

namespace vdbake::noise {

// The leaf order (i << 6) | (j << 3) | k below and in grid_simd.cpp is written for 8^3 blocks.
static_assert(kBlockDim == 8 && kBlockSize == 512, "leaf-grid code assumes 8x8x8 blocks");

bool findLeafGrid(const double* x, const double* y, const double* z, LeafGrid* grid) {
  // Bit patterns compared, as periods by memcmp (glibc's is vectorised: a quarter of the
  // instructions of the xor-reduction this replaced): z repeats every 8 points, y every 64 and
  // is constant along each row of 8, x is constant over each slab of 64. -0.0 against 0.0
  // counts as different (the general path then runs, same result); equal NaN bits pass, and
  // both paths map NaN to 0.
  constexpr size_t kD = sizeof(double);
  if (std::memcmp(z + 8, z, (kBlockSize - 8) * kD) != 0) return false;
  if (std::memcmp(y + 64, y, (kBlockSize - 64) * kD) != 0) return false;
  for (size_t j = 0; j < 8; ++j)
    if (std::memcmp(y + j * 8 + 1, y + j * 8, 7 * kD) != 0) return false;
  for (size_t s = 0; s < 8; ++s)
    if (std::memcmp(x + s * 64 + 1, x + s * 64, 63 * kD) != 0) return false;
  for (size_t j = 0; j < 8; ++j) {
    grid->axis[0][j] = x[j * 64];
    grid->axis[1][j] = y[j * 8];
    grid->axis[2][j] = z[j];
  }
  return true;
}

void evaluate(Basis basis, const LeafGrid& grid, const NoiseTransform& xf, float* out) {
  if (basis == Basis::kPerlin) {
    const double* const axes[3] = {grid.axis[0], grid.axis[1], grid.axis[2]};
    return detail::perlinGridChunk(axes, xf, out);
  }
  if (basis == Basis::kSimplex) {
    const double* const axes[3] = {grid.axis[0], grid.axis[1], grid.axis[2]};
    if (detail::simplexGridChunk(axes, xf, out)) return;
  }
  alignas(64) double p[3][detail::kChunk];
  for (size_t i = 0; i < detail::kChunk; ++i) {
    p[0][i] = grid.axis[0][i >> 6];
    p[1][i] = grid.axis[1][(i >> 3) & 7];
    p[2][i] = grid.axis[2][i & 7];
  }
  evaluate(basis, p[0], p[1], p[2], detail::kChunk, xf, out);
}

void accumulate(Basis basis, const LeafGrid& grid, const NoiseTransform& xf, double weight, double* sum) {
  if (basis == Basis::kPerlin) {
    const double* const axes[3] = {grid.axis[0], grid.axis[1], grid.axis[2]};
    return detail::perlinGridAccumulate(axes, xf, weight, sum);
  }
  alignas(64) float raw[detail::kChunk];
  evaluate(basis, grid, xf, raw);
  detail::accumulateWeighted(raw, detail::kChunk, weight, sum);
}

void evaluate(Basis basis, const double* x, const double* y, const double* z, size_t n,
              const NoiseTransform& xf, float* out) {
  const double* const pos[3] = {x, y, z};
  float* const outs[1] = {out};
  detail::forEachChunk<3, 1>(pos, n, outs, [&](const double* const* p, size_t m, float* const* o) {
    if (basis == Basis::kSimplex)
      detail::simplexChunk(p, m, xf, o[0]);
    else
      detail::latticeChunk(basis, p, m, xf, o[0]);
  });
}

void evaluate4(Basis4 basis, const double* x, const double* y, const double* z, const double* w,
               size_t n, const NoiseTransform4& xf, float* out) {
  const double* const pos[4] = {x, y, z, w};
  float* const outs[1] = {out};
  detail::forEachChunk<4, 1>(pos, n, outs, [&](const double* const* p, size_t m, float* const* o) {
    detail::noise4Chunk(basis, p, m, xf, o[0]);
  });
}

void evaluateGradient(Basis basis, const double* x, const double* y, const double* z, size_t n,
                      const NoiseTransform& xf, float* value, float* dx, float* dy, float* dz) {
  const double* const pos[3] = {x, y, z};
  float* const outs[4] = {value, dx, dy, dz};
  detail::forEachChunk<3, 4>(pos, n, outs, [&](const double* const* p, size_t m, float* const* o) {
    if (basis == Basis::kSimplex)
      detail::simplexGradientChunk(p, m, xf, o);
    else
      detail::latticeGradientChunk(basis, p, m, xf, o);
  });
}

void evaluate4Gradient(Basis4 basis, const double* x, const double* y, const double* z,
                       const double* w, size_t n, const NoiseTransform4& xf, float* value,
                       float* dx, float* dy, float* dz, float* dw) {
  const double* const pos[4] = {x, y, z, w};
  float* const outs[5] = {value, dx, dy, dz, dw};
  detail::forEachChunk<4, 5>(pos, n, outs, [&](const double* const* p, size_t m, float* const* o) {
    detail::noise4GradientChunk(basis, p, m, xf, o);
  });
}

const char* activeTarget() { return detail::targetName(); }

bool capTarget(std::string_view name) {
  const auto same = [](std::string_view a, std::string_view b) {
    return a.size() == b.size() &&
           std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) { return std::tolower(x) == std::tolower(y); });
  };
  for (int64_t targets = hwy::SupportedTargets(); targets != 0; targets &= targets - 1) {
    const int64_t target = targets & -targets;  // lowest bit first: the best target first
    if (!same(hwy::TargetName(target), name)) continue;
    hwy::DisableTargets(target - 1);  // every bit below is a better target
    return true;
  }
  return false;
}

}  // namespace vdbake::noise
