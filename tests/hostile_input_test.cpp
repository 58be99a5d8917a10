// Hostile input to the front end (issue #10): deep TOML, deep and long expressions, long field
// chains, huge strings, special files and long names. Each ends in one located RecipeError (or
// ExprError) with the limit in its message, or, within the limits, in a correct result, never in
// a stack overflow or a giant allocation. The limits are in util/limits.h.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "field/expr_node.h"
#include "field/program.h"
#include "recipe/recipe.h"
#include "recipe/toml_depth.h"
#include "util/limits.h"
#include "util/suggest.h"

namespace {

namespace limits = vdbake::limits;
using vdbake::RecipeError;
using vdbake::field::BlockContext;
using vdbake::field::BlockPositions;
using vdbake::field::ExprError;
using vdbake::field::FieldLookup;
using vdbake::field::FieldNodePtr;
using vdbake::field::kBlockSize;

const std::string kDomain = "[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nvoxel_size = 0.25\n";  // lines 1-4
const std::string kGrid = "[grids.density]\nfield = \"f\"\n";                                       // lines 5-6

std::string repeat(const std::string& s, size_t n) {
  std::string out;
  out.reserve(s.size() * n);
  for (size_t i = 0; i < n; ++i) out += s;
  return out;
}

/// The RecipeError of parsing `text` as "r.toml", or a marker when it parses or throws another type.
std::string errorOf(const std::string& text) {
  try {
    vdbake::parseRecipe(text, "r.toml", {});
  } catch (const RecipeError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not a RecipeError: ") + e.what() + ">";
  }
  return "<parsed>";
}

/// A recipe whose field f is `expr = "<source>"` on line 9, the quote at column 8.
std::string exprRecipe(const std::string& source) {
  return kDomain + kGrid + "[fields.f]\ntype = \"expr\"\nexpr = \"" + source + "\"\n";
}
/// "r.toml:9:C" for byte `offset` of the expression in exprRecipe.
std::string exprAt(size_t offset) { return "r.toml:9:" + std::to_string(9 + offset) + ": "; }

const std::string kNestError = "expression nests deeper than 256 levels";

// ---- TOML nesting, counted before toml++ parses -------------------------------------------------

TEST(HostileToml, DeepDottedKeyIsRefusedWhereItCrossesTheLimit) {
  // 100,000 segments crashed toml++ (one recursive table per segment). Segment 65 is at column
  // 2 * 64 + 1; under a [table] header each segment counts one more.
  EXPECT_EQ(errorOf(repeat("a.", 100000) + "a = 1\n" + kDomain),
            "r.toml:1:129: tables and keys nest deeper than 64 levels");
  EXPECT_EQ(errorOf(kDomain + kGrid + repeat("a.", 100000) + "a = 1\n"),
            "r.toml:7:125: tables and keys nest deeper than 64 levels");
}

TEST(HostileToml, DeepTableHeadersAreRefused) {
  const std::string header = "[" + repeat("t.", 100000) + "t]\nv = 1\n";
  EXPECT_EQ(errorOf(kDomain + kGrid + header), "r.toml:7:130: tables and keys nest deeper than 64 levels");
  const std::string arrayHeader = "[[" + repeat("\"q\".", 100000) + "q]]\n";
  EXPECT_EQ(errorOf(kDomain + kGrid + arrayHeader).substr(0, 8), "r.toml:7");
  EXPECT_NE(errorOf(kDomain + kGrid + arrayHeader).find("nest deeper than 64 levels"), std::string::npos);
}

TEST(HostileToml, KeysUnderADeepHeaderCountTheHeader) {
  // 60 header segments plus a 5-segment key is 65 levels: the key's fifth segment crosses.
  const std::string text = "[" + repeat("t.", 59) + "t]\n" + "a.b.c.d.e = 1\n";
  EXPECT_EQ(errorOf(text), "r.toml:2:9: tables and keys nest deeper than 64 levels");
}

TEST(HostileToml, DeepInlineTablesAndArraysAreRefused) {
  const std::string tables = kDomain + kGrid + "x = " + repeat("{a = ", 10000) + "1" + repeat("}", 10000) + "\n";
  EXPECT_NE(errorOf(tables).find("r.toml:7:"), std::string::npos);
  EXPECT_NE(errorOf(tables).find("nest deeper than 64 levels"), std::string::npos);
  // x is level 1, its array's elements level 2: the 64th `[` (column 4 + 64) opens level 65.
  const std::string arrays = "x = " + repeat("[", 100000) + repeat("]", 100000) + "\n" + kDomain;
  EXPECT_EQ(errorOf(arrays), "r.toml:1:68: tables and keys nest deeper than 64 levels");
}

TEST(HostileToml, StringsAndCommentsDoNotCount) {
  // Dots and brackets inside strings and comments are no nesting: the scan finds nothing, and
  // the recipe fails (or not) for its own reasons.
  const std::string dots = repeat(".", 1000);
  const std::string text = "# [" + repeat("a.", 500) + "]\n" + kDomain + kGrid + "[fields.f]\ntype = \"expr\"\n" +
                           "expr = \"x\" # " + dots + "\nname = '" + dots + "'\n" + "\"" + dots + "\" = 1\n" +
                           "m = \"\"\"\n[" + dots + "]\n\"\"\"\n";
  EXPECT_EQ(vdbake::findTomlNestingBeyond(text, limits::kMaxTomlDepth).line, 0u);
  // The deepest the schema goes: grids.color.ramp, its stops, a stop's [r, g, b] (6 levels).
  const std::string ramp = "[grids.color]\nramp = [[0, \"#000000\"], [1, [1, 1, 1]]]\n";
  EXPECT_EQ(vdbake::findTomlNestingBeyond(ramp, 6).line, 0u);
  EXPECT_EQ(vdbake::findTomlNestingBeyond(ramp, 5).line, 2u);
}

TEST(HostileToml, TheScanSurvivesGarbage) {
  for (const std::string& text : {std::string("\"\"\""), std::string("'''"), std::string("[[[["), std::string("\\"),
                                 std::string("a = \"\\"), std::string("]]]]}}}}"), std::string("[\"a\\\n")}) {
    EXPECT_EQ(vdbake::findTomlNestingBeyond(text, 64).line, 0u) << text;
    EXPECT_NE(errorOf(text), "<parsed>") << text;
  }
}

// ---- expressions --------------------------------------------------------------------------------

TEST(HostileExpr, NestedParenthesesAreRefusedAtTheLevelThatCrosses) {
  // 100,000 levels overflowed the stack. The 257th level starts after the 256th `(`.
  const std::string source = repeat("(", 100000) + "x" + repeat(")", 100000);
  EXPECT_EQ(errorOf(exprRecipe(source)), exprAt(256) + kNestError);
  // 255 levels inside the outermost one compile.
  EXPECT_EQ(errorOf(exprRecipe(repeat("(", 255) + "x" + repeat(")", 255))), "<parsed>");
}

TEST(HostileExpr, UnaryChainsTernariesAndCallsAreRefused) {
  EXPECT_EQ(errorOf(exprRecipe(repeat("-", 100000) + "x")), exprAt(255) + kNestError);
  EXPECT_EQ(errorOf(exprRecipe(repeat("!", 100000) + "x")), exprAt(255) + kNestError);
  // Each `?:` nests its branches one level deeper: the 256th one's `1` is level 257.
  EXPECT_EQ(errorOf(exprRecipe(repeat("x?1:", 100000) + "0")), exprAt(4 * 255 + 2) + kNestError);
  EXPECT_EQ(errorOf(exprRecipe(repeat("sin(", 100000) + "x" + repeat(")", 100000))), exprAt(4 * 256) + kNestError);
  EXPECT_EQ(errorOf(exprRecipe(repeat("x?", 100000) + "1")), exprAt(2 * 256) + kNestError);
}

FieldLookup noFields() { return {}; }

/// Evaluates a node without field inputs on one block; the value at lane `lane`.
std::vector<double> evaluateBlock(const vdbake::field::FieldNode& node, const BlockPositions& p,
                                  const double* const* fields = nullptr) {
  std::vector<double> out(kBlockSize);
  node.evaluate(BlockContext(p, vdbake::field::EvalSettings{}, fields), out.data());
  return out;
}

BlockPositions rampPositions() {
  BlockPositions p;
  for (size_t i = 0; i < kBlockSize; ++i) {
    p.x[i] = static_cast<double>(i) / 512.0;
    p.y[i] = 1.0;
    p.z[i] = 2.0;
  }
  return p;
}

TEST(HostileExpr, AOneMegabyteFlatSumCompilesAndEvaluates) {
  // 524,287 terms of x + x + ...: parsed in a loop, but a tree as deep as it has terms. Lowering,
  // freeing and bounding it must not recurse that deep.
  const size_t terms = (size_t{1} << 20) / 2;
  const std::string source = repeat("x+", terms - 1) + "x";
  ASSERT_LE(source.size(), limits::kMaxExprBytes);
  const FieldNodePtr node = vdbake::field::compileExpr(source, noFields());
  const BlockPositions p = rampPositions();
  const std::vector<double> out = evaluateBlock(*node, p);
  for (size_t i = 0; i < kBlockSize; i += 37) EXPECT_DOUBLE_EQ(out[i], static_cast<double>(terms) * p.x[i]) << i;
  vdbake::field::BoundsContext box{{0, 0, 0}, {1, 1, 1}, 0, 0, nullptr};
  const vdbake::field::Interval range = node->bounds(box);
  EXPECT_LE(range.lo, 0.0);
  EXPECT_GE(range.hi, static_cast<double>(terms));
}

TEST(HostileExpr, DeepLeftTreesOfEveryShapeCompile) {
  // Products, comparisons and component chains build deep trees too.
  const BlockPositions p = rampPositions();
  EXPECT_DOUBLE_EQ(evaluateBlock(*vdbake::field::compileExpr("1" + repeat("*y", 200000), noFields()), p)[5], 1.0);
  EXPECT_DOUBLE_EQ(evaluateBlock(*vdbake::field::compileExpr("z" + repeat("-y", 200000), noFields()), p)[0], 2.0 - 200000.0);
  EXPECT_DOUBLE_EQ(evaluateBlock(*vdbake::field::compileExpr(repeat("p.x+", 100000) + "0", noFields()), p)[256], 50000.0);
}

TEST(HostileExpr, TooLongExpressionsAreRefused) {
  const std::string source = repeat("x+", limits::kMaxExprBytes / 2) + "x";
  try {
    vdbake::field::compileExpr(source, noFields());
    FAIL() << "compiled";
  } catch (const ExprError& e) {
    EXPECT_EQ(e.offset, 0u);
    EXPECT_EQ(std::string(e.what()), "the expression is 1048577 bytes long; at most 1048576 are allowed");
  }
  // In a recipe, a string that long is refused where it is written.
  EXPECT_EQ(errorOf(exprRecipe(source)),
            "r.toml:9:8: fields.f.expr is a string of 1048577 bytes; at most 1048576 are allowed");
}

// ---- field graphs -------------------------------------------------------------------------------

/// Field i reads field i - 1 (`f{i-1} + 1`); field 0 is `x` (or reads the last field, a cycle).
std::vector<FieldNodePtr> chain(size_t count, bool closeTheLoop, std::vector<std::string>* names) {
  names->clear();
  for (size_t i = 0; i < count; ++i) names->push_back("f" + std::to_string(i));
  FieldLookup lookup;
  lookup.names = *names;
  lookup.find = [count](std::string_view n) -> std::optional<int> {
    return static_cast<int>(std::stoul(std::string(n.substr(1))) % count);
  };
  std::vector<FieldNodePtr> nodes;
  nodes.push_back(vdbake::field::compileExpr(closeTheLoop ? "f" + std::to_string(count - 1) : "x", lookup));
  for (size_t i = 1; i < count; ++i) nodes.push_back(vdbake::field::compileExpr("f" + std::to_string(i - 1) + " + 1", lookup));
  return nodes;
}

TEST(HostileFields, ATenThousandFieldChainOrdersBoundsAndEvaluates) {
  // The cycle check, the order, the bounds and the evaluation walk a path 10,000 deep.
  std::vector<std::string> names;
  const size_t n = 10000;
  const vdbake::field::Program program(names, chain(n, false, &names), {static_cast<int>(n - 1)});
  vdbake::field::ProgramScratch scratch;
  const BlockPositions p = rampPositions();
  const double* const* out = program.evaluate(p, vdbake::field::EvalSettings{}, scratch);
  EXPECT_DOUBLE_EQ(out[n - 1][100], p.x[100] + static_cast<double>(n - 1));
  vdbake::field::BoundsContext box{{0, 0, 0}, {1, 1, 1}, 0, 0, nullptr};
  const auto ranges = program.bounds(box);
  EXPECT_LE(ranges[n - 1].lo, static_cast<double>(n - 1));
  EXPECT_GE(ranges[n - 1].hi, static_cast<double>(n));
  EXPECT_EQ(program.remoteNesting(), 0u);
}

TEST(HostileFields, ACycleThroughTenThousandFieldsIsFound) {
  std::vector<std::string> names;
  try {
    const vdbake::field::Program program(names, chain(10000, true, &names), {0});
    FAIL() << "no cycle found";
  } catch (const vdbake::field::CycleError& e) {
    EXPECT_EQ(e.cycle.size(), 10001u);
    EXPECT_EQ(e.cycle.front(), e.cycle.back());
  }
}

std::string chainRecipe(size_t fields) {
  std::string text = kDomain + kGrid + "[fields.f]\ntype = \"expr\"\nexpr = \"g1 + 1\"\n";
  for (size_t i = 1; i < fields; ++i) {
    text += "[fields.g" + std::to_string(i) + "]\ntype = \"expr\"\nexpr = \"" +
            (i + 1 < fields ? "g" + std::to_string(i + 1) + " * 0.5" : std::string("x")) + "\"\n";
  }
  return text;
}

TEST(HostileFields, TooManyFieldsAreRefusedAtTheFirstOneTooMany) {
  // Located at the first field past the limit in key order (toml++ sorts the keys).
  const std::string error = errorOf(chainRecipe(10000));
  EXPECT_EQ(error.substr(0, 7), "r.toml:");
  EXPECT_NE(error.find(":9: the recipe has 10000 fields; at most 4096 are allowed"), std::string::npos) << error;
  // At the limit, a chain of every field is a recipe.
  EXPECT_EQ(errorOf(chainRecipe(limits::kMaxFields)), "<parsed>");
}

TEST(HostileFields, WarpsNestedTooDeeplyAreRefused) {
  auto warps = [](size_t depth) {
    std::string text = kDomain + kGrid + "[fields.f]\ntype = \"warp\"\nsource = \"w1\"\n";
    for (size_t i = 1; i < depth; ++i)
      text += "[fields.w" + std::to_string(i) + "]\ntype = \"warp\"\nsource = \"w" + std::to_string(i + 1) + "\"\n";
    return text + "[fields.w" + std::to_string(depth) + "]\ntype = \"fbm\"\n";
  };
  EXPECT_EQ(errorOf(warps(limits::kMaxWarpNesting)), "<parsed>");
  EXPECT_EQ(errorOf(warps(200)),
            "r.toml:7:1: fields.f samples fields elsewhere (warps of warps) 200 levels deep; at most 16 are allowed");
}

// ---- strings and suggestions -------------------------------------------------------------------

TEST(HostileStrings, DidYouMeanIsBoundedByTheCandidates) {
  // A 50 MB word once asked for a 6 GB distance table. Now it is no typo of anything.
  const std::string huge(50u << 20, 'a');
  EXPECT_EQ(vdbake::didYouMean(huge, {"noise", "fbm", "turbulence"}), "");
  // Candidates far longer than the word cost nothing either, and close ones are still found.
  EXPECT_EQ(vdbake::didYouMean("turbulance", {huge, "turbulence"}), " (did you mean `turbulence`?)");
  EXPECT_EQ(vdbake::didYouMean("noise", {"nosie"}), " (did you mean `nosie`?)");
}

TEST(HostileStrings, AHugeTypoStringIsRefusedByItsLength) {
  // A 50 MB string value with a typo: refused as a string before any suggestion is sought.
  const std::string typo = repeat("turbulance", 5u << 20);
  const std::string text = kDomain + kGrid + "[fields.f]\ntype = \"" + typo + "\"\n";
  EXPECT_EQ(errorOf(text), "r.toml: the recipe is " + std::to_string(text.size()) + " bytes; at most 16777216 are read");
  // Within the recipe size, the string limit; within both, an abbreviated message.
  const std::string mid = kDomain + kGrid + "[fields.f]\ntype = \"" + repeat("turbulance", 200000) + "\"\n";
  EXPECT_EQ(errorOf(mid), "r.toml:8:8: type is a string of 2000000 bytes; at most 1048576 are allowed");
  const std::string small = kDomain + kGrid + "[fields.f]\ntype = \"" + repeat("turbulance", 30) + "\"\n";
  EXPECT_EQ(errorOf(small), "r.toml:8:8: unknown field type `turbulanceturbulanceturbulanceturbulanceturbulan... (300 bytes)`");
}

// ---- names --------------------------------------------------------------------------------------

TEST(HostileNames, ANameTooLongForAFileIsALocatedError) {
  const std::string text = "name = \"" + std::string(300, 'n') + "\"\n" + kDomain;
  EXPECT_EQ(errorOf(text),
            "r.toml:1:8: name is 300 characters long; at most 128 leave room for the output files' suffixes");
  try {
    vdbake::parseRecipe(exprRecipe("x"), "dir/" + std::string(200, 's') + ".toml", {});
    FAIL() << "parsed";
  } catch (const RecipeError& e) {
    EXPECT_EQ(std::string(e.what()), "dir/" + std::string(200, 's') +
                                         ".toml:1:1: the recipe's file name gives the outputs a stem of 200 "
                                         "characters; at most 128 fit: set a shorter name = \"...\"");
  }
}

// ---- special files ------------------------------------------------------------------------------

class HostileFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    mDir = std::filesystem::temp_directory_path() / ("vdbake_hostile_" + std::to_string(::getpid()));
    std::filesystem::create_directories(mDir);
  }
  void TearDown() override { std::filesystem::remove_all(mDir); }
  std::string loadError(const std::string& path) {
    try {
      vdbake::loadRecipe(path, {});
    } catch (const RecipeError& e) {
      return e.what();
    }
    return "<loaded>";
  }
  std::filesystem::path mDir;
};

TEST_F(HostileFiles, DirectoriesFifosAndDevicesAreRefusedWithoutBlocking) {
  const std::string dir = (mDir / "recipe.toml").string();
  std::filesystem::create_directory(dir);
  EXPECT_EQ(loadError(dir), dir + ": the recipe is a directory, not a file");
  const std::string fifo = (mDir / "fifo.toml").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(loadError(fifo), fifo + ": the recipe is a FIFO (named pipe), not a file");  // would block if opened
  EXPECT_EQ(loadError("/dev/zero"), "/dev/zero: the recipe is a character device, not a file");
  EXPECT_EQ(loadError((mDir / "missing.toml").string()),
            (mDir / "missing.toml").string() + ": cannot read the recipe file (No such file or directory)");
}

TEST_F(HostileFiles, ARecipeFileTooLargeIsRefusedBeforeItIsRead) {
  const std::string path = (mDir / "big.toml").string();
  {
    std::ofstream out(path);
    out << "# " << std::string(limits::kMaxRecipeBytes, 'x') << "\n";
  }
  EXPECT_EQ(loadError(path), path + ": cannot read the recipe file (it is 16777219 bytes; at most 16777216 are read)");
}

}  // namespace
