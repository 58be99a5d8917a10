// A field: a pure function of position (and time), evaluated one block at a time.
#pragma once

#include <memory>
#include <vector>

#include "field/block.h"
#include "field/interval.h"

namespace vdbake::field {

class Program;

/// An axis-aligned world box (and a moment) over which a node bounds its output.
struct BoundsContext {
  double lo[3];
  double hi[3];
  double time = 0;
  double bandLimitSpacing = 0;  ///< as EvalSettings::bandLimitSpacing for the samples in the box
  /// Intervals of the fields this node depends on over the same box, by program index.
  const Interval* fields = nullptr;
  /// Spend more for a tighter interval (fBm: its low octaves from a lattice of values in the
  /// box, about 1-4 us more). The planner asks only where the cheap bound left a box undecided.
  bool tight = false;
};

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
  /// A conservative interval holding every value the node takes inside the box: no sample in
  /// the box may fall outside it (tests check this). The default knows nothing.
  virtual Interval bounds(const BoundsContext&) const { return Interval::everything(); }
  /// Modelled cost of one sample, in Perlin-octave units (one 3D Perlin evaluation = 1), with
  /// the band limit at `bandLimitSpacing` (0: none). A fixed model, never a timing: the
  /// accuracy-on-demand chooser (bake/cost_model.h) ranks settings by it, so it must not depend
  /// on the machine. The default is a node doing a few arithmetic operations per sample
  /// (kernel_cost::kPatternNode, field/kernel_costs.h: defined out of line, so a re-fit of the
  /// constants rebuilds only the files that use them).
  virtual double cost(double bandLimitSpacing) const;

 protected:
  std::vector<int> mDependencies;
  std::vector<int> mRemoteDependencies;
};

using FieldNodePtr = std::unique_ptr<FieldNode>;

}  // namespace vdbake::field
