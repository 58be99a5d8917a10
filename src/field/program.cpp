#include "field/program.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "field/kernel_costs.h"

namespace vdbake::field {

namespace {

/// Dependency-ordered evaluation lists, with cycle detection over direct and remote edges. The
/// depth-first search keeps its own stack: a chain of 10,000 fields, each reading the last, is
/// a path 10,000 deep.
class Orderer {
 public:
  explicit Orderer(const std::vector<FieldNodePtr>& nodes) : mNodes(nodes), mMark(nodes.size(), Mark::kWhite) {}

  /// Throws CycleError if any cycle exists (through direct or remote dependencies). Returns
  /// every field, each after everything it reads directly or remotely.
  std::vector<int> checkCycles() {
    std::vector<int> out;
    for (int i = 0; i < static_cast<int>(mNodes.size()); ++i) visit(i, true, &out);
    return out;
  }
  /// The roots and their direct dependencies, each after what it reads.
  std::vector<int> order(const std::vector<int>& roots) {
    std::fill(mMark.begin(), mMark.end(), Mark::kWhite);
    std::vector<int> out;
    for (int r : roots) visit(r, false, &out);
    return out;
  }

 private:
  enum class Mark { kWhite, kGrey, kBlack };
  struct Frame {
    int node;
    size_t next;  ///< index of the next dependency to visit (direct ones, then remote ones)
  };

  // Grey marks the current path (the stack), so meeting a grey node again closes a cycle.
  void visit(int start, bool remote, std::vector<int>* out) {
    if (mMark[start] != Mark::kWhite) return;
    mMark[start] = Mark::kGrey;
    mStack.push_back({start, 0});
    while (!mStack.empty()) {
      Frame& top = mStack.back();
      const std::vector<int>& direct = mNodes[top.node]->dependencies();
      const std::vector<int>& far = mNodes[top.node]->remoteDependencies();
      if (top.next == direct.size() + (remote ? far.size() : 0)) {
        mMark[top.node] = Mark::kBlack;
        out->push_back(top.node);
        mStack.pop_back();
        continue;
      }
      const int d = top.next < direct.size() ? direct[top.next] : far[top.next - direct.size()];
      ++top.next;
      if (mMark[d] == Mark::kBlack) continue;
      if (mMark[d] == Mark::kGrey) {
        const auto from = std::find_if(mStack.begin(), mStack.end(), [d](const Frame& f) { return f.node == d; });
        std::vector<int> cycle;
        for (auto f = from; f != mStack.end(); ++f) cycle.push_back(f->node);
        cycle.push_back(d);
        mStack.clear();
        throw CycleError(std::move(cycle));
      }
      mMark[d] = Mark::kGrey;
      mStack.push_back({d, 0});  // `top` is not used past this point
    }
  }

  const std::vector<FieldNodePtr>& mNodes;
  std::vector<Mark> mMark;
  std::vector<Frame> mStack;
};

/// NaN/Inf -> 0, counted.
void sanitize(double* v, uint64_t& count) {
  for (size_t i = 0; i < kBlockSize; ++i)
    if (!std::isfinite(v[i])) {
      v[i] = 0.0;
      ++count;
    }
}

void prepare(ProgramScratch& scratch, size_t fields) {
  if (scratch.buffers.size() == fields * kBlockSize) return;
  scratch.buffers.assign(fields * kBlockSize, 0.0);
  scratch.pointers.resize(fields);
  for (size_t i = 0; i < fields; ++i) scratch.pointers[i] = &scratch.buffers[i * kBlockSize];
}

}  // namespace

Program::Program(std::vector<std::string> names, std::vector<FieldNodePtr> nodes, std::vector<int> outputs)
    : mNames(std::move(names)), mNodes(std::move(nodes)) {
  // Every field is checked for cycles (a cycle is a recipe error even where no grid reads it),
  // but only those the outputs reach are evaluated.
  Orderer orderer(mNodes);
  const std::vector<int> all = orderer.checkCycles();
  mOrder = orderer.order(outputs);
  // Only the fields some node samples elsewhere are evaluated on their own; an order for each
  // of them (not for every field) keeps long chains linear.
  mRootOrder.resize(mNodes.size());
  for (const auto& n : mNodes)
    for (int r : n->remoteDependencies())
      if (mRootOrder[r].empty()) mRootOrder[r] = orderer.order({r});
  // Remote nesting: dependencies come first in `all`, so one pass finds each field's depth.
  std::vector<size_t> nesting(mNodes.size(), 0);
  for (int i : all) {
    for (int d : mNodes[i]->dependencies()) nesting[i] = std::max(nesting[i], nesting[d]);
    for (int d : mNodes[i]->remoteDependencies()) nesting[i] = std::max(nesting[i], nesting[d] + 1);
    if (nesting[i] > mRemoteNesting) {
      mRemoteNesting = nesting[i];
      mDeepestRemoteField = i;
    }
  }
  for (auto& n : mNodes) n->link(*this);
}

std::vector<int> Program::rootOrder(int root) const { return Orderer(mNodes).order({root}); }

const double* const* Program::evaluate(const BlockPositions& positions, const EvalSettings& settings,
                                       ProgramScratch& scratch) const {
  prepare(scratch, mNodes.size());
  const BlockContext ctx(positions, settings, scratch.pointers.data());
  for (int i : mOrder) {
    double* out = &scratch.buffers[i * kBlockSize];
    mNodes[i]->evaluate(ctx, out);
    sanitize(out, scratch.nonFinite);
  }
  return scratch.pointers.data();
}

void Program::evaluateField(int root, const BlockPositions& positions, const EvalSettings& settings,
                            ProgramScratch& scratch, double* out) const {
  prepare(scratch, mNodes.size());
  const BlockContext ctx(positions, settings, scratch.pointers.data());
  const std::vector<int> computed = mRootOrder[root].empty() ? rootOrder(root) : std::vector<int>();
  for (int i : mRootOrder[root].empty() ? computed : mRootOrder[root]) {
    double* buffer = i == root ? out : &scratch.buffers[i * kBlockSize];
    mNodes[i]->evaluate(ctx, buffer);
    sanitize(buffer, scratch.nonFinite);
  }
}

namespace {

std::vector<Interval> boundsInOrder(const std::vector<FieldNodePtr>& nodes, const std::vector<int>& order,
                                    const BoundsContext& box) {
  std::vector<Interval> out(nodes.size(), Interval::everything());
  BoundsContext ctx = box;
  ctx.fields = out.data();
  for (int i : order) out[i] = nodes[i]->bounds(ctx);
  return out;
}

}  // namespace

double FieldNode::cost(double) const { return kernel_cost::kPatternNode; }

double Program::sampleCost(double bandLimitSpacing) const {
  double sum = kernel_cost::kSampleOverhead;  // a sample's positions, buffers and grid values
  for (int i : mOrder) sum += mNodes[i]->cost(bandLimitSpacing);
  return sum;
}

double Program::fieldCost(int root, double bandLimitSpacing) const {
  double sum = 0.0;
  for (int i : mRootOrder[root]) sum += mNodes[i]->cost(bandLimitSpacing);
  return sum;
}

std::vector<Interval> Program::bounds(const BoundsContext& box) const { return boundsInOrder(mNodes, mOrder, box); }

Interval Program::fieldBounds(int root, const BoundsContext& box) const {
  return boundsInOrder(mNodes, mRootOrder[root].empty() ? rootOrder(root) : mRootOrder[root], box)[root];
}

}  // namespace vdbake::field

