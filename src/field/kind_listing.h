// Every node kind of the registry with its parameters, as `vdbake list` shows them: aligned
// text, Markdown (the node reference of docs/recipes.md, under its "## Node kinds" heading) or
// the `kinds` array of `list --json` (the Blender add-on's property types).
#pragma once

#include <cstdio>

#include "util/json.h"

namespace vdbake::field {

void printKinds(std::FILE* out, bool markdown);
/// `"kinds": [...]` into an open object.
void writeKindsJson(json::Writer& w);

}  // namespace vdbake::field
