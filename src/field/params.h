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
};

/// A factory's objection to a parameter's value (in the context of the others); the recipe
/// reports it at that parameter.
struct ParamError : std::runtime_error {
  std::string param;
  ParamError(std::string p, const std::string& message) : std::runtime_error(message), param(std::move(p)) {}
};

const char* paramTypeName(ParamType type);

/// Validated values of one node, defaults filled in.
class ParamValues {
 public:
  void set(const std::string& name, ParamValue value) { mValues[name] = std::move(value); }
  bool has(const std::string& name) const { return mValues.count(name) != 0; }
  double number(const std::string& name) const { return std::get<double>(mValues.at(name)); }
  int64_t integer(const std::string& name) const {
    return static_cast<int64_t>(std::get<double>(mValues.at(name)));
  }
  bool boolean(const std::string& name) const { return std::get<bool>(mValues.at(name)); }
  const std::string& string(const std::string& name) const {
    return std::get<std::string>(mValues.at(name));
  }
  const Vec3& vec3(const std::string& name) const { return std::get<Vec3>(mValues.at(name)); }

 private:
  std::map<std::string, ParamValue> mValues;
};

}  // namespace vdbake::field
