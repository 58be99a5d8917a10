#include "recipe/toml_util.h"

#include <cmath>

#include "recipe/recipe.h"
#include "recipe/toml_depth.h"
#include "util/limits.h"
#include "util/number_text.h"
#include "util/suggest.h"

namespace vdbake {

std::string SourceMap::where(const toml::source_region& region) const {
  return mPath + ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
}

void SourceMap::markOverride(const toml::node& node, const std::string& origin) {
  mOverrides[&node] = origin;
  if (const auto* t = node.as_table())
    for (const auto& [k, v] : *t) markOverride(v, origin);
  if (const auto* a = node.as_array())
    for (const auto& v : *a) markOverride(v, origin);
}

std::string SourceMap::where(const toml::node& node) const {
  const auto it = mOverrides.find(&node);
  if (it != mOverrides.end()) return it->second;
  return where(node.source());
}

std::string SourceMap::where(const toml::key& key) const { return where(key.source()); }

std::string describeType(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    default: return "a date/time";
  }
}

void TomlReader::fail(const toml::node& node, const std::string& message) const {
  throw RecipeError(mSources.where(node) + ": " + message);
}

void TomlReader::fail(const toml::key& key, const std::string& message) const {
  throw RecipeError(mSources.where(key) + ": " + message);
}

void TomlReader::checkKeys(const toml::table& table, const std::vector<std::string>& allowed,
                           const std::string& context) const {
  for (const auto& [key, value] : table) {
    const std::string name(key.str());
    bool known = false;
    for (const auto& a : allowed) known = known || a == name;
    if (!known) {
      const std::string msg = "unknown key `" + abbreviate(name) + "` in " + context + didYouMean(name, allowed);
      // A key that came with --set has no position in the recipe; its value knows its origin.
      if (key.source().begin.line == 0 || mSources.isOverride(value)) fail(value, msg);
      fail(key, msg);
    }
  }
}

const toml::table& TomlReader::table(const toml::node& node, const std::string& what) const {
  if (!node.is_table()) fail(node, what + " must be a table, not " + describeType(node));
  return *node.as_table();
}

double TomlReader::number(const toml::node& node, const std::string& what, double min,
                          double max) const {
  double v;
  if (const auto* i = node.as_integer()) {
    v = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    v = f->get();
  } else {
    fail(node, what + " must be a number, not " + describeType(node));
  }
  if (!std::isfinite(v)) fail(node, what + " must be finite, not " + formatNumber(v));
  if (v < min || v > max)
    fail(node, what + " = " + formatNumber(v) + " is out of range [" + formatNumber(min) + ", " +
                   formatNumber(max) + "]");
  return v;
}

int64_t TomlReader::integer(const toml::node& node, const std::string& what, int64_t min,
                            int64_t max) const {
  const auto* i = node.as_integer();
  if (!i) {
    if (const auto* f = node.as_floating_point(); f && std::floor(f->get()) == f->get())
      fail(node, what + " must be an integer: write " + formatNumber(f->get()) + " without the decimal point");
    fail(node, what + " must be an integer, not " + describeType(node));
  }
  const int64_t v = i->get();
  if (v < min || v > max)
    fail(node, what + " = " + std::to_string(v) + " is out of range [" + std::to_string(min) + ", " +
                   std::to_string(max) + "]");
  return v;
}

bool TomlReader::boolean(const toml::node& node, const std::string& what) const {
  const auto* b = node.as_boolean();
  if (!b) fail(node, what + " must be true or false, not " + describeType(node));
  return b->get();
}

std::string TomlReader::string(const toml::node& node, const std::string& what) const {
  const auto* s = node.as_string();
  if (!s) fail(node, what + " must be a string, not " + describeType(node));
  if (s->get().size() > limits::kMaxStringBytes)
    fail(node, what + " is a string of " + std::to_string(s->get().size()) + " bytes; at most " +
                   std::to_string(limits::kMaxStringBytes) + " are allowed");
  return s->get();
}

std::string TomlReader::choice(const toml::node& node, const std::string& what,
                               const std::vector<std::string>& choices) const {
  const std::string s = string(node, what);
  for (const auto& c : choices)
    if (c == s) return s;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  fail(node, what + " = \"" + abbreviate(s) + "\" is not one of: " + list + didYouMean(s, choices));
}

std::array<double, 3> TomlReader::vec3(const toml::node& node, const std::string& what, double min,
                                       double max, bool allowScalar) const {
  if (allowScalar && (node.is_integer() || node.is_floating_point())) {
    const double v = number(node, what, min, max);
    return {v, v, v};
  }
  const auto* arr = node.as_array();
  if (!arr || arr->size() != 3)
    fail(node, what + " must be " + (allowScalar ? "a number or " : "") + "an array of 3 numbers");
  std::array<double, 3> v;
  for (size_t i = 0; i < 3; ++i) v[i] = number(*arr->get(i), what + "[" + std::to_string(i) + "]", min, max);
  return v;
}

toml::table parseRecipeToml(const std::string& text, const std::string& path) {
  if (text.size() > limits::kMaxRecipeBytes)
    throw RecipeError(path + ": the recipe is " + std::to_string(text.size()) + " bytes; at most " +
                      std::to_string(limits::kMaxRecipeBytes) + " are read");
  const TextPosition deep = findTomlNestingBeyond(text, limits::kMaxTomlDepth);
  if (deep.line != 0)
    throw RecipeError(path + ":" + std::to_string(deep.line) + ":" + std::to_string(deep.column) +
                      ": tables and keys nest deeper than " + std::to_string(limits::kMaxTomlDepth) + " levels");
  try {
    return toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw RecipeError(path + ":" + std::to_string(e.source().begin.line) + ":" +
                      std::to_string(e.source().begin.column) + ": " + std::string(e.description()));
  }
}

}  // namespace vdbake
