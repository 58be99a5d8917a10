#include "field/program.h"

#include <algorithm>
#include <functional>

namespace vdbake::field {

Program::Program(std::vector<std::string> names, std::vector<FieldNodePtr> nodes,
                 std::vector<int> outputs)
    : mNames(std::move(names)), mNodes(std::move(nodes)) {
  // Depth-first post-order from the outputs; grey marks the current path, so meeting a grey
  // node again is a cycle.
  enum class Mark { kWhite, kGrey, kBlack };
  std::vector<Mark> mark(mNodes.size(), Mark::kWhite);
  std::vector<int> path;
  std::function<void(int)> visit = [&](int i) {
    if (mark[i] == Mark::kBlack) return;
    if (mark[i] == Mark::kGrey) {
      std::vector<int> cycle(std::find(path.begin(), path.end(), i), path.end());
      cycle.push_back(i);
      throw CycleError(std::move(cycle));
    }
    mark[i] = Mark::kGrey;
    path.push_back(i);
    for (int d : mNodes[i]->dependencies()) visit(d);
    path.pop_back();
    mark[i] = Mark::kBlack;
    mOrder.push_back(i);
  };
  // Every field is checked for cycles (a cycle is a recipe error even where no grid reads it),
  // but only those the outputs reach are evaluated.
  std::vector<int> reached;
  for (int o : outputs) visit(o);
  reached.swap(mOrder);
  for (int i = 0; i < static_cast<int>(mNodes.size()); ++i) visit(i);
  mOrder.swap(reached);
}

const double* const* Program::evaluate(const BlockPositions& positions,
                                       ProgramScratch& scratch) const {
  if (scratch.buffers.size() != mNodes.size() * kBlockSize) {
    scratch.buffers.assign(mNodes.size() * kBlockSize, 0.0);
    scratch.pointers.resize(mNodes.size());
    for (size_t i = 0; i < mNodes.size(); ++i) scratch.pointers[i] = &scratch.buffers[i * kBlockSize];
  }
  const BlockContext ctx(positions, scratch.pointers.data());
  for (int i : mOrder) mNodes[i]->evaluate(ctx, &scratch.buffers[i * kBlockSize]);
  return scratch.pointers.data();
}

}  // namespace vdbake::field
