// Worley (cellular) noise: distances to the nearest feature points of a jittered lattice, exact
// for every jitter in [0, 1], every metric and F1..F4, at any distance from the origin.
//
// Lattice and hashing. Noise space is u = p * scale + offset (NoiseTransform, as for the lattice
// kernels). Each cell c (a 64-bit integer per axis, wrapped into [0, period) on periodic axes)
// holds one feature point
//     feature_a = c_a + 0.5 + jitter * (r_a - 0.5),   r_a in [0, 1) from the cell's hash,
// so it lies in the jitter box [c + 0.5 - jitter/2, c + 0.5 + jitter/2] of side `jitter`. The
// cell hash is the lattice-noise corner hash of hash.h, h = mix32(mixSeed(seed) ^ axisKey(x) ^
// axisKey(y) ^ axisKey(z)), plus h2 = mix32(h ^ kWorleyJitterSalt); the fractions take 21 bits
// each: r_x = (h >> 11), r_y = (h2 >> 11), r_z = ((h & 0x7ff) << 10 | (h2 & 0x3ff)), all * 2^-21.
// Positions are split into the int64 cell and a fraction in double before any float work.
//
// Exact search. The kernels search the 3x3x3 cells around the query, then prove or extend: every
// cell outside the searched cube of radius r has, on some axis, an offset of at least
//     L_r = r + 0.5 - jitter/2 + min over axes a of min(f_a, 1 - f_a)   (f the cell fraction),
// and every supported metric is at least the largest single-axis offset (Chebyshev), so when the
// k-th distance found is <= L_r no unsearched feature can enter F1..Fk. Otherwise the shell of
// radius r + 1 is searched (cells whose jitter box is provably too far are skipped) and the test
// repeats. Since Fk <= B_k (below), the search radius never exceeds ceil(B_k + jitter/2 - 0.5).
// A 3x3x3 search alone is provably exact only when B_k <= 1.5 - jitter/2: euclidean F1 needs
// jitter <= (3 - sqrt 3) / (1 + sqrt 3) = 0.4641, manhattan F1 needs jitter = 0.
//
// Output bounds (sup over all points and hashes; derived, and checked by a dense search in the
// tests). Let a = (1 + j)/2, b = j/2, c = 1 + j/2 for jitter j and N(x, y, z) the metric's norm:
//     B1 = N(a, a, a)                       (at a lattice vertex, all 8 features in far corners)
//     B2 = max(B1, N(c, b, b))              (N(c, b, b): at a cell centre, the 6 face cells)
//     B3 = B4 = max(B1, N(c, a, b))         (N(c, a, b): at a face centre)
// euclidean: B1 = sqrt(3)(1 + j)/2, B2 = max(B1, sqrt(c^2 + 2b^2)), B3 = max(B1, sqrt(a^2+b^2+c^2))
//            (j = 1: 1.7321, 1.7321, 1.8708; j = 0: 0.8660, 1, 1.1180)
// manhattan: B1..B4 = 1.5 (1 + j)            chebyshev: B1 = (1 + j)/2, B2..B4 = 1 + j/2
// minkowski p: N(x, y, z) = (x^p + y^p + z^p)^(1/p), B1 = 3^(1/p) (1 + j)/2.
// All distances are >= 0; squared outputs are bounded by B_k^2.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "noise/noise.h"

