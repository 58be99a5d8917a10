#include "scene/scene_factories.h"

namespace vdbake::scene {

const SceneFactories& linkedSceneFactories() {
  static const SceneFactories factories{&makeLevelSetNode, &makeMeshNode};
  return factories;
}

void registerSceneKinds() { registerSceneKinds(&linkedSceneFactories); }

}  // namespace vdbake::scene
