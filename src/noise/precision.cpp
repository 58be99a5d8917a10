// The precision switch of precision.h. The float path runs the SIMD kernels a chunk at a time
// through a float scratch on the stack and widens; the double path calls the reference kernels
// point by point (they are scalar: this is the slow, exact lever, not a second SIMD family).

#include "noise/precision.h"

#include <algorithm>

namespace vdbake::noise {
namespace {

/// Points per float scratch chunk: one leaf, so a block is one kernel call as before.
constexpr size_t kChunk = 512;

void widen(const float* in, size_t n, double* out) {
  for (size_t i = 0; i < n; ++i) out[i] = in[i];
}

}  // namespace

std::string_view precisionName(Precision precision) {
  return precision == Precision::kDouble ? "double" : "float";
}

bool parsePrecision(std::string_view name, Precision* precision) {
  if (name == "float") *precision = Precision::kFloat;
  else if (name == "double") *precision = Precision::kDouble;
  else return false;
  return true;
}

void evaluate(Precision precision, Basis basis, const double* x, const double* y, const double* z, size_t n,
              const NoiseTransform& xf, double* out) {
  if (precision == Precision::kDouble) {
    for (size_t i = 0; i < n; ++i) out[i] = evaluateReference(basis, x[i], y[i], z[i], xf);
    return;
  }
  alignas(64) float raw[kChunk];
  for (size_t i = 0; i < n; i += kChunk) {
    const size_t m = std::min(kChunk, n - i);
    evaluate(basis, x + i, y + i, z + i, m, xf, raw);
    widen(raw, m, out + i);
  }
}

void evaluate4(Precision precision, Basis4 basis, const double* x, const double* y, const double* z,
               const double* w, size_t n, const NoiseTransform4& xf, double* out) {
  if (precision == Precision::kDouble) {
    for (size_t i = 0; i < n; ++i) out[i] = evaluate4Reference(basis, x[i], y[i], z[i], w[i], xf);
    return;
  }
  alignas(64) float raw[kChunk];
  for (size_t i = 0; i < n; i += kChunk) {
    const size_t m = std::min(kChunk, n - i);
    evaluate4(basis, x + i, y + i, z + i, w + i, m, xf, raw);
    widen(raw, m, out + i);
  }
}

void evaluateGradient(Precision precision, Basis basis, const double* x, const double* y, const double* z,
                      size_t n, const NoiseTransform& xf, double* value, double* const d[3]) {
  if (precision == Precision::kDouble) {
    for (size_t i = 0; i < n; ++i) {
      const NoiseSample s = evaluateGradientReference(basis, x[i], y[i], z[i], xf);
      value[i] = s.value;
      for (int a = 0; a < 3; ++a) d[a][i] = s.d[a];
    }
    return;
  }
  alignas(64) float raw[4][kChunk];
  for (size_t i = 0; i < n; i += kChunk) {
    const size_t m = std::min(kChunk, n - i);
    evaluateGradient(basis, x + i, y + i, z + i, m, xf, raw[0], raw[1], raw[2], raw[3]);
    widen(raw[0], m, value + i);
    for (int a = 0; a < 3; ++a) widen(raw[a + 1], m, d[a] + i);
  }
}

void evaluate4Gradient(Precision precision, Basis4 basis, const double* x, const double* y, const double* z,
                       const double* w, size_t n, const NoiseTransform4& xf, double* value, double* const d[4]) {
  if (precision == Precision::kDouble) {
    for (size_t i = 0; i < n; ++i) {
      const NoiseSample4 s = evaluate4GradientReference(basis, x[i], y[i], z[i], w[i], xf);
      value[i] = s.value;
      for (int a = 0; a < 4; ++a) d[a][i] = s.d[a];
    }
    return;
  }
  alignas(64) float raw[5][kChunk];
  for (size_t i = 0; i < n; i += kChunk) {
    const size_t m = std::min(kChunk, n - i);
    evaluate4Gradient(basis, x + i, y + i, z + i, w + i, m, xf, raw[0], raw[1], raw[2], raw[3], raw[4]);
    widen(raw[0], m, value + i);
    for (int a = 0; a < 4; ++a) widen(raw[a + 1], m, d[a] + i);
  }
}

void evaluateWorley(Precision precision, const WorleyParams& params, const double* x, const double* y,
                    const double* z, size_t n, const NoiseTransform& xf, double* out) {
  if (precision == Precision::kDouble) {
    for (size_t i = 0; i < n; ++i) out[i] = evaluateWorleyReference(params, x[i], y[i], z[i], xf);
    return;
  }
  alignas(64) float raw[kChunk];
  for (size_t i = 0; i < n; i += kChunk) {
    const size_t m = std::min(kChunk, n - i);
    evaluateWorley(params, x + i, y + i, z + i, m, xf, raw);
    widen(raw, m, out + i);
  }
}

}  // namespace vdbake::noise
