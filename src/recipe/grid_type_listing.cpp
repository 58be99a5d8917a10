#include "recipe/grid_type_listing.h"

#include <string>
#include <vector>

#include "recipe/grid_types.h"

namespace vdbake {
namespace {

std::string joined(const std::vector<std::string>& words, const char* separator) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : separator) + w;
  return s;
}

std::string orNone(const std::string& s) { return s.empty() ? "-" : s; }

}  // namespace

void printGridTypes(std::FILE* out, bool markdown) {
  if (markdown)
    std::fprintf(out, "## Grids\n\nEvery `[grids.NAME]` table, from the grid-type table (`src/recipe/grid_types.h`). Without a "
                 "threshold or mask of its own, a grid shares the active voxels of its default mask when the recipe has "
                 "that grid.\n\n| grid | value | class | vector type | keys | default mask | preview channels | meaning |\n"
                 "|---|---|---|---|---|---|---|---|\n");
  else
    std::fprintf(out, "grids\n");
  for (const GridType& t : gridTypes()) {
    if (markdown)
      std::fprintf(out, "| `%s` | %s | %s | %s | %s | %s | %s | %s |\n", t.name.c_str(), t.valueType.c_str(),
                   orNone(t.gridClass).c_str(), orNone(t.vectorType).c_str(), joined(t.keys, ", ").c_str(),
                   orNone(t.defaultMask).c_str(), joined(t.previewChannels, " ").c_str(), t.doc.c_str());
    else
      std::fprintf(out, "  %-12s %-6s %-11s keys %-45s mask %-8s preview %-12s %s\n", t.name.c_str(), t.valueType.c_str(),
                   orNone(t.gridClass).c_str(), joined(t.keys, ", ").c_str(), orNone(t.defaultMask).c_str(),
                   joined(t.previewChannels, " ").c_str(), t.doc.c_str());
  }
}

void writeGridTypesJson(json::Writer& w) {
  w.key("grids").beginArray();
  for (const GridType& t : gridTypes()) {
    w.beginObject().key("name").value(t.name).key("kind").value(gridKindName(t.kind)).key("value_type").value(t.valueType);
    w.key("grid_class").value(t.gridClass).key("vector_type").value(t.vectorType).key("keys").beginArray();
    for (const auto& k : t.keys) w.value(k);
    w.end().key("default_mask").value(t.defaultMask).key("preview_channels").beginArray();
    for (const auto& c : t.previewChannels) w.value(c);
    w.end().key("doc").value(t.doc).end();
  }
  w.end();
}

}  // namespace vdbake
