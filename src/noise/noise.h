// Batch noise kernels: value (cell / linear / cubic), Perlin gradient noise and simplex noise in
// 3D; Perlin and simplex noise in 4D (the fourth axis is time, or a loop parameter); analytic
// gradients of all smooth bases (3D and 4D).
//
// Every kernel maps world positions p to noise space u = p * scale + offset (in double), splits u
// into an integer lattice cell (64-bit) and a float offset inside the cell, and only then goes
// to float SIMD. So a texture at x = 1e9 is exactly as sharp as at the origin: precision depends
// on the cell size, never on where the cell is. The lattice is hashed in unsigned 32-bit
// arithmetic from the low and high halves of the cell index. Simplex noise skews u in double
// first and splits the skewed coordinate the same way.
//
// Kernels run on whole batches (one 8x8x8 VDB leaf = 512 points per call) with the best SIMD
// target of the running CPU (Highway dynamic dispatch). Every output range below is a worst case
// over all hash values (the adversarial gradient or value choice at every lattice point), found
// by a dense search plus local refinement over one cell (tools described in noise_reference.cpp)
// and checked by tests; they hold for any seed and position.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "noise/block_size.h"

namespace vdbake::noise {

enum class Basis : uint8_t {
  kValueCell,    ///< value of the nearest lattice point; range [-1, 1)
  kValueLinear,  ///< trilinear interpolation of lattice values; range [-1, 1)
  kValueCubic,   ///< tricubic Catmull-Rom of 4^3 lattice values; range +-1.953125 (1.25^3 overshoot)
  kPerlin,       ///< Perlin gradient noise, 12 edge gradients, quintic fade; range +-kPerlinBound
  kSimplex,      ///< simplex noise, 4 corners, (0.5 - d^2)^4 falloff; range +-kSimplexBound
};

/// 4D bases, for `evaluate4`.
enum class Basis4 : uint8_t {
  kPerlin,   ///< 4D Perlin, 32 edge gradients, quintic fade, 16 corners; range +-kPerlin4Bound
  kSimplex,  ///< 4D simplex, 5 corners, (0.5 - d^2)^4 falloff; range +-kSimplex4Bound
};

/// Worst-case |perlin| for Perlin's 12 edge gradients with the quintic fade: the maximum sits
/// near the cell centre (1.0363538 at (0.5, 0.645, 0.519)), slightly above 1.
constexpr double kPerlinBound = 1.0364;

/// Worst-case |perlin4|: 1.5365823 near the cell centre (the 32 gradients have length sqrt(3),
/// so the centre alone gives 1.5). Not rescaled, like 3D Perlin: its rms (0.293) is close to 3D
/// Perlin's (0.270), so swapping 3D for 4D keeps the look.
constexpr double kPerlin4Bound = 1.5366;

/// Simplex output is sum of (0.5 - |d|^2)^4 * (g . d) over the corners times kSimplexScale. The
/// falloff radius^2 is 0.5, not Gustavson's 0.6: 0.5 is exactly the distance^2 from a simplex to
/// the nearest lattice point outside it (in 2D, 3D and 4D), so only the simplex's own corners
/// contribute and the sum over 4 corners equals the sum over the whole lattice: the noise is
/// C^3. With 0.6 the kernels reach past the 4 corners that are summed, so at simplex faces the
/// value jumps (up to ~0.006 with Gustavson's scale 32) and the gradient far more (up to ~0.3):
/// seams in gradient and curl fields. The raw worst case over all
/// gradient choices is 0.01300716 (near u = (0.333, 0.667, 0.5)); the scale is its inverse
/// rounded down, so the range is just inside [-1, 1].
constexpr double kSimplexScale = 76.8;
/// Worst-case |simplex| = 76.8 * 0.01300716 = 0.998934.
constexpr double kSimplexBound = 0.9990;

/// 4D simplex: raw worst case 0.01592922; scale rounded down from its inverse.
constexpr double kSimplex4Scale = 62.7;
/// Worst-case |simplex4| = 62.7 * 0.01592922 = 0.998762.
constexpr double kSimplex4Bound = 0.9988;

/// Largest |u| (in lattice units) the lattice kernels resolve; beyond it u is clamped. 2^52 keeps
/// the double-to-integer split exact; at that distance a double cannot hold a fraction anyway.
constexpr double kMaxLatticeCoord = 4503599627370496.0;  // 2^52
/// Clamp of |u| for simplex noise: skewing adds up to 1.24 |u| (4D), and the skewed coordinate
/// must stay below 2^52 for its split to be exact.
constexpr double kMaxSimplexCoord = 1125899906842624.0;  // 2^50

/// Conservative bound on |noise| for a basis.
double basisBound(Basis basis);
double basisBound(Basis4 basis);
/// Lipschitz constant in noise space: |n(u) - n(v)| <= L |u - v| (Euclidean), the worst case over
/// all hash values. Infinite for kValueCell (it jumps at cell faces). Multiply by the largest
/// |scale| for world space.
double basisLipschitz(Basis basis);
double basisLipschitz(Basis4 basis);
/// True when the basis honours NoiseTransform::period. Simplex lattices are skewed, so an axis
/// period in noise space is not a period of the simplex lattice in general (only multiples of 3
/// in 3D, and then the hash would have to wrap along a skewed lattice vector): simplex is not
/// offered periodic and ignores `period`. Reject the combination at the recipe boundary; for
/// seamless loops in time use 4D noise on a circle instead.
bool basisSupportsPeriod(Basis basis);
bool basisSupportsPeriod(Basis4 basis);
/// Recipe name of a basis ("perlin", "value_linear", "simplex", ...).
std::string_view basisName(Basis basis);
std::string_view basisName(Basis4 basis);  ///< "perlin", "simplex"
/// Parses a basis name; returns false when unknown.
bool parseBasis(std::string_view name, Basis* basis);
bool parseBasis(std::string_view name, Basis4* basis);

/// The affine map from world positions into noise space and the seed of one evaluation.
struct NoiseTransform {
  double scale[3] = {1.0, 1.0, 1.0};
  double offset[3] = {0.0, 0.0, 0.0};
  uint32_t seed = 0;
  /// Lattice period per axis in cells (0 = not periodic). The lattice index is reduced modulo the
  /// period before hashing, so the noise repeats every `period` noise-space units on that axis and
  /// a volume spanning a whole number of periods tiles seamlessly. Inside [0, period) the noise
  /// equals the non-periodic noise. Lattice bases only (see basisSupportsPeriod).
  uint32_t period[3] = {0, 0, 0};
};

/// The same for 4D noise: axis 3 is w (time, or the second loop coordinate).
struct NoiseTransform4 {
  double scale[4] = {1.0, 1.0, 1.0, 1.0};
  double offset[4] = {0.0, 0.0, 0.0, 0.0};
  uint32_t seed = 0;
  uint32_t period[4] = {0, 0, 0, 0};  ///< as NoiseTransform::period; Perlin only
};

/// Evaluates `basis` at n points (x[i], y[i], z[i]) into out[i]. Any n is accepted; batches of
/// 512 are the intended use. NaN coordinates are treated as 0 (documented policy: no NaN out).
void evaluate(Basis basis, const double* x, const double* y, const double* z, size_t n,
              const NoiseTransform& xf, float* out);

/// 512 points in leaf order, index (i << 6) | (j << 3) | k at (axis[0][i], axis[1][j], axis[2][k]):
/// how a bake samples the voxel centres of one 8x8x8 leaf.
struct LeafGrid {
  double axis[3][kBlockDim];
};

/// True, filling *grid, when the 512 points (x[i], y[i], z[i]) form a leaf grid bit for bit.
bool findLeafGrid(const double* x, const double* y, const double* z, LeafGrid* grid);

/// evaluate() at the 512 points of a leaf grid. Perlin takes a fast path that splits and hashes
/// each axis' 8 coordinates once (grid_simd.cpp), bit for bit the same; simplex skews once per
/// leaf (simplex_simd.cpp: the same on every target and as close to the double reference, but
/// not always evaluate()'s bits); other bases expand it.
void evaluate(Basis basis, const LeafGrid& grid, const NoiseTransform& xf, float* out);

/// sum[i] += weight * double(v[i]) for v the evaluate() above: an fBm octave added where it is
/// made, with the bits of adding it afterwards.
void accumulate(Basis basis, const LeafGrid& grid, const NoiseTransform& xf, double weight, double* sum);

/// Evaluates a 4D basis at n points (x[i], y[i], z[i], w[i]). For noise evolving in time pass
/// w[i] = t (all equal). For a seamless loop of T frames put (z, w) on a circle,
/// r * (cos 2 pi f / T, sin 2 pi f / T) at frame f (x, y the point's own coordinates): frame T
/// is frame 0, and r = v T / (2 pi) moves about v lattice units per frame, like w = v f would.
/// NaN coordinates are treated as 0.
void evaluate4(Basis4 basis, const double* x, const double* y, const double* z, const double* w,
               size_t n, const NoiseTransform4& xf, float* out);

/// Value and analytic gradient at n points: value[i] as `evaluate` gives it (bit for bit), and
/// dx/dy/dz[i] = the derivatives of the exact interpolant with respect to noise-space u (multiply
/// by xf.scale[a] for world-space derivatives). Perlin, simplex and value cubic are C^1, so their
/// gradients are continuous; value linear's gradient jumps at cell faces (the one-sided
/// derivative of the cell holding the point), value cell's is 0. Any n; NaN treated as 0.
void evaluateGradient(Basis basis, const double* x, const double* y, const double* z, size_t n,
                      const NoiseTransform& xf, float* value, float* dx, float* dy, float* dz);

/// 4D value and analytic gradient: value[i] as `evaluate4` gives it (bit for bit) and the
/// noise-space derivatives along x, y, z and w (dw: the rate of change in time). Both 4D bases
/// are C^1. For time-evolving curl noise use dx, dy, dz at w = t.
void evaluate4Gradient(Basis4 basis, const double* x, const double* y, const double* z,
                       const double* w, size_t n, const NoiseTransform4& xf, float* value,
                       float* dx, float* dy, float* dz, float* dw);

/// Double-precision scalar reference of the same functions (same lattice values and gradients),
/// for tests and the reference evaluator. Not fast.
double evaluateReference(Basis basis, double x, double y, double z, const NoiseTransform& xf);
double evaluate4Reference(Basis4 basis, double x, double y, double z, double w,
                          const NoiseTransform4& xf);

/// Noise value and its noise-space gradient, from the double reference.
struct NoiseSample {
  double value = 0.0;
  double d[3] = {0.0, 0.0, 0.0};
};
NoiseSample evaluateGradientReference(Basis basis, double x, double y, double z,
                                      const NoiseTransform& xf);
struct NoiseSample4 {
  double value = 0.0;
  double d[4] = {0.0, 0.0, 0.0, 0.0};
};
NoiseSample4 evaluate4GradientReference(Basis4 basis, double x, double y, double z, double w,
                                        const NoiseTransform4& xf);

/// Name of the SIMD target the dispatcher currently selects (e.g. "AVX3", "AVX2", "SSE4").
const char* activeTarget();

/// Caps the dispatcher at the target called `name` (as activeTarget() spells it, any case):
/// better targets are no longer used. For reproducing another machine's bits and for tools
/// that lack wide instructions (valgrind has no AVX-512). False (nothing changed) when this
/// build has no such target or the CPU cannot run it.
bool capTarget(std::string_view name);

}  // namespace vdbake::noise
