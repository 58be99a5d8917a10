// One evaluation batch: an 8x8x8 block of voxels, the size of a VDB leaf node.
#pragma once

#include <cstddef>

#include "noise/block_size.h"
#include "noise/precision.h"

namespace vdbake::field {

// One batch is one leaf (noise/block_size.h owns the numbers; bake checks them against OpenVDB).
constexpr int kBlockDim = noise::kBlockDim;
constexpr size_t kBlockSize = noise::kBlockSize;

/// World positions of one block in VDB leaf order: index = (i << 6) | (j << 3) | k for the
/// voxel at (i, j, k) inside the leaf, so z varies fastest. Positions stay double so textures
/// far from the origin keep their precision. Only positions: what else a block is evaluated
/// with is EvalSettings, passed beside it.
struct BlockPositions {
  alignas(64) double x[kBlockSize];
  alignas(64) double y[kBlockSize];
  alignas(64) double z[kBlockSize];
};

/// Everything a block is evaluated with that is not a position. It travels beside the
/// positions as a const reference through every evaluation (Program::evaluate, evaluateField,
/// BlockContext), so a node that samples a field at positions of its own (a warp, a flame)
/// hands on the settings of the block that asked: there is nothing to copy and forget.
struct EvalSettings {
  double time = 0.0;  ///< seconds; 0 for still bakes
  /// Band limit: the spacing (world units) of the samples the block stands for; fractals drop
  /// the octaves finer than it can hold. 0: no band limit, every octave.
  double bandLimitSpacing = 0.0;
  /// Evaluation precision of every noise kernel the block's nodes call (noise/precision.h).
  noise::Precision precision = noise::Precision::kFloat;
};

/// What a node sees while it evaluates one block: the positions, the settings they are
/// evaluated with and the outputs of the fields the program evaluated before it (a node may
/// read only its declared dependencies).
class BlockContext {
 public:
  BlockContext(const BlockPositions& positions, const EvalSettings& settings, const double* const* fields)
      : mPositions(positions), mSettings(settings), mFields(fields) {}
  const BlockPositions& positions() const { return mPositions; }
  const EvalSettings& settings() const { return mSettings; }
  /// Output buffer (kBlockSize values) of the field with this program index.
  const double* field(int index) const { return mFields[index]; }

 private:
  const BlockPositions& mPositions;
  const EvalSettings& mSettings;
  const double* const* mFields;
};

}  // namespace vdbake::field
