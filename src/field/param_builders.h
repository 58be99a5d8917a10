// Terse constructors for registry parameter declarations.
#pragma once

#include "field/params.h"

namespace vdbake::field {

inline ParamSpec floatParam(std::string name, double def, double min, double max, std::string doc) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = ParamType::kFloat;
  p.defaultValue = def;
  p.min = min;
  p.max = max;
  p.doc = std::move(doc);
  return p;
}

inline ParamSpec intParam(std::string name, int64_t def, int64_t min, int64_t max, std::string doc) {
  ParamSpec p = floatParam(std::move(name), static_cast<double>(def), static_cast<double>(min),
                           static_cast<double>(max), std::move(doc));
  p.type = ParamType::kInt;
  return p;
}

inline ParamSpec boolParam(std::string name, bool def, std::string doc) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = ParamType::kBool;
  p.defaultValue = def;
  p.doc = std::move(doc);
  return p;
}

inline ParamSpec choiceParam(std::string name, std::string def, std::vector<std::string> choices,
                             std::string doc) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = ParamType::kChoice;
  p.defaultValue = std::move(def);
  p.choices = std::move(choices);
  p.doc = std::move(doc);
  return p;
}

inline ParamSpec vec3Param(std::string name, Vec3 def, double min, double max, std::string doc) {
  ParamSpec p = floatParam(std::move(name), 0.0, min, max, std::move(doc));
  p.type = ParamType::kVec3;
  p.defaultValue = def;
  return p;
}

/// A string parameter (a field name, a file, an expression), empty by default.
inline ParamSpec stringParam(std::string name, std::string doc) {
  ParamSpec p;
  p.name = std::move(name);
  p.type = ParamType::kString;
  p.defaultValue = std::string();
  p.doc = std::move(doc);
  return p;
}

/// A string parameter the recipe must set.
inline ParamSpec requiredStringParam(std::string name, std::string doc) {
  ParamSpec p = stringParam(std::move(name), std::move(doc));
  p.required = true;
  return p;
}

/// `p` with the range a user interface should offer (within p's min and max).
inline ParamSpec softRange(ParamSpec p, double softMin, double softMax) {
  p.softMin = softMin;
  p.softMax = softMax;
  return p;
}

/// A parameter with no default: present only when the recipe sets it.
inline ParamSpec optionalParam(ParamSpec p) {
  p.optional = true;
  return p;
}

/// "x" -> 0, "y" -> 1, "z" -> 2.
inline int axisIndex(const std::string& axis) { return axis == "x" ? 0 : axis == "y" ? 1 : 2; }

}  // namespace vdbake::field
