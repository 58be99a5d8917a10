#include "field/param_json.h"

#include <algorithm>

namespace vdbake::field {

void writeParamValue(json::Writer& w, const ParamValue& value) {
  std::visit(
      [&w](const auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, Vec3>) {
          w.beginArray().value(v[0]).value(v[1]).value(v[2]).end();
        } else {
          w.value(v);
        }
      },
      value);
}

void sliderRange(const ParamSpec& spec, double* lo, double* hi) {
  if (spec.hasSoftRange()) {  // the declaration's own slider range (params.h)
    *lo = spec.softMin;
    *hi = spec.softMax;
    return;
  }
  // Without one, the validation limits (often +-1e300, "any finite number") are what a slider
  // would get, and a slider over 1e300 cannot be dragged. Clamp to a span a user drags through;
  // typing a value outside it still works (Blender's soft limits).
  constexpr double kSliderSpan = 1e4;
  *lo = std::max(spec.min, -kSliderSpan);
  *hi = std::min(spec.max, kSliderSpan);
}

void writeParamSpecKeys(json::Writer& w, const ParamSpec& spec) {
  w.key("type").value(paramTypeName(spec.type));
  w.key("default");
  if (spec.required || spec.optional) w.null();
  else writeParamValue(w, spec.defaultValue);
  if (spec.type == ParamType::kFloat || spec.type == ParamType::kInt || spec.type == ParamType::kVec3) {
    double lo = 0, hi = 0;
    sliderRange(spec, &lo, &hi);
    w.key("min").value(spec.min).key("max").value(spec.max);
    w.key("soft_min").value(lo).key("soft_max").value(hi);
  }
  if (spec.type == ParamType::kChoice) {
    w.key("choices").beginArray();
    for (const auto& c : spec.choices) w.value(c);
    w.end();
  }
  w.key("doc").value(spec.doc);
  w.key("required").value(spec.required);
}

}  // namespace vdbake::field
