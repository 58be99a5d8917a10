// A field: a pure function of position (and time), evaluated one block at a time.
#pragma once

#include <memory>
#include <vector>

#include "field/block.h"

namespace vdbake::field {

class FieldNode {
 public:
  virtual ~FieldNode() = default;
  /// Evaluates the field on one block into out[kBlockSize]. Must be thread-safe: the baker calls
  /// it concurrently on different blocks of the same node.
  virtual void evaluate(const BlockContext& ctx, double* out) const = 0;
  /// Program indices of the fields this node reads through BlockContext::field().
  const std::vector<int>& dependencies() const { return mDependencies; }

 protected:
  std::vector<int> mDependencies;
};

using FieldNodePtr = std::unique_ptr<FieldNode>;

}  // namespace vdbake::field
