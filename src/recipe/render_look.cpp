#include "recipe/render_look.h"

#include "recipe/recipe.h"

namespace vdbake {

const std::vector<std::string>& renderLookNames() {
  static const std::vector<std::string> names = {"solid", "gas", "fire"};
  return names;
}

RenderLook renderLookDefaults(const std::string& look) {
  RenderLook r;
  r.look = look;
  if (look == "gas") {
    r.density = 10.0;
    r.albedo = 0.9;
  } else if (look == "fire") {
    r.density = 1.0;
    r.albedo = 0.3;
    r.emission = 20.0;
  }
  return r;
}

std::string defaultLookName(const std::vector<GridSpec>& grids, bool anyMask) {
  bool color = false;
  for (const auto& g : grids) {
    if (g.name == "flame" || g.name == "temperature") return "fire";
    color = color || g.name == "color";
  }
  return color || anyMask ? "solid" : "gas";
}

}  // namespace vdbake
