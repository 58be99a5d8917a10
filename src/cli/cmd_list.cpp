// vdbake list: every node kind with its parameters, read from the registry.

#include <cstdio>
#include <string>

#include "cli/commands.h"
#include "field/registry.h"
#include "recipe/toml_util.h"

namespace vdbake::cli {
namespace {

std::string defaultText(const field::ParamSpec& p) {
  if (p.required) return "(required)";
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
    case field::ParamType::kVec3: return "[" + formatNumber(p.min) + ", " + formatNumber(p.max) + "]";
    case field::ParamType::kChoice: {
      std::string s;
      for (const auto& c : p.choices) s += (s.empty() ? "" : " | ") + c;
      return s;
    }
    default: return "";
  }
}

}  // namespace

Command addListCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("list", "List every node kind with its parameters");
  auto markdown = std::make_shared<bool>(false);
  cmd->add_flag("--markdown", *markdown, "Print the list as Markdown (the README's reference)");
  return {cmd, [markdown]() {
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
    return kExitOk;
  }};
}

}  // namespace vdbake::cli
