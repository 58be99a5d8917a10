#include "recipe/recipe_edit.h"

#include <sstream>

#include <toml++/toml.h>

#include "recipe/recipe.h"
#include "recipe/toml_util.h"
#include "util/json.h"
#include "util/suggest.h"

namespace vdbake {
namespace {

std::vector<std::string> splitKey(const std::string& key) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  if (!key.empty() && key.back() == '.') parts.emplace_back();
  return parts;
}

/// The value as TOML text: itself when it parses as one TOML value, else a quoted string (the
/// same reading as --set).
std::string valueText(const std::string& value) {
  try {
    const toml::table t = toml::parse("v = " + value);
    if (t.size() == 1 && t.contains("v")) return value;
  } catch (const toml::parse_error&) {
  }
  return json::quote(value);  // JSON's escapes are all valid in a TOML basic string
}

/// Byte offset of (line, column) in `text`; toml++ counts columns in code points.
size_t offsetOf(const std::string& text, const toml::source_position& pos) {
  size_t i = 0;
  for (uint32_t line = 1; line < pos.line && i < text.size(); ++i)
    if (text[i] == '\n') ++line;
  for (uint32_t col = 1; col < pos.column && i < text.size(); ++col) {
    ++i;
    while (i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) ++i;  // continuation bytes
  }
  return i;
}

/// Offset just past the end of the line holding `offset` (after its '\n', or the text's end).
size_t endOfLine(const std::string& text, size_t offset) {
  const size_t nl = text.find('\n', offset);
  return nl == std::string::npos ? text.size() : nl + 1;
}

std::string applyOne(const std::string& text, const std::string& path, const std::string& arg) {
  const std::string where = path + ": " + arg;
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0) throw RecipeError(where + ": expected key=value, e.g. fields.turb.octaves=4");
  const std::vector<std::string> keys = splitKey(arg.substr(0, eq));
  const std::string value = valueText(arg.substr(eq + 1));
  const toml::table root = parseRecipeToml(text, path);
  const toml::table* table = &root;
  for (size_t i = 0; i + 1 < keys.size(); ++i) {
    const toml::node* next = table->get(keys[i]);
    std::vector<std::string> names;
    for (const auto& [k, v] : *table) names.emplace_back(k.str());
    if (!next) throw RecipeError(where + ": the recipe has no `" + keys[i] + "`" + didYouMean(keys[i], names));
    table = next->as_table();
    if (!table) throw RecipeError(where + ": `" + keys[i] + "` is a value, not a table");
  }
  if (const toml::node* existing = table->get(keys.back())) {
    if (existing->is_table()) throw RecipeError(where + ": `" + keys.back() + "` is a table, not a value");
    const size_t begin = offsetOf(text, existing->source().begin);
    const size_t end = offsetOf(text, existing->source().end);
    return text.substr(0, begin) + value + text.substr(end);
  }
  // A new key goes on its own line after the table's last value written in the text (not
  // after a sub-table: that would put it inside the sub-table).
  if (table->is_inline()) throw RecipeError(where + ": the table is written inline; add the key by hand");
  size_t after = std::string::npos;
  for (const auto& [k, v] : *table) {
    if (v.is_table() || v.is_array_of_tables()) continue;
    const size_t end = endOfLine(text, offsetOf(text, v.source().end));
    if (after == std::string::npos || end > after) after = end;
  }
  if (after == std::string::npos) throw RecipeError(where + ": the table has no value to add the key after; add it by hand");
  std::string line = keys.back() + " = " + value + "\n";
  if (after > 0 && text[after - 1] != '\n') line = "\n" + line;
  return text.substr(0, after) + line + text.substr(after);
}

}  // namespace

std::string setRecipeValues(const std::string& text, const std::string& path,
                            const std::vector<std::string>& assignments) {
  std::string out = text;
  for (const auto& a : assignments) out = applyOne(out, path, a);
  return out;
}

}  // namespace vdbake
