#include "field/registry.h"

#include <algorithm>
#include <stdexcept>

#include "field/param_builders.h"

namespace vdbake::field {

const char* paramTypeName(ParamType type) {
  switch (type) {
    case ParamType::kFloat: return "float";
    case ParamType::kInt: return "int";
    case ParamType::kBool: return "bool";
    case ParamType::kChoice: return "choice";
    case ParamType::kVec3: return "vec3";
    case ParamType::kString: return "string";
  }
  return "?";
}

const ParamSpec* NodeKind::findParam(const std::string& param) const {
  for (const auto& p : params)
    if (p.name == param) return &p;
  return nullptr;
}

namespace {

void registerExprKind(std::vector<NodeKind>& kinds) {
  NodeKind k;
  k.name = "expr";
  k.doc = "Arithmetic over coordinates (x y z r t p) and other fields by name.";
  k.range = "any (non-finite results become 0 in grids)";
  k.params.push_back(requiredStringParam("expr", "the expression, e.g. \"(1 + sin(8*x + turb/0.2)) / 2\""));
  k.factory = [](const ParamValues& v, const BuildContext& ctx) {
    return compileExpr(v.string("expr"), ctx.lookup);
  };
  kinds.push_back(std::move(k));
}

/// Families added by other libraries, and whether registry() has been built from them.
struct ExtraFamilies {
  std::vector<KindFamily> families;
  bool frozen = false;
};
ExtraFamilies& extraFamilies() {
  static ExtraFamilies extra;
  return extra;
}

std::vector<NodeKind> buildRegistry() {
  std::vector<NodeKind> kinds;
  registerPatternKinds(kinds);
  registerNoiseKinds(kinds);
  registerCellularKinds(kinds);
  registerWarpKinds(kinds);
  registerFlameKinds(kinds);
  registerVectorKinds(kinds);
  registerShapeKinds(kinds);
  ExtraFamilies& extra = extraFamilies();
  extra.frozen = true;
  for (KindFamily family : extra.families) family(kinds);
  registerExprKind(kinds);
  for (size_t i = 0; i < kinds.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      if (kinds[j].name == kinds[i].name) throw std::logic_error("node kind `" + kinds[i].name + "` registered twice");
  return kinds;
}

}  // namespace

void addKindFamily(KindFamily family) {
  ExtraFamilies& extra = extraFamilies();
  if (std::find(extra.families.begin(), extra.families.end(), family) != extra.families.end()) return;
  if (extra.frozen) throw std::logic_error("addKindFamily after the registry was built");
  extra.families.push_back(family);
}

const std::vector<NodeKind>& registry() {
  static const std::vector<NodeKind> kinds = buildRegistry();
  return kinds;
}

const NodeKind* findKind(const std::string& name) {
  for (const auto& k : registry())
    if (k.name == name) return &k;
  return nullptr;
}

std::vector<std::string> kindNames() {
  std::vector<std::string> names;
  for (const auto& k : registry()) names.push_back(k.name);
  return names;
}

}  // namespace vdbake::field
