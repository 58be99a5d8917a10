// The evaluation-precision lever: every batch entry point of noise.h and worley.h again, writing
// double buffers, run either by the float SIMD kernels (fast; the default) or by the scalar
// double-precision reference kernels (evaluateReference & co.: slow, no float rounding).
//
// Both paths share the double lattice split, hashes and gradients, so they differ only by the
// float rounding of the interpolation: |float - double| <= kFloatKernelTolerance for every
// lattice and simplex basis (3D and 4D) and their gradients' values (tests check it), and the
// Worley distances agree to float rounding of the search (the same feature is found except where
// two features are within float rounding of each other). The double path gives exactly what the
// reference functions give, point for point (tested bit for bit), so a "reference" bake is double
// throughout: positions, noise, fractal sums and expr all run in double.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "noise/noise.h"
#include "noise/worley.h"

namespace vdbake::noise {

enum class Precision : uint8_t {
  kFloat,   ///< Highway float SIMD kernels (double split, float interpolation)
  kDouble,  ///< the scalar double reference kernels
};

/// Largest |float kernel - double reference| of a basis value (noise units, bases of range about
/// +-1; cubic value noise +-1.95): a few float ulps of the interpolation's terms. The tests of
/// noise_test.cpp and noise4_test.cpp hold the kernels to 1e-5; this is that figure.
constexpr double kFloatKernelTolerance = 1e-5;

std::string_view precisionName(Precision precision);  ///< "float", "double"
bool parsePrecision(std::string_view name, Precision* precision);

/// noise::evaluate at the given precision, into doubles.
void evaluate(Precision precision, Basis basis, const double* x, const double* y, const double* z, size_t n,
              const NoiseTransform& xf, double* out);
/// sum[i] += weight * v[i] for v the evaluate() above, bit for bit; the float path weights each
/// chunk in at the SIMD target's width while it is in L1 (an fBm octave's inner loop).
void accumulate(Precision precision, Basis basis, const double* x, const double* y, const double* z, size_t n,
                const NoiseTransform& xf, double weight, double* sum);
/// noise::evaluate4 at the given precision.
void evaluate4(Precision precision, Basis4 basis, const double* x, const double* y, const double* z,
               const double* w, size_t n, const NoiseTransform4& xf, double* out);
/// noise::evaluateGradient at the given precision: value and d[0..2] (noise-space derivatives).
void evaluateGradient(Precision precision, Basis basis, const double* x, const double* y, const double* z,
                      size_t n, const NoiseTransform& xf, double* value, double* const d[3]);
/// noise::evaluate4Gradient at the given precision: value and d[0..3].
void evaluate4Gradient(Precision precision, Basis4 basis, const double* x, const double* y, const double* z,
                       const double* w, size_t n, const NoiseTransform4& xf, double* value, double* const d[4]);
/// noise::evaluateWorley at the given precision (double: evaluateWorleyReference per point).
void evaluateWorley(Precision precision, const WorleyParams& params, const double* x, const double* y,
                    const double* z, size_t n, const NoiseTransform& xf, double* out);

}  // namespace vdbake::noise
