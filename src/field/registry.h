// One registry of node kinds: name, parameters (type, default, range, doc), factory. The recipe
// parser, `vdbake list`, error messages and the benchmarks all read this table.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "field/expr_node.h"
#include "field/node.h"
#include "field/params.h"

namespace vdbake::field {

/// What a factory may use besides its parameters.
struct BuildContext {
  uint32_t recipeSeed = 0;
  FieldLookup lookup;  ///< for kinds that reference other fields (expr)
};

using NodeFactory = std::function<FieldNodePtr(const ParamValues&, const BuildContext&)>;

struct NodeKind {
  std::string name;
  std::string doc;
  std::string range;  ///< documented output range, e.g. "[-1.0364, 1.0364]"
  std::vector<ParamSpec> params;
  NodeFactory factory;

  const ParamSpec* findParam(const std::string& param) const;
};

/// All node kinds, in a stable order.
const std::vector<NodeKind>& registry();
/// The kind with this name, or nullptr.
const NodeKind* findKind(const std::string& name);
/// Names of all kinds (for did-you-mean).
std::vector<std::string> kindNames();

// Registration hooks, one per family file.
void registerPatternKinds(std::vector<NodeKind>& kinds);
void registerNoiseKinds(std::vector<NodeKind>& kinds);
void registerCellularKinds(std::vector<NodeKind>& kinds);
void registerWarpKinds(std::vector<NodeKind>& kinds);
void registerFlameKinds(std::vector<NodeKind>& kinds);
void registerVectorKinds(std::vector<NodeKind>& kinds);
void registerShapeKinds(std::vector<NodeKind>& kinds);

}  // namespace vdbake::field
