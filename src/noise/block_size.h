// The size of one evaluation batch: an 8x8x8 block of points, one OpenVDB leaf. Every room
// derives its batch sizes from these (field/block.h, the SIMD chunks and scratch buffers of
// this room); bake checks them against FloatTree's node dimensions with static_assert. They
// live here, in the lowest room that needs them: the kernels size their stack scratch by them.
#pragma once

#include <cstddef>

namespace vdbake::noise {

/// Points along each axis of a block (a leaf's DIM).
constexpr int kBlockDim = 8;
/// Points in a block: the points per kernel call and per scratch chunk.
constexpr size_t kBlockSize = size_t{kBlockDim} * kBlockDim * kBlockDim;

}  // namespace vdbake::noise
