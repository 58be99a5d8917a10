// vdbake list: every node kind with its parameters, read from the registry, and every grid a
// recipe may bake, read from the grid-type table.

#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "field/param_json.h"
#include "field/registry.h"
#include "job/bake_request.h"
#include "recipe/grid_types.h"
#include "util/number_text.h"

namespace vdbake::cli {
namespace {

std::string defaultText(const field::ParamSpec& p) {
  if (p.required) return "(required)";
  if (p.optional) return "(unset)";
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, double>) return formatNumber(v);
        else if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>) return "\"" + v + "\"";
        else return "[" + formatNumber(v[0]) + ", " + formatNumber(v[1]) + ", " + formatNumber(v[2]) + "]";
      },
      p.defaultValue);
}

std::string rangeText(const field::ParamSpec& p) {
  switch (p.type) {
    case field::ParamType::kFloat:
    case field::ParamType::kInt:
    case field::ParamType::kVec3: {
      std::string s = "[" + formatNumber(p.min) + ", " + formatNumber(p.max) + "]";
      // The everyday range a slider offers (the Blender add-on's), inside the accepted one.
      if (p.hasSoftRange()) s += ", soft " + formatNumber(p.softMin) + ".." + formatNumber(p.softMax);
      return s;
    }
    case field::ParamType::kChoice: {
      std::string s;
      for (const auto& c : p.choices) s += (s.empty() ? "" : " / ") + c;
      return s;
    }
    default: return "";
  }
}

std::string joined(const std::vector<std::string>& words, const char* separator) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : separator) + w;
  return s;
}

std::string orNone(const std::string& s) { return s.empty() ? "-" : s; }

/// The grid-type table as Markdown (docs/nodes.md) or aligned text.
void printGridTypes(bool markdown) {
  if (markdown)
    std::printf("## Grids\n\nEvery `[grids.NAME]` table, from the grid-type table (`src/recipe/grid_types.h`). Without a "
                "threshold or mask of its own, a grid shares the active voxels of its default mask when the recipe has "
                "that grid.\n\n| grid | value | class | vector type | keys | default mask | preview channels | meaning |\n"
                "|---|---|---|---|---|---|---|---|\n");
  else
    std::printf("grids\n");
  for (const GridType& t : gridTypes()) {
    if (markdown)
      std::printf("| `%s` | %s | %s | %s | %s | %s | %s | %s |\n", t.name.c_str(), t.valueType.c_str(),
                  orNone(t.gridClass).c_str(), orNone(t.vectorType).c_str(), joined(t.keys, ", ").c_str(),
                  orNone(t.defaultMask).c_str(), joined(t.previewChannels, " ").c_str(), t.doc.c_str());
    else
      std::printf("  %-12s %-6s %-11s keys %-45s mask %-8s preview %-12s %s\n", t.name.c_str(), t.valueType.c_str(),
                  orNone(t.gridClass).c_str(), joined(t.keys, ", ").c_str(), orNone(t.defaultMask).c_str(),
                  joined(t.previewChannels, " ").c_str(), t.doc.c_str());
  }
}

/// Every kind with its declarations, every grid type and every bake option, for programs (the
/// Blender add-on's property types and bake menus).
std::string listJson() {
  json::Writer w;
  w.beginObject().key("kinds").beginArray();
  for (const auto& k : field::registry()) {
    w.beginObject().key("name").value(k.name).key("doc").value(k.doc).key("range").value(k.range);
    w.key("params").beginArray();
    for (const auto& p : k.params) {
      w.beginObject().key("name").value(p.name);
      field::writeParamSpecKeys(w, p);
      w.key("optional").value(p.optional).end();
    }
    w.end().end();
  }
  w.end().key("grids").beginArray();
  for (const GridType& t : gridTypes()) {
    w.beginObject().key("name").value(t.name).key("kind").value(gridKindName(t.kind)).key("value_type").value(t.valueType);
    w.key("grid_class").value(t.gridClass).key("vector_type").value(t.vectorType).key("keys").beginArray();
    for (const auto& k : t.keys) w.value(k);
    w.end().key("default_mask").value(t.defaultMask).key("preview_channels").beginArray();
    for (const auto& c : t.previewChannels) w.value(c);
    w.end().key("doc").value(t.doc).end();
  }
  w.end();
  job::writeBakeOptionsJson(w);  // the add-on's bake menus and flags
  w.end();
  return w.str();
}

}  // namespace

Command addListCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("list", "List every node kind with its parameters, and every grid");
  auto markdown = std::make_shared<bool>(false);
  auto asJson = std::make_shared<bool>(false);
  cmd->add_flag("--markdown", *markdown, "Print the list as Markdown (the README's reference)");
  cmd->add_flag("--json", *asJson, "Print the list as JSON (types, defaults, limits, slider ranges)")->excludes("--markdown");
  auto bakeOptions = std::make_shared<bool>(false);
  cmd->add_flag("--bake-options", *bakeOptions, "Print the bake options as a Markdown table (docs/cli.md's)")
      ->excludes("--markdown")
      ->excludes("--json");
  return {cmd, [markdown, asJson, bakeOptions]() {
    if (*bakeOptions) {
      std::printf("%s", job::bakeOptionsMarkdown().c_str());
      return kExitOk;
    }
    if (*asJson) {
      std::printf("%s\n", listJson().c_str());
      return kExitOk;
    }
    if (*markdown)
      std::printf("# Node kinds\n\nGenerated by `vdbake list --markdown` from the registry; a test keeps it current.\n"
                  "Every kind is a `[fields.NAME]` table with `type = \"KIND\"` and the parameters below.\n\n");
    for (const auto& k : field::registry()) {
      if (*markdown) {
        std::printf("### `%s`\n\n%s Output range: %s.\n\n| parameter | type | default | range | meaning |\n|---|---|---|---|---|\n",
                    k.name.c_str(), k.doc.c_str(), k.range.c_str());
        for (const auto& p : k.params)
          std::printf("| `%s` | %s | `%s` | %s | %s |\n", p.name.c_str(), field::paramTypeName(p.type),
                      defaultText(p).c_str(), rangeText(p).c_str(), p.doc.c_str());
        std::printf("\n");
      } else {
        std::printf("%s\n  %s\n  range: %s\n", k.name.c_str(), k.doc.c_str(), k.range.c_str());
        for (const auto& p : k.params)
          std::printf("    %-15s %-6s %-18s %-32s %s\n", p.name.c_str(), field::paramTypeName(p.type),
                      defaultText(p).c_str(), rangeText(p).c_str(), p.doc.c_str());
        std::printf("\n");
      }
    }
    printGridTypes(*markdown);
    return kExitOk;
  }};
}

}  // namespace vdbake::cli
