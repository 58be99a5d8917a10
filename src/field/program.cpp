#include "field/program.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace vdbake::field {

namespace {

/// Dependency-ordered evaluation lists, with cycle detection over direct and remote edges.
class Orderer {
 public:
  explicit Orderer(const std::vector<FieldNodePtr>& nodes) : mNodes(nodes), mMark(nodes.size(), Mark::kWhite) {}

  /// Throws CycleError if any cycle exists (through direct or remote dependencies).
  void checkCycles() {
    for (int i = 0; i < static_cast<int>(mNodes.size()); ++i) visit(i, true, nullptr);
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
  // Grey marks the current path, so meeting a grey node again closes a cycle.
  void visit(int i, bool remote, std::vector<int>* out) {
    if (mMark[i] == Mark::kBlack) return;
    if (mMark[i] == Mark::kGrey) {
      std::vector<int> cycle(std::find(mPath.begin(), mPath.end(), i), mPath.end());
      cycle.push_back(i);
      throw CycleError(std::move(cycle));
    }
    mMark[i] = Mark::kGrey;
    mPath.push_back(i);
    for (int d : mNodes[i]->dependencies()) visit(d, remote, out);
    if (remote)
      for (int d : mNodes[i]->remoteDependencies()) visit(d, remote, out);
    mPath.pop_back();
    mMark[i] = Mark::kBlack;
    if (out) out->push_back(i);
  }

  const std::vector<FieldNodePtr>& mNodes;
  std::vector<Mark> mMark;
  std::vector<int> mPath;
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
  orderer.checkCycles();
  mOrder = orderer.order(outputs);
  for (int i = 0; i < static_cast<int>(mNodes.size()); ++i) mRootOrder.push_back(orderer.order({i}));
  for (auto& n : mNodes) n->link(*this);
}

const double* const* Program::evaluate(const BlockPositions& positions, ProgramScratch& scratch) const {
  prepare(scratch, mNodes.size());
  const BlockContext ctx(positions, scratch.pointers.data());
  for (int i : mOrder) {
    double* out = &scratch.buffers[i * kBlockSize];
    mNodes[i]->evaluate(ctx, out);
    sanitize(out, scratch.nonFinite);
  }
  return scratch.pointers.data();
}

void Program::evaluateField(int root, const BlockPositions& positions, ProgramScratch& scratch,
                            double* out) const {
  prepare(scratch, mNodes.size());
  const BlockContext ctx(positions, scratch.pointers.data());
  for (int i : mRootOrder[root]) {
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

double Program::sampleCost(double bandLimitSpacing) const {
  double sum = 0.0;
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
  return boundsInOrder(mNodes, mRootOrder[root], box)[root];
}

}  // namespace vdbake::field
