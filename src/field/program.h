// The compiled field graph: nodes in dependency order, evaluated block by block.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "field/node.h"

namespace vdbake::field {

/// Per-thread scratch: one output buffer per field.
struct ProgramScratch {
  std::vector<double> buffers;
  std::vector<const double*> pointers;
  uint64_t nonFinite = 0;  ///< field values that came out NaN or infinite (and became 0)
};

class Program {
 public:
  /// `nodes[i]` is the field with index i (as FieldLookup resolved it), `names[i]` its name.
  /// `outputs` are the indices the grids read; only fields they reach are evaluated.
  /// Throws CycleError when dependencies form a cycle anywhere among the nodes.
  Program(std::vector<std::string> names, std::vector<FieldNodePtr> nodes, std::vector<int> outputs);
  Program(const Program&) = delete;  // nodes keep a pointer to their Program
  Program& operator=(const Program&) = delete;

  size_t fieldCount() const { return mNodes.size(); }
  const std::string& name(int index) const { return mNames[index]; }

  /// Evaluates every needed field on one block. Returns the buffers indexed by field index;
  /// valid until the next call with the same scratch. Policy: a NaN or infinite value a node
  /// produces becomes 0 before any other node reads it (and is counted), so the bounds, which
  /// promise 0 for such values, hold for every reader, not only for grids.
  const double* const* evaluate(const BlockPositions& positions, const EvalSettings& settings,
                                ProgramScratch& scratch) const;

  /// Evaluates field `root` and what it reads at `positions` with `settings` (a resampling node
  /// passes on its own block's) into out[kBlockSize], using `scratch` for the intermediate fields. For nodes that sample another field elsewhere (their
  /// remoteDependencies() have their order ready; for other roots it is found on each call).
  void evaluateField(int root, const BlockPositions& positions, const EvalSettings& settings,
                     ProgramScratch& scratch, double* out) const;

  /// Conservative intervals of every needed field over a world box at `time`, by field index
  /// (fields not needed stay everything()).
  std::vector<Interval> bounds(const BoundsContext& box) const;
  /// The interval of field `root` over a box (for nodes that sample another field elsewhere;
  /// other roots as for evaluateField).
  Interval fieldBounds(int root, const BoundsContext& box) const;
  /// Modelled cost of one sample of every needed field (FieldNode::cost summed).
  double sampleCost(double bandLimitSpacing) const;
  /// Modelled cost of one sample of field `root` and what it reads (for nodes that sample
  /// another field elsewhere).
  double fieldCost(int root, double bandLimitSpacing) const;

  /// The most remote dependencies along one chain of fields (a warp of a warp of a field is 2):
  /// how deeply evaluate() and bounds() recurse through evaluateField(). 0 without remote ones.
  size_t remoteNesting() const { return mRemoteNesting; }
  /// A field where remoteNesting() is reached (-1 when it is 0), for the error that refuses it.
  int deepestRemoteField() const { return mDeepestRemoteField; }

 private:
  std::vector<int> rootOrder(int root) const;  ///< `root` after what it reads directly

  std::vector<std::string> mNames;
  std::vector<FieldNodePtr> mNodes;
  std::vector<int> mOrder;                  ///< needed fields, each after its dependencies
  /// Per field sampled remotely: it and its direct dependencies, in order (else empty: an order
  /// for every field would be quadratic in a long chain).
  std::vector<std::vector<int>> mRootOrder;
  size_t mRemoteNesting = 0;
  int mDeepestRemoteField = -1;
};

/// A dependency cycle; `cycle` lists field indices along it, first repeated at the end.
struct CycleError : std::runtime_error {
  std::vector<int> cycle;
  explicit CycleError(std::vector<int> c)
      : std::runtime_error("dependency cycle between fields"), cycle(std::move(c)) {}
};

}  // namespace vdbake::field
