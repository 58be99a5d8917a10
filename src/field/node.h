// A field: a pure function of position (and time), evaluated one block at a time.
#pragma once

#include <memory>
#include <vector>

#include "field/block.h"

namespace vdbake::field {

class Program;

class FieldNode {
 public:
  virtual ~FieldNode() = default;
  /// Evaluates the field on one block into out[kBlockSize]. Must be thread-safe: the baker calls
  /// it concurrently on different blocks of the same node.
  virtual void evaluate(const BlockContext& ctx, double* out) const = 0;
  /// Program indices of the fields this node reads through BlockContext::field().
  const std::vector<int>& dependencies() const { return mDependencies; }
  /// Fields this node evaluates at positions of its own through Program::evaluateField (a
  /// domain warp samples its source elsewhere); they count for cycles, not for the block order.
  const std::vector<int>& remoteDependencies() const { return mRemoteDependencies; }
  /// Called once, when the Program holding every node exists (and stays where it is).
  virtual void link(const Program&) {}

 protected:
  std::vector<int> mDependencies;
  std::vector<int> mRemoteDependencies;
};

using FieldNodePtr = std::unique_ptr<FieldNode>;

}  // namespace vdbake::field
