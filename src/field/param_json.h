// Parameter declarations and values as JSON, shared by `list --json` and `recipe --json` so the
// Blender add-on reads one shape for both.
#pragma once

#include "field/params.h"
#include "util/json.h"

namespace vdbake::field {

/// A value as JSON: number, bool, string, or [x, y, z].
void writeParamValue(json::Writer& w, const ParamValue& value);

/// The keys of one declaration, into an open object: "type", "default" (null when required or
/// optional), "min"/"max" and "soft_min"/"soft_max" for numbers, "choices", "doc", "required".
void writeParamSpecKeys(json::Writer& w, const ParamSpec& spec);

/// The range a slider should offer: the declaration's soft range, for now its validation limits
/// clamped to something a slider can show. The one place to switch to soft ranges once the
/// declarations carry them.
void sliderRange(const ParamSpec& spec, double* lo, double* hi);

}  // namespace vdbake::field
