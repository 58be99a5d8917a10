// Constants of the simplex lattices, shared by the SIMD kernels and the double reference.
//
// The skew F_D = (sqrt(D + 1) - 1) / D maps noise space onto the cubic lattice whose unit cubes
// split into D! simplices; the unskew G_D = (1 - 1 / sqrt(D + 1)) / D maps back (G = F / (1 + D F)).
// The simplex holding a point is found by ranking its skewed fractions (ties broken by axis order,
// so exactly one simplex is picked even on faces, where both neighbours give the same value).
#pragma once

namespace vdbake::noise {

constexpr double kSkew3 = 1.0 / 3.0;    // (sqrt(4) - 1) / 3
constexpr double kUnskew3 = 1.0 / 6.0;  // (1 - 1 / sqrt(4)) / 3
constexpr double kSkew4 = 0.30901699437494742410;    // (sqrt(5) - 1) / 4
constexpr double kUnskew4 = 0.13819660112501051518;  // (5 - sqrt(5)) / 20

/// Radius^2 of each corner's kernel (0.5 - |d|^2)^4: the largest radius that stays inside the
/// simplex's own corners (see kSimplexScale in noise.h).
constexpr double kSimplexRadius2 = 0.5;

}  // namespace vdbake::noise