namespace vdbake::noise {

enum class WorleyMetric : uint8_t {
  kEuclidean,  ///< sqrt(dx^2 + dy^2 + dz^2); round cells
  kManhattan,  ///< |dx| + |dy| + |dz|; diamond-like cells
  kChebyshev,  ///< max(|dx|, |dy|, |dz|); boxy cells
  kMinkowski,  ///< (|dx|^p + |dy|^p + |dz|^p)^(1/p), p = minkowskiP; scalar path (slower)
};

enum class WorleyOutput : uint8_t {
  kF1,           ///< distance to the nearest feature, [0, B1]
  kF2,           ///< second nearest, [0, B2]
  kF3,           ///< [0, B3]
  kF4,           ///< [0, B4]
  kF2MinusF1,    ///< F2 - F1: zero on cell borders, [0, B2]
  kCombination,  ///< bias + sum_k weights[k] * F(k+1); interval arithmetic on [0, B_k]
  kCellId,       ///< hash of the nearest feature's cell mapped to [0, 1): a flat random per cell
  kCellValue,    ///< an independent hash of that cell mapped to [-1, 1) (value-noise style)
};

/// Smallest Minkowski exponent accepted. Below 1 the unit ball is a star along the axes and the
/// exact search must reach up to B_k cells away (B1 = 3^(1/p) (1 + j)/2: 9 at p = 0.5, 81 at
/// p = 0.25). Measured on one core: p = 3 1.7 M samples/s, p = 0.5 0.74 M/s, p = 0.25 0.07 M/s;
/// this floor keeps the cost bounded.
constexpr double kMinMinkowskiP = 0.5;
/// Largest exponent: |d|^p must stay in double range for every offset the search visits.
constexpr double kMaxMinkowskiP = 32.0;

/// Salts of the secondary hashes (arbitrary odd-looking constants with mixed bits).
constexpr uint32_t kWorleyJitterSalt = 0x68e31da4u;
constexpr uint32_t kWorleyIdSalt = 0xb5297a4du;
constexpr uint32_t kWorleyValueSalt = 0x1b56c4e9u;

struct WorleyParams {
  WorleyMetric metric = WorleyMetric::kEuclidean;
  double minkowskiP = 3.0;  ///< in [kMinMinkowskiP, kMaxMinkowskiP]; only for kMinkowski
  double jitter = 1.0;      ///< in [0, 1]: 0 is a regular grid of cell centres
  bool squared = false;     ///< distances squared (cheaper for euclidean; softer falloff)
  WorleyOutput output = WorleyOutput::kF1;
  double weights[4] = {1.0, 0.0, 0.0, 0.0};  ///< kCombination: weights of F1..F4
  double bias = 0.0;                          ///< kCombination: added constant (1 - F1: {-1}, 1)
  /// Whole cells per axis after which the pattern repeats (in noise space u); 0 = not periodic.
  int64_t period[3] = {0, 0, 0};
  /// Optional step applied last: 0 below `stepAt`, 1 above; with stepWidth > 0 a smoothstep over
  /// [stepAt - stepWidth/2, stepAt + stepWidth/2] (anti-aliased "thresholded F1/F2-F1" looks).
  bool step = false;
  double stepAt = 0.1;
  double stepWidth = 0.0;
};

/// Evaluates Worley noise at n points (x[i], y[i], z[i]) into out[i] — the same shape as
/// noise::evaluate, so it can serve as a fractal basis. Any n; 512 (one VDB leaf) is the intended
/// batch. NaN coordinates are treated as 0, infinities clamp to +-kMaxLatticeCoord. Parameters
/// must be valid (see WorleyParams); no heap allocation per call.
void evaluateWorley(const WorleyParams& params, const double* x, const double* y, const double* z,
                    size_t n, const NoiseTransform& xf, float* out);

/// The same function for one point, searched and combined in double (scalar, not fast): the
/// reference the float kernels are compared with.
double evaluateWorleyReference(const WorleyParams& params, double x, double y, double z,
                               const NoiseTransform& xf);

/// B_k (k = 1..4) above: the supremum of the plain k-th nearest distance.
double worleyDistanceBound(WorleyMetric metric, double minkowskiP, double jitter, int k);

/// Conservative [lo, hi] of evaluateWorley's output for these parameters.
struct WorleyRange {
  double lo, hi;
};
WorleyRange worleyOutputRange(const WorleyParams& params);

/// How many nearest distances the output needs (1..4).
int worleyNeededK(const WorleyParams& params);

std::string_view worleyMetricName(WorleyMetric metric);
bool parseWorleyMetric(std::string_view name, WorleyMetric* metric);
std::string_view worleyOutputName(WorleyOutput output);
bool parseWorleyOutput(std::string_view name, WorleyOutput* output);

namespace detail {

/// Number of points the SIMD stage handles per call (one leaf).
constexpr size_t kWorleyChunk = kBlockSize;

/// SIMD stage (worley_simd.cpp): evaluates n <= kWorleyChunk points (n a multiple of 16) with the
/// 3x3x3 search for the euclidean, manhattan and chebyshev metrics, writing out[i], and sets
/// needsWideSearch[i] = 1 where the 3x3x3 result is not proven exact (those lanes must be redone
/// by the scalar exact search, which gives identical bits elsewhere).
void worleySimdChunk(const WorleyParams& params, const double* const pos[3], size_t n,
                     const NoiseTransform& xf, float* out, uint8_t* needsWideSearch);

/// The scalar exact search for every point (float, or double for Minkowski): what
/// evaluateWorley computes without the SIMD stage. For tests and benchmarks.
void worleyScalar(const WorleyParams& params, const double* x, const double* y, const double* z,
                  size_t n, const NoiseTransform& xf, float* out);

/// Name of the SIMD target the Worley dispatcher currently selects.
const char* worleyActiveTarget();

}  // namespace detail
}  // namespace vdbake::noise
