// The node kinds that read scene files through OpenVDB: `level_set` (a .vdb) and `mesh` (OBJ,
// PLY). They live outside the field library, which stays free of OpenVDB headers, and join
// the registry through field::addKindFamily.
#pragma once

#include <string>
#include <vector>

#include "field/registry.h"

namespace vdbake::scene {

/// Adds the scene kinds to the registry; call once at startup, before any recipe is parsed or
/// the registry listed (main does; so do the test binaries that parse bundled recipes).
void registerSceneKinds();

void registerLevelSetKind(std::vector<field::NodeKind>& kinds);
void registerMeshKind(std::vector<field::NodeKind>& kinds);

/// `file` as a recipe means it: relative to the recipe's directory.
std::string resolveInput(const field::BuildContext& ctx, const std::string& file);

}  // namespace vdbake::scene
