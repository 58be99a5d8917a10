// libFuzzer entry of the recipe front end: every input is tried as a recipe (TOML -> Recipe ->
// Program, with `#--set key=value` comment lines as overrides) and as an expression on its own.
// A compiled program is bounded over its domain and evaluated on one block, so the passes after
// parsing run too. A RecipeError or ExprError is the expected answer to bad input; any other
// exception, crash, sanitizer report or hang is a finding.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "field/expr_node.h"
#include "field/program.h"
#include "recipe/recipe.h"

namespace {

using vdbake::field::BlockPositions;
using vdbake::field::kBlockSize;

/// `#--set key=value` lines: comments to TOML, overrides here.
std::vector<std::string> overridesIn(std::string_view text) {
  std::vector<std::string> sets;
  constexpr std::string_view kMark = "#--set ";
  for (size_t at = text.find(kMark); at != std::string_view::npos; at = text.find(kMark, at + 1)) {
    const size_t start = at + kMark.size();
    const size_t end = text.find('\n', start);
    sets.emplace_back(text.substr(start, end == std::string_view::npos ? std::string_view::npos : end - start));
    if (sets.size() == 4) break;
  }
  return sets;
}

/// One block of voxels at the domain's corner, spaced like the recipe's voxels.
void fillBlock(const vdbake::Domain& d, BlockPositions& p) {
  for (size_t n = 0; n < kBlockSize; ++n) {
    p.x[n] = d.min[0] + (static_cast<double>(n >> 6) + 0.5) * d.voxelSize;
    p.y[n] = d.min[1] + (static_cast<double>((n >> 3) & 7) + 0.5) * d.voxelSize;
    p.z[n] = d.min[2] + (static_cast<double>(n & 7) + 0.5) * d.voxelSize;
  }
}

void tryRecipe(const std::string& text) {
  vdbake::Recipe recipe;
  try {
    recipe = vdbake::parseRecipe(text, "fuzz.toml", overridesIn(text));
  } catch (const vdbake::RecipeError&) {
    return;
  }
  const vdbake::field::Program& program = *recipe.program;
  vdbake::field::BoundsContext box{};
  for (int a = 0; a < 3; ++a) {
    box.lo[a] = recipe.domain.min[a];
    box.hi[a] = recipe.domain.max[a];
  }
  program.bounds(box);
  static BlockPositions positions;
  fillBlock(recipe.domain, positions);
  vdbake::field::EvalSettings settings;
  settings.precision = recipe.quality.precision;
  vdbake::field::ProgramScratch scratch;
  program.evaluate(positions, settings, scratch);
}

void tryExpression(const std::string& text) {
  const std::vector<std::string> names = {"a", "b"};
  vdbake::field::FieldLookup lookup;
  lookup.names = names;
  lookup.find = [&names](std::string_view n) -> std::optional<int> {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return std::nullopt;
  };
  vdbake::field::FieldNodePtr node;
  try {
    node = vdbake::field::compileExpr(text, lookup);
  } catch (const vdbake::field::ExprError&) {
    return;
  }
  static BlockPositions positions;
  static double fieldValues[2][kBlockSize];
  for (size_t n = 0; n < kBlockSize; ++n) {
    positions.x[n] = static_cast<double>(n) * 0.25 - 64.0;
    positions.y[n] = static_cast<double>(n % 7) - 3.0;
    positions.z[n] = 1.0 / (static_cast<double>(n) + 1.0);
    fieldValues[0][n] = static_cast<double>(n % 5) - 2.0;
    fieldValues[1][n] = static_cast<double>(n) * 1e-3;
  }
  const double* fields[2] = {fieldValues[0], fieldValues[1]};
  static double out[kBlockSize];
  node->evaluate(vdbake::field::BlockContext(positions, vdbake::field::EvalSettings{}, fields), out);
  const vdbake::field::Interval ranges[2] = {{-2, 2}, {0, 0.512}};
  vdbake::field::BoundsContext box{{-64, -3, 0}, {64, 3, 1}, 0, 0, ranges};
  node->bounds(box);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  tryRecipe(text);
  tryExpression(text);
  return 0;
}
