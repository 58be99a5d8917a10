// sin over a batch of doubles, in the kernels' SIMD width, for the patterns built on a sine
// (marble, wood, stripes). Profile (perf, bench_nodes node/marble and node/wood, AMD EPYC): the
// per-voxel libm sin was a quarter to a third of their time at every width, so AVX2 and AVX3
// barely beat SSE4 on them.
//
// The same operations on every Highway target (explicit multiplies and adds, no FMA), so the
// bits do not depend on the CPU. |x| < 2^18 (every pattern argument of a domain near the origin)
// goes through fdlibm's medium-range reduction by pi/2 in three parts and its sin and cos kernels;
// a tiny, huge or non-finite argument takes libm's std::sin, so far-away domains keep libm's
// exact large-argument reduction. The result is within 1 ulp of glibc's (nearly correctly
// rounded) std::sin and equal to it on 7 arguments in 8 (tests/sine_test.cpp, every target); a
// float voxel almost never keeps that last bit of a double.
#pragma once

#include <cstddef>

namespace vdbake::noise {

/// v[i] = sin(v[i]) for i < n.
void sinInPlace(double* v, size_t n);

}  // namespace vdbake::noise
