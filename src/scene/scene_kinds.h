// The node kinds that read scene files through OpenVDB: `level_set` (a .vdb) and `mesh` (OBJ,
// PLY). They live outside the field library, which stays free of OpenVDB headers, and join
// the registry through field::addKindFamily.
//
// Declaration and factory are apart: the kinds' names, docs and parameters (this header and
// scene_kinds.cpp, no OpenVDB) are in the executable, so `vdbake list` and `vdbake recipe` show
// and check them without loading OpenVDB; the factories that build the masks (nodes_level_set,
// nodes_mesh) are in the OpenVDB module and reached through a SceneFactoriesSource when a recipe
// first uses one of the kinds.
#pragma once

#include <string>
#include <vector>

#include "field/registry.h"

namespace vdbake::scene {

/// The factories of the scene kinds (OpenVDB side: scene_factories.cpp).
struct SceneFactories {
  field::NodeFactory levelSet;
  field::NodeFactory mesh;
};

/// Where the factories come from, called at each build of a scene node (the executable: loads
/// the OpenVDB module on the first call; may throw).
using SceneFactoriesSource = const SceneFactories& (*)();

/// Adds the scene kinds to the registry; call once at startup, before any recipe is parsed or
/// the registry listed (main does; so do the test binaries that parse bundled recipes). Again
/// with the same source: a no-op; with another: std::logic_error.
void registerSceneKinds(SceneFactoriesSource source);
/// The same with the factories linked into this binary (the test binaries; defined on the
/// OpenVDB side, scene_factories.cpp).
void registerSceneKinds();

/// `file` as a recipe means it: relative to the recipe's directory.
std::string resolveInput(const field::BuildContext& ctx, const std::string& file);

}  // namespace vdbake::scene
