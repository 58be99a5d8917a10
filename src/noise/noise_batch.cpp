// The public batch entry points of noise.h: split n points into SIMD chunks and route each basis
// to the translation unit that implements it.

#include "noise/batch_internal.h"
#include "noise/noise.h"

namespace vdbake::noise {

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

}  // namespace vdbake::noise
