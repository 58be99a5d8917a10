// Every grid a recipe may bake, from the grid-type table (recipe/grid_types.h), as `vdbake list`
// shows it: aligned text, Markdown (docs/recipes.md's "## Grids") or the `grids` array of
// `list --json`.
#pragma once

#include <cstdio>

#include "util/json.h"

namespace vdbake {

void printGridTypes(std::FILE* out, bool markdown);
/// `"grids": [...]` into an open object.
void writeGridTypesJson(json::Writer& w);

}  // namespace vdbake
