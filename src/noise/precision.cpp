// The precision switch of precision.h. The float path runs the SIMD kernels a chunk at a time
// through a float scratch on the stack and widens; the double path calls the reference kernels
// point by point (they are scalar: this is the slow, exact lever, not a second SIMD family).

#include "noise/precision.h"

#include <algorithm>

#include "noise/batch_internal.h"
#include "noise/block_size.h"

namespace vdbake::noise {
namespace {

/// Points per float scratch chunk: one leaf, so a block is one kernel call as before.
constexpr size_t kChunk = kBlockSize;

/// The float path of every entry point: kernel(i, m, raw) writes the float results of points
/// [i, i + m) into raw[0..Outputs), which are widened into out[k] + i.
template <int Outputs, typename Kernel>
void widenedChunks(size_t n, double* const out[Outputs], Kernel&& kernel) {
  alignas(64) float raw[Outputs][kChunk];
  for (size_t i = 0; i < n; i += kChunk) {
    const size_t m = std::min(kChunk, n - i);
    kernel(i, m, raw);
    for (int k = 0; k < Outputs; ++k) std::copy(raw[k], raw[k] + m, out[k] + i);
  }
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
  double* const outs[1] = {out};
  widenedChunks<1>(n, outs, [&](size_t i, size_t m, float (*raw)[kChunk]) {
    evaluate(basis, x + i, y + i, z + i, m, xf, raw[0]);
  });
}

void accumulate(Precision precision, Basis basis, const double* x, const double* y, const double* z, size_t n,
                const NoiseTransform& xf, double weight, double* sum) {
  if (precision == Precision::kDouble) {
    for (size_t i = 0; i < n; ++i) sum[i] += weight * evaluateReference(basis, x[i], y[i], z[i], xf);
    return;
  }
  alignas(64) float raw[kChunk];
  for (size_t i = 0; i < n; i += kChunk) {
    const size_t m = std::min(kChunk, n - i);
    evaluate(basis, x + i, y + i, z + i, m, xf, raw);
    detail::accumulateWeighted(raw, m, weight, sum + i);
  }
}

void evaluate4(Precision precision, Basis4 basis, const double* x, const double* y, const double* z,
               const double* w, size_t n, const NoiseTransform4& xf, double* out) {
  if (precision == Precision::kDouble) {
    for (size_t i = 0; i < n; ++i) out[i] = evaluate4Reference(basis, x[i], y[i], z[i], w[i], xf);
    return;
  }
  double* const outs[1] = {out};
  widenedChunks<1>(n, outs, [&](size_t i, size_t m, float (*raw)[kChunk]) {
    evaluate4(basis, x + i, y + i, z + i, w + i, m, xf, raw[0]);
  });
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
  double* const outs[4] = {value, d[0], d[1], d[2]};
  widenedChunks<4>(n, outs, [&](size_t i, size_t m, float (*raw)[kChunk]) {
    evaluateGradient(basis, x + i, y + i, z + i, m, xf, raw[0], raw[1], raw[2], raw[3]);
  });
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
  double* const outs[5] = {value, d[0], d[1], d[2], d[3]};
  widenedChunks<5>(n, outs, [&](size_t i, size_t m, float (*raw)[kChunk]) {
    evaluate4Gradient(basis, x + i, y + i, z + i, w + i, m, xf, raw[0], raw[1], raw[2], raw[3], raw[4]);
  });
}

void evaluateWorley(Precision precision, const WorleyParams& params, const double* x, const double* y,
                    const double* z, size_t n, const NoiseTransform& xf, double* out) {
  if (precision == Precision::kDouble) {
    for (size_t i = 0; i < n; ++i) out[i] = evaluateWorleyReference(params, x[i], y[i], z[i], xf);
    return;
  }
  double* const outs[1] = {out};
  widenedChunks<1>(n, outs, [&](size_t i, size_t m, float (*raw)[kChunk]) {
    evaluateWorley(params, x + i, y + i, z + i, m, xf, raw[0]);
  });
}

}  // namespace vdbake::noise
