// Float to IEEE 754 half conversion for the .vdb writer's --half grids, on every Highway target.
// It gives the bits Imath's half(float) gives (OpenVDB's io::HalfWriter converts with it):
// round to nearest even, overflow to infinity, float subnormals to signed zero, NaN kept a NaN
// with the top mantissa bits. Profile (perf, fbm8 256³ --half, AMD EPYC): Imath's scalar
// conversion and the vector it fills were a quarter of the uncompressed write.
// It lives in the noise room because that room holds the Highway targets and their cap.
#pragma once

#include <cstddef>
#include <cstdint>

namespace vdbake::noise {

/// out[i] = the half bits of in[i], for i < n.
void floatToHalf(const float* in, uint16_t* out, size_t n);

}  // namespace vdbake::noise
