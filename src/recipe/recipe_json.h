// `vdbake recipe RECIPE --json`: a recipe as resolved JSON with the source location of every
// value a user may edit, so tools (the Blender add-on) never parse TOML themselves.
#pragma once

#include <string>

#include "recipe/recipe.h"
#include "util/json.h"

namespace vdbake {

/// The document for a validated recipe (its `text` is re-read for locations). Every editable
/// value is {"key", "type", "value", "location"}: `key` is what `--set` and `vdbake set` take,
/// `location` "line:col" of the value in the text, or null when the recipe leaves it at its
/// default. docs/cli.md, "Machine-readable output", documents the shape.
std::string recipeJson(const Recipe& recipe);

/// `animation` as JSON: {"first", "last", "fps", "loop"}, or null for a still recipe (shared by
/// `recipe --json` and the `start` event of `bake --progress json`).
void writeAnimationJson(json::Writer& w, const Recipe& recipe);

}  // namespace vdbake
