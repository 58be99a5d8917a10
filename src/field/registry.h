// One registry of node kinds: name, parameters (type, default, range, doc), factory. The recipe
// parser, `vdbake list`, error messages and the benchmarks all read this table.
#pragma once

#include <array>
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
  /// Directory that relative file parameters are resolved against: the recipe file's ("" is
  /// the working directory).
  std::string baseDir;
  /// The recipe's sampling, for kinds that resample data of their own (a mesh's distance
  /// field): voxel size (0: unknown) and the domain minimum (voxel centres at min + (i + 1/2) v).
  double voxelSize = 0;
  std::array<double, 3> domainMin = {0, 0, 0};
  /// Told of every file a factory reads, so the recipe hash covers the file's contents and a
  /// changed input means a new bake. May be empty.
  std::function<void(const std::string& path)> readsFile;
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

/// A family of kinds: appends its kinds to the list.
using KindFamily = void (*)(std::vector<NodeKind>&);
/// Adds a family the field library cannot hold itself (the OpenVDB-backed masks of src/scene,
/// which would drag OpenVDB headers into this library). Call at startup, before the first
/// registry() call: registering a family again is a no-op; a new family once the registry
/// exists, or a kind whose name is taken, throws std::logic_error (a programming error).
void addKindFamily(KindFamily family);

// Registration hooks, one per family file.
void registerPatternKinds(std::vector<NodeKind>& kinds);
void registerNoiseKinds(std::vector<NodeKind>& kinds);
void registerCellularKinds(std::vector<NodeKind>& kinds);
void registerWarpKinds(std::vector<NodeKind>& kinds);
void registerFlameKinds(std::vector<NodeKind>& kinds);
void registerVectorKinds(std::vector<NodeKind>& kinds);
void registerShapeKinds(std::vector<NodeKind>& kinds);

}  // namespace vdbake::field
