// Batch lattice-noise kernels: value (cell / linear / cubic) and Perlin gradient noise.
//
// Every kernel maps world positions p to noise space u = p * scale + offset (in double), splits u
// into an integer lattice cell (64-bit) and a float offset inside the cell, and only then goes
// to float SIMD. So a texture at x = 1e9 is exactly as sharp as at the origin: precision depends
// on the cell size, never on where the cell is. The lattice is hashed in unsigned 32-bit
// arithmetic from the low and high halves of the cell index.
//
// Kernels run on whole batches (one 8x8x8 VDB leaf = 512 points per call) with the best SIMD
// target of the running CPU (Highway dynamic dispatch).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace vdbake::noise {

enum class Basis : uint8_t {
  kValueCell,    ///< value of the nearest lattice point; range [-1, 1)
  kValueLinear,  ///< trilinear interpolation of lattice values; range [-1, 1)
  kValueCubic,   ///< tricubic Catmull-Rom of 4^3 lattice values; range +-1.953125 (1.25^3 overshoot)
  kPerlin,       ///< Perlin gradient noise, 12 edge gradients, quintic fade; range +-kPerlinBound
};

/// Worst-case |perlin| for Perlin's 12 edge gradients with the quintic fade: the maximum sits
/// near the cell centre; found by a dense search and checked by tests, slightly above 1.
constexpr double kPerlinBound = 1.0364;

/// Largest |u| (in lattice units) the kernels resolve; beyond it u is clamped. 2^52 keeps the
/// double-to-integer split exact; at that distance a double cannot hold a fraction anyway.
constexpr double kMaxLatticeCoord = 4503599627370496.0;  // 2^52

/// Conservative bound on |noise| for a basis.
double basisBound(Basis basis);
/// Recipe name of a basis ("perlin", "value_linear", ...).
std::string_view basisName(Basis basis);
/// Parses a basis name; returns false when unknown.
bool parseBasis(std::string_view name, Basis* basis);

/// The affine map from world positions into noise space and the seed of one evaluation.
struct NoiseTransform {
  double scale[3] = {1.0, 1.0, 1.0};
  double offset[3] = {0.0, 0.0, 0.0};
  uint32_t seed = 0;
};

/// Evaluates `basis` at n points (x[i], y[i], z[i]) into out[i]. Any n is accepted; batches of
/// 512 are the intended use. NaN coordinates are treated as 0 (documented policy: no NaN out).
void evaluate(Basis basis, const double* x, const double* y, const double* z, size_t n,
              const NoiseTransform& xf, float* out);

/// Double-precision scalar reference of the same functions (same lattice values and gradients),
/// for tests and the reference evaluator. Not fast.
double evaluateReference(Basis basis, double x, double y, double z, const NoiseTransform& xf);

/// Name of the SIMD target the dispatcher currently selects (e.g. "AVX3", "AVX2", "SSE4").
const char* activeTarget();

}  // namespace vdbake::noise
