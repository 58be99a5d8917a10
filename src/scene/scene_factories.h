// The factories of the scene kinds (declared in scene_kinds.h): the OpenVDB side.
#pragma once

#include "scene/scene_kinds.h"

namespace vdbake::scene {

/// `level_set`: reads the grid from its .vdb file (nodes_level_set.cpp).
field::FieldNodePtr makeLevelSetNode(const field::ParamValues& v, const field::BuildContext& ctx);
/// `mesh`: the mesh's signed distance field (nodes_mesh.cpp).
field::FieldNodePtr makeMeshNode(const field::ParamValues& v, const field::BuildContext& ctx);

/// Both, for registerSceneKinds (the OpenVDB module hands the executable the same table).
const SceneFactories& linkedSceneFactories();

}  // namespace vdbake::scene
