#include "recipe/overrides.h"

#include "recipe/recipe.h"
#include "util/suggest.h"

namespace vdbake {
namespace {

std::vector<std::string> splitPath(const std::string& key) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

std::vector<std::string> keysOf(const toml::table& t) {
  std::vector<std::string> keys;
  for (const auto& [k, v] : t) keys.emplace_back(k.str());
  return keys;
}

/// The value of an override as a TOML node (owned by the returned table under key "v").
toml::table parseValue(const std::string& text) {
  try {
    toml::table t = toml::parse("v = " + text);
    if (t.size() == 1 && t.contains("v")) return t;
  } catch (const toml::parse_error&) {
  }
  toml::table t;
  t.insert("v", text);
  return t;
}

}  // namespace

void applyOverrides(toml::table& root, const std::vector<std::string>& overrides, SourceMap& sources) {
  for (const std::string& arg : overrides) {
    const std::string origin = "--set " + arg;
    const size_t eq = arg.find('=');
    if (eq == std::string::npos || eq == 0)
      throw RecipeError(origin + ": expected key=value, e.g. --set domain.voxel_size=0.01");
    const std::vector<std::string> path = splitPath(arg.substr(0, eq));
    toml::node* here = &root;
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const std::string& part = path[i];
      if (auto* t = here->as_table()) {
        toml::node* next = t->get(part);
        if (!next)
          throw RecipeError(origin + ": the recipe has no `" + part + "`" + didYouMean(part, keysOf(*t)));
        here = next;
      } else if (auto* a = here->as_array()) {
        // At most 9 digits, so the index always fits and stoul cannot throw.
        const bool numeric = !part.empty() && part.size() <= 9 &&
                             part.find_first_not_of("0123456789") == std::string::npos;
        if (!numeric || std::stoul(part) >= a->size())
          throw RecipeError(origin + ": `" + part + "` is not an index of an array of " +
                            std::to_string(a->size()));
        here = a->get(std::stoul(part));
      } else {
        throw RecipeError(origin + ": `" + part + "` is a value, not a table");
      }
    }
    auto* table = here->as_table();
    if (!table) throw RecipeError(origin + ": can only set keys of tables");
    toml::table parsed = parseValue(arg.substr(eq + 1));
    table->insert_or_assign(path.back(), std::move(*parsed.get("v")));
    sources.markOverride(*table->get(path.back()), origin);
  }
}

}  // namespace vdbake
