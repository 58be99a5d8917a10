// Parameter declarations (the registry's schema) and validated parameter values.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace vdbake::field {

enum class ParamType {
  kFloat,   ///< finite number within [min, max]
  kInt,     ///< integer within [min, max]
  kBool,
  kChoice,  ///< one string out of `choices`
  kVec3,    ///< [a, b, c], or one number meaning [a, a, a]
  kString,  ///< free text (an expression)
};

using Vec3 = std::array<double, 3>;
using ParamValue = std::variant<double, bool, std::string, Vec3>;

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::kFloat;
  ParamValue defaultValue;  ///< monostate-free: every parameter has a default unless `required`
  double min = -1e300;      ///< inclusive; for kVec3 applies to each component
  double max = 1e300;
  std::vector<std::string> choices;
  std::string doc;
  bool required = false;
  bool optional = false;  ///< no default: absent unless the recipe sets it (ParamValues::has)
  /// The range a user interface offers (a slider's ends), inside [min, max]; the recipe may go
  /// beyond it up to min/max. Set for numbers that have a useful everyday range
  /// (hasSoftRange()); `vdbake list` shows it.
  double softMin = 0;
  double softMax = 0;
  bool hasSoftRange() const { return softMin < softMax; }
};

/// A parameter's name with the type its value is read as. Declarations and factories that use
/// the same key cannot disagree on the spelling or the type: a misspelt key does not compile.
template <typename T>
struct ParamKey {
  const char* name;
  operator std::string() const { return name; }
};

/// A factory's objection to a parameter's value (in the context of the others); the recipe
/// reports it at that parameter.
struct ParamError : std::runtime_error {
  std::string param;
  ParamError(std::string p, const std::string& message) : std::runtime_error(message), param(std::move(p)) {}
};

const char* paramTypeName(ParamType type);

/// Validated values of one node, defaults filled in. Reading a name the kind does not declare
/// (or as another type) is a ParamError, which the recipe reports at the node, not a crash.
class ParamValues {
 public:
  void set(const std::string& name, ParamValue value) { mValues[name] = std::move(value); }
  bool has(const std::string& name) const { return mValues.count(name) != 0; }
  double number(const std::string& name) const { return as<double>(name); }
  int64_t integer(const std::string& name) const { return static_cast<int64_t>(as<double>(name)); }
  bool boolean(const std::string& name) const { return as<bool>(name); }
  const std::string& string(const std::string& name) const { return as<std::string>(name); }
  const Vec3& vec3(const std::string& name) const { return as<Vec3>(name); }

  double get(ParamKey<double> key) const { return number(key.name); }
  int64_t get(ParamKey<int64_t> key) const { return integer(key.name); }
  bool get(ParamKey<bool> key) const { return boolean(key.name); }
  const std::string& get(ParamKey<std::string> key) const { return string(key.name); }
  const Vec3& get(ParamKey<Vec3> key) const { return vec3(key.name); }
  template <typename T>
  bool has(ParamKey<T> key) const { return has(std::string(key.name)); }

 private:
  template <typename T>
  const T& as(const std::string& name) const {
    const auto it = mValues.find(name);
    if (it == mValues.end())
      throw ParamError(name, "internal error: the factory reads `" + name + "`, which this kind does not declare or the recipe left unset");
    const T* value = std::get_if<T>(&it->second);
    if (!value) throw ParamError(name, "internal error: the factory reads `" + name + "` as another type than declared");
    return *value;
  }
  std::map<std::string, ParamValue> mValues;
};

}  // namespace vdbake::field
