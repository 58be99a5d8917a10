// Recipe parsing and validation: a valid recipe's contents, and for every kind of bad input a
// RecipeError that starts with the exact "r.toml:LINE:COL: " of the offending value (or
// "--set key=value: ") and says what is wrong.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "recipe/recipe.h"
#include "util/suggest.h"

namespace {

using vdbake::GridKind;
using vdbake::parseRecipe;
using vdbake::Recipe;
using vdbake::RecipeError;

/// Marks the expected error position inside a recipe text; removed before parsing.
constexpr const char* kMark = "@@";

/// A recipe text with the mark removed, and "r.toml:LINE:COL" of where the mark was.
struct Marked {
  std::string text;
  std::string where;
};

Marked mark(const std::string& withMark) {
  const size_t at = withMark.find(kMark);
  EXPECT_NE(at, std::string::npos) << "test recipe has no " << kMark << " mark:\n" << withMark;
  EXPECT_EQ(withMark.find(kMark, at + 1), std::string::npos) << "test recipe has two marks";
  Marked m;
  m.text = withMark;
  if (at == std::string::npos) return m;
  m.text.erase(at, 2);
  int line = 1, col = 1;
  for (size_t i = 0; i < at; ++i) {
    if (withMark[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  m.where = "r.toml:" + std::to_string(line) + ":" + std::to_string(col);
  return m;
}

/// The RecipeError message parsing `text` gives, or a marker string when it parses (or throws
/// anything else, which is a bug in itself: bad input must be a RecipeError).
std::string errorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    parseRecipe(text, "r.toml", overrides);
  } catch (const RecipeError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("<not a RecipeError: ") + e.what() + ">";
  }
  return "<parsed without error>";
}

bool startsWith(const std::string& s, const std::string& prefix) { return s.compare(0, prefix.size(), prefix) == 0; }

/// Parses `withMark` (mark removed) and checks the error starts with the mark's location followed
/// by ": " and contains every one of `says`.
void expectErrorAt(const std::string& withMark, const std::vector<std::string>& says,
                   const std::vector<std::string>& overrides = {}) {
  const Marked m = mark(withMark);
  const std::string msg = errorOf(m.text, overrides);
  EXPECT_TRUE(startsWith(msg, m.where + ": ")) << "expected the error at " << m.where << ", got: " << msg
                                               << "\nrecipe:\n" << m.text;
  for (const auto& s : says) EXPECT_NE(msg.find(s), std::string::npos) << "expected `" << s << "` in: " << msg;
  // One line, so the CLI prints exactly one error line.
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

/// Checks an override error: starts with "--set <arg>: " and contains `says`.
void expectSetError(const std::string& text, const std::string& arg, const std::vector<std::string>& says) {
  const std::string msg = errorOf(text, {arg});
  EXPECT_TRUE(startsWith(msg, "--set " + arg + ": ")) << "got: " << msg;
  for (const auto& s : says) EXPECT_NE(msg.find(s), std::string::npos) << "expected `" << s << "` in: " << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

/// Replaces the first "{}" in `templ` with `value`.
std::string fill(std::string templ, const std::string& value) {
  const size_t at = templ.find("{}");
  EXPECT_NE(at, std::string::npos);
  if (at != std::string::npos) templ.replace(at, 2, value);
  return templ;
}

// A small valid recipe. Line numbers matter to the tests that edit it: keep them.
const std::string kValid = R"(name = "tiny"
seed = 42

[domain]
min = [-1, 0, 0.5]
max = [1, 1, 1.5]
voxel_size = 0.3

[fields.noise]
type = "perlin"
frequency = [1, 2, 3]

[fields.turb]
type = "turbulence"
octaves = 3

[fields.veins]
type = "expr"
expr = "(1 + sin(6*x + turb/0.15)) / 2 + noise"

[grids.density]
field = "noise"
threshold = 0.1

[grids.color]
field = "veins"
ramp = [[0.0, "#000000"], [0.5, [0.25, 0.5, 1.0]], [1.0, "#ffffff"]]

[[preview]]
axis = "x"

[[preview]]
at = 1.0
)";

const std::string kMinimalHead = R"(
[domain]
min = [0, 0, 0]
max = [1, 1, 1]
voxel_size = 0.25
)";

// ---- a valid recipe ---------------------------------------------------------------------------

TEST(RecipeParse, ValidRecipeHasItsValues) {
  const Recipe r = parseRecipe(kValid, "dir/r.toml", {});
  EXPECT_EQ(r.name, "tiny");
  EXPECT_EQ(r.path, "dir/r.toml");
  EXPECT_EQ(r.seed, 42u);
  EXPECT_EQ(r.text, kValid);
  EXPECT_FALSE(r.half);
  EXPECT_EQ(r.domainLocation, "dir/r.toml:4:1");

  // Voxel size 0.3: 2 / 0.3 = 6.67 -> 7 voxels, 1 / 0.3 = 3.33 -> 4; max is rounded up.
  const auto& d = r.domain;
  EXPECT_DOUBLE_EQ(d.voxelSize, 0.3);
  EXPECT_EQ(d.dims[0], 7);
  EXPECT_EQ(d.dims[1], 4);
  EXPECT_EQ(d.dims[2], 4);
  EXPECT_EQ(d.voxelCount(), 7u * 4u * 4u);
  EXPECT_DOUBLE_EQ(d.min[0], -1.0);
  EXPECT_DOUBLE_EQ(d.min[1], 0.0);
  EXPECT_DOUBLE_EQ(d.min[2], 0.5);
  EXPECT_NEAR(d.max[0], -1.0 + 7 * 0.3, 1e-12);
  EXPECT_NEAR(d.max[1], 4 * 0.3, 1e-12);
  EXPECT_NEAR(d.max[2], 0.5 + 4 * 0.3, 1e-12);

  ASSERT_TRUE(r.program);
  EXPECT_EQ(r.program->fieldCount(), 3u);
  EXPECT_EQ(r.program->name(0), "noise");
  EXPECT_EQ(r.program->name(2), "veins");

  // toml++ tables iterate in key order, so the grids are in name order: color, density.
  ASSERT_EQ(r.grids.size(), 2u);
  const auto& color = r.grids[0];
  const auto& density = r.grids[1];
  EXPECT_EQ(density.name, "density");
  EXPECT_EQ(density.kind, GridKind::kScalar);
  EXPECT_EQ(density.field, 0);
  EXPECT_TRUE(density.hasThreshold);
  EXPECT_DOUBLE_EQ(density.threshold, 0.1);
  EXPECT_EQ(density.mask, -1);
  EXPECT_EQ(color.name, "color");
  EXPECT_EQ(color.kind, GridKind::kColor);
  EXPECT_EQ(color.field, 2);
  EXPECT_FALSE(color.hasThreshold);
  EXPECT_EQ(color.mask, 1) << "color without a threshold follows density";

  const auto& stops = color.ramp.stops();
  ASSERT_EQ(stops.size(), 3u);
  EXPECT_DOUBLE_EQ(stops[1].position, 0.5);
  EXPECT_FLOAT_EQ(stops[0].color[0], 0.0f);
  EXPECT_FLOAT_EQ(stops[1].color[0], 0.25f);  // [r, g, b] is linear, taken as is
  EXPECT_FLOAT_EQ(stops[1].color[2], 1.0f);
  EXPECT_FLOAT_EQ(stops[2].color[1], 1.0f);  // #ffffff

  ASSERT_EQ(r.previews.size(), 2u);
  EXPECT_EQ(r.previews[0].axis, 0);
  EXPECT_NEAR(r.previews[0].at, 0.5 * (d.min[0] + d.max[0]), 1e-12) << "default at: middle of the rounded domain";
  EXPECT_EQ(r.previews[1].axis, 2) << "default axis is z";
  EXPECT_DOUBLE_EQ(r.previews[1].at, 1.0);
}

TEST(RecipeParse, NameDefaultsToFileStemAndOutputHalf) {
  const std::string text = "[output]\nhalf = true\n" + kMinimalHead +
                           "[fields.c]\ntype = \"constant\"\nvalue = 1\n[grids.density]\nfield = \"c\"\n";
  const Recipe r = parseRecipe(text, "some/dir/stone.v2.toml", {});
  EXPECT_EQ(r.name, "stone.v2");
  EXPECT_TRUE(r.half);
  EXPECT_EQ(r.seed, 0u);
  EXPECT_TRUE(r.previews.empty());
  EXPECT_EQ(r.domain.dims[0], 4);
}

TEST(RecipeParse, WholeVoxelCountsAreNotRoundedUp) {
  // 0.3 / 0.1 is 2.9999999999999996 and 0.7 / 0.1 is 6.999999999999999: 3 and 7 voxels.
  const std::string text = R"(
[domain]
min = [0, 0, 0]
max = [0.3, 0.7, 1]
voxel_size = 0.1
[fields.c]
type = "constant"
[grids.density]
field = "c"
)";
  const Recipe r = parseRecipe(text, "r.toml", {});
  EXPECT_EQ(r.domain.dims[0], 3);
  EXPECT_EQ(r.domain.dims[1], 7);
  EXPECT_EQ(r.domain.dims[2], 10);
}

TEST(RecipeParse, ResolutionIsVoxelsAlongTheLongestSide) {
  const std::string text = R"(
[domain]
min = [0, 0, 0]
max = [2, 1, 0.3]
resolution = 8
[fields.c]
type = "constant"
[grids.density]
field = "c"
)";
  const Recipe r = parseRecipe(text, "r.toml", {});
  EXPECT_DOUBLE_EQ(r.domain.voxelSize, 0.25);
  EXPECT_EQ(r.domain.dims[0], 8);
  EXPECT_EQ(r.domain.dims[1], 4);
  EXPECT_EQ(r.domain.dims[2], 2);
  EXPECT_DOUBLE_EQ(r.domain.max[2], 0.5);
}

TEST(RecipeParse, MasksDefaultAndExplicit) {
  const std::string text = kMinimalHead + R"(
[fields.c]
type = "constant"
[grids.temperature]
field = "c"
[grids.flame]
field = "c"
threshold = 0.5
[grids.density]
field = "c"
[grids.color]
field = "c"
mask = "temperature"
ramp = [[0, "#ff0000"]]
)";
  const Recipe r = parseRecipe(text, "r.toml", {});
  ASSERT_EQ(r.grids.size(), 4u);
  auto indexOf = [&](const std::string& name) {
    for (size_t i = 0; i < r.grids.size(); ++i)
      if (r.grids[i].name == name) return static_cast<int>(i);
    return -1;
  };
  const int density = indexOf("density"), temperature = indexOf("temperature");
  ASSERT_GE(density, 0);
  ASSERT_GE(temperature, 0);
  EXPECT_EQ(r.grids[temperature].mask, density) << "temperature follows density";
  EXPECT_EQ(r.grids[indexOf("flame")].mask, -1) << "a grid with its own threshold does not follow density";
  EXPECT_EQ(r.grids[density].mask, -1) << "density never masks itself";
  EXPECT_EQ(r.grids[indexOf("color")].mask, temperature) << "an explicit mask wins";
}

TEST(RecipeParse, NoDensityMeansNoDefaultMask) {
  const std::string text = kMinimalHead + R"(
[fields.c]
type = "constant"
[grids.color]
field = "c"
ramp = [[0, "#ff0000"]]
)";
  const Recipe r = parseRecipe(text, "r.toml", {});
  ASSERT_EQ(r.grids.size(), 1u);
  EXPECT_EQ(r.grids[0].mask, -1);
}

TEST(RecipeParse, HashDependsOnTextAndOverrides) {
  const Recipe a = parseRecipe(kValid, "r.toml", {});
  const Recipe b = parseRecipe(kValid, "other.toml", {});
  const Recipe c = parseRecipe(kValid, "r.toml", {"seed=1"});
  const Recipe d = parseRecipe(kValid + "# comment\n", "r.toml", {});
  EXPECT_EQ(a.hash.size(), 16u);
  EXPECT_EQ(a.hash, b.hash);
  EXPECT_NE(a.hash, c.hash);
  EXPECT_NE(a.hash, d.hash);
  EXPECT_EQ(c.overrides, std::vector<std::string>{"seed=1"});
}

// ---- TOML syntax and unknown keys -------------------------------------------------------------

TEST(RecipeErrors, TomlSyntaxError) {
  const std::string msg = errorOf("seed = 1\n[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1\nvoxel_size = 0.1\n");
  EXPECT_TRUE(startsWith(msg, "r.toml:4:") || startsWith(msg, "r.toml:5:")) << msg;
  EXPECT_NE(msg.find("r.toml:"), std::string::npos);
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;

  // A bare `=` with no value: position of the problem on its line.
  expectErrorAt("name = \"a\"\nseed = @@\n", {});
  // Redefinition of a key.
  const std::string dup = errorOf("seed = 1\nseed = 2\n");
  EXPECT_TRUE(startsWith(dup, "r.toml:2:")) << dup;
}

TEST(RecipeErrors, MissingTables) {
  EXPECT_EQ(errorOf("seed = 1\n"), "r.toml:1:1: the recipe needs a [domain] table");
  EXPECT_EQ(errorOf(kMinimalHead), "r.toml:1:1: the recipe needs a [fields] table");
  EXPECT_EQ(errorOf(kMinimalHead + "[fields.c]\ntype = \"constant\"\n"), "r.toml:1:1: the recipe needs a [grids] table");
  expectErrorAt("fields = @@{}\n" + kMinimalHead + "[grids.density]\nfield = \"c\"\n", {"[fields] is empty"});
}

TEST(RecipeErrors, UnknownTopLevelKey) {
  expectErrorAt("name = \"a\"\n@@seeed = 1\n" + kMinimalHead,
                {"unknown key `seeed` in the recipe", "(did you mean `seed`?)"});
}

TEST(RecipeErrors, UnknownDomainKey) {
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n@@voxelsize = 0.1\n",
                {"unknown key `voxelsize` in [domain]", "(did you mean `voxel_size`?)"});
}

TEST(RecipeErrors, UnknownFieldKey) {
  expectErrorAt(kMinimalHead + "[fields.f]\ntype = \"turbulence\"\n@@octave = 3\n[grids.density]\nfield = \"f\"\n",
                {"unknown key `octave` in [fields.f] (type turbulence)", "(did you mean `octaves`?)"});
}

TEST(RecipeErrors, UnknownGridKey) {
  expectErrorAt(kMinimalHead + "[fields.c]\ntype = \"constant\"\n[grids.density]\nfield = \"c\"\n@@treshold = 0.1\n",
                {"unknown key `treshold` in [grids.density]", "(did you mean `threshold`?)"});
}

TEST(RecipeErrors, UnknownPreviewKey) {
  expectErrorAt(kMinimalHead + "[fields.c]\ntype = \"constant\"\n[grids.density]\nfield = \"c\"\n[[preview]]\n@@axs = \"z\"\n",
                {"unknown key `axs` in [[preview]]", "(did you mean `axis`?)"});
}

TEST(RecipeErrors, UnknownKeyFarFromAnyGivesNoSuggestion) {
  const Marked m = mark("[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n@@completely_unrelated = 1\n");
  const std::string msg = errorOf(m.text);
  EXPECT_TRUE(startsWith(msg, m.where + ": unknown key `completely_unrelated` in [domain]")) << msg;
  EXPECT_EQ(msg.find("did you mean"), std::string::npos) << msg;
}

// ---- types -------------------------------------------------------------------------------------

TEST(RecipeErrors, StringForANumber) {
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nvoxel_size = @@\"0.1\"\n",
                {"domain.voxel_size must be a number, not a string"});
  expectErrorAt(kMinimalHead + "[fields.c]\ntype = \"constant\"\nvalue = @@\"one\"\n[grids.density]\nfield = \"c\"\n",
                {"fields.c.value must be a number, not a string"});
}

TEST(RecipeErrors, FloatForAnInteger) {
  expectErrorAt(kMinimalHead + "[fields.f]\ntype = \"checker\"\ndims = @@3.0\n[grids.density]\nfield = \"f\"\n",
                {"fields.f.dims must be an integer", "without the decimal point"});
  expectErrorAt(kMinimalHead + "[fields.f]\ntype = \"checker\"\ndims = @@2.5\n[grids.density]\nfield = \"f\"\n",
                {"fields.f.dims must be an integer, not a number"});
  expectErrorAt("seed = @@1.5\n" + kMinimalHead, {"seed must be an integer"});
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nresolution = @@64.0\n",
                {"domain.resolution must be an integer"});
}

TEST(RecipeErrors, OtherWrongTypes) {
  expectErrorAt("domain = @@3\n", {"domain must be a table, not an integer"});
  expectErrorAt(kMinimalHead + "[fields.c]\ntype = \"stripes\"\nsmooth = @@1\n[grids.density]\nfield = \"c\"\n",
                {"fields.c.smooth must be true or false, not an integer"});
  expectErrorAt(kMinimalHead + "[fields.c]\ntype = @@3\n[grids.density]\nfield = \"c\"\n",
                {"type must be a string, not an integer"});
  expectErrorAt(kMinimalHead + "[fields.c]\ntype = \"fbm\"\nbasis = @@\"perlinn\"\n[grids.density]\nfield = \"c\"\n",
                {"fields.c.basis = \"perlinn\" is not one of: perlin, simplex, value_cell", "(did you mean `perlin`?)"});
}

TEST(RecipeErrors, ArrayOfTwoForAVec3) {
  expectErrorAt("[domain]\nmin = @@[0, 0]\nmax = [1, 1, 1]\nvoxel_size = 0.1\n",
                {"domain.min must be an array of 3 numbers"});
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = @@[1, 1, 1, 1]\nvoxel_size = 0.1\n",
                {"domain.max must be an array of 3 numbers"});
  expectErrorAt(kMinimalHead + "[fields.n]\ntype = \"perlin\"\nfrequency = @@[1, 2]\n[grids.density]\nfield = \"n\"\n",
                {"fields.n.frequency must be a number or an array of 3 numbers"});
  // A vec3 element of the wrong type points at the element.
  expectErrorAt("[domain]\nmin = [0, @@\"0\", 0]\nmax = [1, 1, 1]\nvoxel_size = 0.1\n",
                {"domain.min[1] must be a number, not a string"});
}

TEST(RecipeParse, Vec3AcceptsOneNumberForParameters) {
  const std::string text = kMinimalHead + "[fields.n]\ntype = \"perlin\"\nfrequency = 3\nshift = [1, 2, 3]\n"
                                          "[grids.density]\nfield = \"n\"\n";
  EXPECT_NO_THROW(parseRecipe(text, "r.toml", {}));
  // But the domain corners must be arrays.
  expectErrorAt("[domain]\nmin = @@0\nmax = [1, 1, 1]\nvoxel_size = 0.1\n", {"domain.min must be an array of 3 numbers"});
}

// ---- ranges ------------------------------------------------------------------------------------

TEST(RecipeErrors, OctavesOutOfRange) {
  const std::string templ = kMinimalHead + "[fields.f]\ntype = \"turbulence\"\noctaves = @@{}\n[grids.density]\nfield = \"f\"\n";
  expectErrorAt(fill(templ, "-0.5"), {"fields.f.octaves = -0.5 is out of range [0, 64]"});
  expectErrorAt(fill(templ, "65"), {"fields.f.octaves = 65 is out of range [0, 64]"});
  expectErrorAt(fill(templ, "64.5"), {"fields.f.octaves = 64.5 is out of range [0, 64]"});
  expectErrorAt(fill(templ, "-1"), {"out of range"});
  EXPECT_EQ(errorOf(mark(fill(templ, "64")).text), "<parsed without error>");
  EXPECT_EQ(errorOf(mark(fill(templ, "2.5")).text), "<parsed without error>");  // fractional octaves
  // The multifractals need at least one whole octave.
  const std::string multi = kMinimalHead + "[fields.f]\ntype = \"ridged_multifractal\"\noctaves = @@{}\n[grids.density]\nfield = \"f\"\n";
  expectErrorAt(fill(multi, "0.5"), {"fields.f.octaves = 0.5 is out of range [1, 64]"});
}

TEST(RecipeErrors, VoxelSizeNotPositive) {
  const std::string templ = "[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nvoxel_size = @@{}\n";
  expectErrorAt(fill(templ, "-0.1"), {"domain.voxel_size = -0.1 is out of range"});
  expectErrorAt(fill(templ, "0"), {"domain.voxel_size must be positive"});
  expectErrorAt(fill(templ, "0.0"), {"domain.voxel_size must be positive"});
  expectErrorAt(fill(templ, "-0.0"), {"domain.voxel_size must be positive"});
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nresolution = @@0\n", {"domain.resolution = 0 is out of range"});
}

TEST(RecipeErrors, LacunarityAndOtherFloatRanges) {
  expectErrorAt(kMinimalHead + "[fields.f]\ntype = \"fbm\"\nlacunarity = @@0.5\n[grids.density]\nfield = \"f\"\n",
                {"fields.f.lacunarity = 0.5 is out of range [1, 16]"});
  expectErrorAt(kMinimalHead + "[fields.f]\ntype = \"fbm\"\ngain = @@2.5\n[grids.density]\nfield = \"f\"\n",
                {"fields.f.gain = 2.5 is out of range [0, 2]"});
  expectErrorAt(kMinimalHead + "[fields.c]\ntype = \"checker\"\ndims = @@4\n[grids.density]\nfield = \"c\"\n",
                {"fields.c.dims = 4 is out of range [2, 3]"});
  expectErrorAt(kMinimalHead + "[fields.n]\ntype = \"perlin\"\nfrequency = [1, @@-2, 1]\n[grids.density]\nfield = \"n\"\n",
                {"fields.n.frequency[1] = -2 is out of range"});
  expectErrorAt("seed = @@4294967296\n" + kMinimalHead, {"seed = 4294967296 is out of range [0, 4294967295]"});
  expectErrorAt("seed = @@-1\n" + kMinimalHead, {"seed = -1 is out of range"});
}

TEST(RecipeErrors, PreviewOutsideTheDomain) {
  const std::string head = kMinimalHead + "[fields.c]\ntype = \"constant\"\n[grids.density]\nfield = \"c\"\n";
  expectErrorAt(head + "[[preview]]\naxis = \"y\"\nat = @@1.5\n", {"preview.at = 1.5 is out of range [0, 1]"});
  expectErrorAt(head + "[[preview]]\naxis = @@\"w\"\n", {"preview.axis = \"w\" is not one of: x, y, z"});
  expectErrorAt("preview = @@3\n" + head, {"preview must be an array of tables"});
  expectErrorAt("preview = [@@1]\n" + head, {"preview must be a table, not an integer"});
}

// NaN and infinities, written as TOML nan / inf, in every kind of numeric field.
TEST(RecipeErrors, NanAndInfinityAreRejectedEverywhere) {
  const std::string fieldsAndGrids = R"(
[fields.f]
type = "marble"
k1 = %K1%
w = %W%
lacunarity = %LAC%
frequency = %FREQ%
shift = [0, %OFF%, 0]
octaves = %OCT%
[fields.c]
type = "constant"
value = %VALUE%
[grids.density]
field = "f"
threshold = %TH%
[grids.color]
field = "c"
ramp = [[%POS%, "#000000"], [1, [0, %RGB%, 0]]]
[[preview]]
at = %AT%
)";
  const std::string templ = "seed = %SEED%\n[domain]\nmin = [%MIN%, 0, 0]\nmax = [1, %MAX%, 1]\nvoxel_size = %VS%\n" +
                            fieldsAndGrids;
  // Each placeholder with its valid value and what the message calls it.
  struct Slot {
    const char* placeholder;
    const char* valid;
    const char* name;
  };
  const std::vector<Slot> slots = {
      {"%SEED%", "1", "seed"},           {"%MIN%", "0", "domain.min[0]"},
      {"%MAX%", "1", "domain.max[1]"},   {"%VS%", "0.25", "domain.voxel_size"},
      {"%K1%", "8", "fields.f.k1"},      {"%W%", "0.2", "fields.f.w"},
      {"%LAC%", "2", "fields.f.lacunarity"}, {"%FREQ%", "2", "fields.f.frequency"},
      {"%OFF%", "0", "fields.f.shift[1]"},  {"%OCT%", "2", "fields.f.octaves"},
      {"%VALUE%", "1", "fields.c.value"},    {"%TH%", "0.1", "grids.density.threshold"},
      {"%POS%", "0", "ramp position"},       {"%RGB%", "0.5", "ramp color[1]"},
      {"%AT%", "0.5", "preview.at"},
  };
  auto substitute = [&](const std::string& target, const std::string& value) {
    std::string s = templ;
    for (const auto& slot : slots) {
      const size_t at = s.find(slot.placeholder);
      EXPECT_NE(at, std::string::npos) << slot.placeholder;
      const std::string v = slot.placeholder == target ? std::string(kMark) + value : std::string(slot.valid);
      s.replace(at, std::string(slot.placeholder).size(), v);
    }
    return s;
  };
  // The template with all valid values parses.
  {
    std::string s = substitute("", "");
    EXPECT_EQ(errorOf(s), "<parsed without error>");
  }
  for (const auto& slot : slots) {
    for (const char* bad : {"nan", "+nan", "-nan", "inf", "+inf", "-inf"}) {
      SCOPED_TRACE(std::string(slot.placeholder) + " = " + bad);
      const bool isInt = std::string(slot.name) == "seed";
      expectErrorAt(substitute(slot.placeholder, bad),
                    {std::string(slot.name) + (isInt ? " must be an integer" : " must be finite")});
    }
  }
}

TEST(RecipeErrors, NanResolution) {
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nresolution = @@nan\n", {"domain.resolution must be an integer"});
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nresolution = @@inf\n", {"domain.resolution must be an integer"});
}

// ---- the domain --------------------------------------------------------------------------------

TEST(RecipeErrors, EmptyOrInvertedDomain) {
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = @@[1, 0, 1]\nvoxel_size = 0.1\n",
                {"domain.max must exceed domain.min on every axis (y: 0 .. 0)"});
  expectErrorAt("[domain]\nmin = [0, 0, 5]\nmax = @@[1, 1, -5]\nvoxel_size = 0.1\n",
                {"domain.max must exceed domain.min on every axis (z: 5 .. -5)"});
  expectErrorAt("@@[domain]\nmin = [0, 0, 0]\nvoxel_size = 0.1\n", {"[domain] needs min = [x, y, z] and max = [x, y, z]"});
}

TEST(RecipeErrors, BothOrNeitherVoxelSizeAndResolution) {
  expectErrorAt("@@[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nvoxel_size = 0.1\nresolution = 10\n",
                {"[domain] needs exactly one of voxel_size", "or resolution"});
  expectErrorAt("seed = 1\n@@[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\n", {"[domain] needs exactly one of voxel_size"});
}

TEST(RecipeErrors, TooManyVoxelsAlongOneAxis) {
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = [1e10, 1, 1]\nvoxel_size = @@1\n",
                {"the domain is 1e+10 voxels along x", "at most 1073741824 fit a VDB index"});
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nvoxel_size = @@1e-300\n", {"voxels along x", "at most 1073741824"});
  expectErrorAt("[domain]\nmin = [0, 0, 0]\nmax = [1, 1, 1]\nresolution = @@1073741825\n", {"out of range"});
  // Exactly at the limit along one axis is allowed (the product is the memory check's business).
  const std::string atLimit = "[domain]\nmin = [0, 0, 0]\nmax = [1073741824, 1, 1]\nvoxel_size = 1\n"
                              "[fields.c]\ntype = \"constant\"\n[grids.density]\nfield = \"c\"\n";
  const Recipe r = parseRecipe(atLimit, "r.toml", {});
  EXPECT_EQ(r.domain.dims[0], int64_t{1} << 30);
  EXPECT_EQ(r.domain.dims[1], 1);
}

// ---- fields, grids and references ----------------------------------------------------------------

TEST(RecipeErrors, UnknownFieldType) {
  expectErrorAt(kMinimalHead + "[fields.n]\ntype = @@\"perln\"\n[grids.density]\nfield = \"n\"\n",
                {"unknown field type `perln`", "(did you mean `perlin`?)"});
  expectErrorAt(kMinimalHead + "[fields.n]\ntype = @@\"marbel\"\n[grids.density]\nfield = \"n\"\n",
                {"unknown field type `marbel`", "(did you mean `marble`?)"});
  expectErrorAt(kMinimalHead + "@@[fields.n]\nfrequency = 1\n[grids.density]\nfield = \"n\"\n",
                {"[fields.n] needs type = \"<kind>\""});
  expectErrorAt(kMinimalHead + "@@[fields.n]\ntype = \"expr\"\n[grids.density]\nfield = \"n\"\n",
                {"[fields.n] needs `expr`"});
  expectErrorAt(kMinimalHead + "[fields]\nn = @@3\n[grids.density]\nfield = \"n\"\n",
                {"fields.n must be a table, not an integer"});
}

TEST(RecipeErrors, GridReferencesMissingField) {
  expectErrorAt(kMinimalHead + "[fields.noise]\ntype = \"perlin\"\n[grids.density]\nfield = @@\"noize\"\n",
                {"grids.density.field refers to no field `noize`", "(did you mean `noise`?)"});
  expectErrorAt(kMinimalHead + "[fields.noise]\ntype = \"perlin\"\n@@[grids.density]\nthreshold = 0.5\n",
                {"[grids.density] needs field = "});
}

TEST(RecipeErrors, UnknownGridName) {
  expectErrorAt(kMinimalHead + "[fields.c]\ntype = \"constant\"\n[grids.@@densty]\nfield = \"c\"\n",
                {"unknown grid `densty`", "(did you mean `density`?)"});
  expectErrorAt(kMinimalHead + "[fields.c]\ntype = \"constant\"\n[grids]\n@@smoke = { field = \"c\" }\n",
                {"unknown grid `smoke`; grids are density, color, temperature, flame, velocity, gradient"});
  // A vector grid takes three fields.
  expectErrorAt(kMinimalHead + "[fields.c]\ntype = \"constant\"\n[grids.velocity]\nfields = @@[\"c\", \"c\"]\n",
                {"[grids.velocity] needs fields = ["});
}

// Every grid of the grid-type table parses with its kind, takes exactly its keys, and follows
// its default mask: the parser decides nothing by a grid's name.
TEST(GridTypes, TheParserFollowsTheTable) {
  ASSERT_EQ(vdbake::gridNames().front(), vdbake::primaryGridName());
  const std::string fields = "[fields.c]\ntype = \"constant\"\n";
  for (const vdbake::GridType& t : vdbake::gridTypes()) {
    SCOPED_TRACE(t.name);
    const bool vector = t.kind == GridKind::kVector;
    std::string body = vector ? "fields = [\"c\", \"c\", \"c\"]\n" : "field = \"c\"\n";
    if (t.kind == GridKind::kColor) body += "ramp = \"blackbody\"\n";
    const std::string density = "[grids.density]\nfield = \"c\"\n";
    const std::string own = "[grids." + t.name + "]\n" + body;
    const Recipe r = parseRecipe(kMinimalHead + fields + (t.name == "density" ? "" : density) + own, "r.toml", {});
    auto named = [&](const std::string& name) {
      return std::find_if(r.grids.begin(), r.grids.end(), [&](const vdbake::GridSpec& s) { return s.name == name; });
    };
    ASSERT_NE(named(t.name), r.grids.end());
    const vdbake::GridSpec& g = *named(t.name);
    EXPECT_EQ(g.kind, t.kind);
    const int mask = t.defaultMask.empty() ? -1 : static_cast<int>(named(t.defaultMask) - r.grids.begin());
    EXPECT_EQ(g.mask, mask) << "default mask " << t.defaultMask;
    for (const char* key : {"field", "fields", "threshold", "ramp", "interpolation", "mask"}) {
      const bool allowed = std::find(t.keys.begin(), t.keys.end(), key) != t.keys.end();
      const std::string error = errorOf(kMinimalHead + fields + "[grids." + t.name + "]\n" + key + " = 1\n");
      EXPECT_EQ(error.find("unknown key `" + std::string(key) + "`") == std::string::npos, allowed) << key << ": " << error;
    }
  }
}

TEST(RecipeErrors, BadMasks) {
  const std::string head = kMinimalHead + "[fields.c]\ntype = \"constant\"\n";
  expectErrorAt(head + "[grids.density]\nfield = \"c\"\nmask = @@\"density\"\n",
                {"grids.density.mask must name another scalar grid"});
  expectErrorAt(head + "[grids.density]\nfield = \"c\"\nmask = @@\"flame\"\n", {"must name another scalar grid"});
  expectErrorAt(head + "[grids.color]\nfield = \"c\"\nramp = [[0, \"#000000\"]]\n[grids.density]\nfield = \"c\"\nmask = @@\"color\"\n",
                {"must name another scalar grid"});
  expectErrorAt(head + "[grids.flame]\nfield = \"c\"\nmask = \"temperature\"\n[grids.temperature]\nfield = \"c\"\n"
                       "[grids.density]\nfield = \"c\"\nmask = @@\"flame\"\n",
                {"grids.flame has a mask itself; masks do not chain"});
}

TEST(RecipeErrors, CycleBetweenExprFields) {
  expectErrorAt(kMinimalHead + "@@[fields.a]\ntype = \"expr\"\nexpr = \"b + 1\"\n[fields.b]\ntype = \"expr\"\nexpr = \"a * 2\"\n"
                               "[grids.density]\nfield = \"a\"\n",
                {"fields depend on each other in a cycle: a -> b -> a"});
  // Fields are searched in name order, so the cycle is reported from a whichever grid reads it.
  expectErrorAt(kMinimalHead + "@@[fields.a]\ntype = \"expr\"\nexpr = \"b + 1\"\n[fields.b]\ntype = \"expr\"\nexpr = \"a * 2\"\n"
                               "[grids.density]\nfield = \"b\"\n",
                {"cycle: a -> b -> a"});
}

TEST(RecipeErrors, SelfReference) {
  expectErrorAt(kMinimalHead + "@@[fields.a]\ntype = \"expr\"\nexpr = \"a + 1\"\n[grids.density]\nfield = \"a\"\n",
                {"cycle: a -> a"});
}

TEST(RecipeErrors, CycleBetweenUnusedFields) {
  // A cycle no grid reaches is still a broken recipe.
  const std::string msg = errorOf(kMinimalHead + "[fields.c]\ntype = \"constant\"\n"
                                                 "[fields.a]\ntype = \"expr\"\nexpr = \"b + 1\"\n"
                                                 "[fields.b]\ntype = \"expr\"\nexpr = \"a * 2\"\n"
                                                 "[grids.density]\nfield = \"c\"\n");
  EXPECT_NE(msg.find("cycle"), std::string::npos) << msg;
}

TEST(RecipeErrors, ExprSyntaxErrorColumn) {
  const std::string tail = "[grids.density]\nfield = \"v\"\n";
  const std::string head = kMinimalHead + "[fields.v]\ntype = \"expr\"\n";
  expectErrorAt(head + "expr = \"1 + @@* 2\"\n" + tail, {"expected an expression"});
  expectErrorAt(head + "expr = '1 + @@* 2'\n" + tail, {"expected an expression"});
  expectErrorAt(head + "expr   =   \"sin(x) @@^ 2\"\n" + tail, {"use pow(a, b)"});
  expectErrorAt(head + "expr = \"@@\"\n" + tail, {"empty expression"});
  expectErrorAt(head + "expr = \"sin@@(x\"\n" + tail, {"never closed"});
  // Multi-line strings: lines inside the string are counted...
  expectErrorAt(head + "expr = \"\"\"1 +\n  sin(x) +\n  @@* 2\n\"\"\"\n" + tail, {"expected an expression"});
  // Inline table.
  expectErrorAt(kMinimalHead + "[fields]\nv = { type = \"expr\", expr = \"x @@= 1\" }\n" + tail,
                {"`=` is not an operator; did you mean `==`?"});
}

TEST(RecipeErrors, ExprErrorInMultiLineStringAfterTrimmedNewline) {
  // TOML drops the newline right after opening triple quotes; the text then starts on the next
  // line of the file, and the error must point there.
  const std::string tail = "[grids.density]\nfield = \"v\"\n";
  const std::string head = kMinimalHead + "[fields.v]\ntype = \"expr\"\n";
  expectErrorAt(head + "expr = \"\"\"\n1 +\n  sin(x) +\n  @@* 2\n\"\"\"\n" + tail, {"expected an expression"});
  expectErrorAt(head + "expr = '''\n  x + @@$\n'''\n" + tail, {"unexpected character `$`"});
}

TEST(RecipeErrors, ExprUnknownIdentifier) {
  const std::string head = kMinimalHead + "[fields.noise]\ntype = \"perlin\"\n[fields.v]\ntype = \"expr\"\n";
  const std::string tail = "[grids.density]\nfield = \"v\"\n";
  expectErrorAt(head + "expr = \"2 * @@noize + x\"\n" + tail, {"unknown name `noize`", "(did you mean `noise`?)"});
  expectErrorAt(head + "expr = \"noise + @@tauu\"\n" + tail, {"unknown name `tauu`", "(did you mean `tau`?)"});
  expectErrorAt(head + "expr = \"@@sinn(x)\"\n" + tail, {"unknown function `sinn`"});
}

TEST(RecipeErrors, ExprErrorColumnCountsSourceNotUnescapedText) {
  // The position is of the recipe's text, not of the string TOML decoded from it.
  const std::string head = kMinimalHead + "[fields.v]\ntype = \"expr\"\n";
  const std::string tail = "[grids.density]\nfield = \"v\"\n";
  // \u0031 is "1" but 6 bytes of source.
  expectErrorAt(head + "expr = \"\\u0031 + @@* 2\"\n" + tail, {"expected an expression"});
  // A line-ending backslash joins lines and drops the leading whitespace of the next one.
  expectErrorAt(head + "expr = \"\"\"1 + \\\n    @@* 2\"\"\"\n" + tail, {"expected an expression"});
  // CRLF line endings: TOML hands the string over with LF only.
  expectErrorAt(head + "expr = \"\"\"1 +\r\n  sin(x) +\r\n  @@* 2\"\"\"\r\n" + tail, {"expected an expression"});
}

TEST(RecipeErrors, RampErrors) {
  const std::string head = kMinimalHead + "[fields.c]\ntype = \"constant\"\n[grids.color]\nfield = \"c\"\n";
  expectErrorAt(head + "ramp = [[0.5, \"#000000\"], [@@0.2, \"#ffffff\"]]\n", {"ramp positions must be in increasing order"});
  expectErrorAt(head + "ramp = [[0.0, @@\"#12345\"]]\n", {"ramp color must be \"#rrggbb\""});
  expectErrorAt(head + "ramp = [[0.0, \"#000000\"], [1.0, @@\"#gg0000\"]]\n", {"ramp color must be \"#rrggbb\""});
  expectErrorAt(head + "ramp = [[0.0, @@\"000000\"]]\n", {"ramp color must be"});
  expectErrorAt(head + "ramp = [[0.0, @@[1, 0]]]\n", {"ramp color must be an array of 3 numbers"});
  expectErrorAt(head + "ramp = [@@[0.0]]\n", {"each ramp stop is [position, color]"});
  expectErrorAt(head + "ramp = @@[]\n", {"ramp must be a non-empty array"});
  expectErrorAt(head + "ramp = [[@@\"0\", \"#000000\"]]\n", {"ramp position must be a number, not a string"});
  expectErrorAt(head + "ramp = [[0, \"#000000\"]]\ninterpolation = @@\"smoth\"\n",
                {"interpolation = \"smoth\" is not one of: constant, linear, smooth", "(did you mean `smooth`?)"});
  expectErrorAt("seed = 0\n" + kMinimalHead + "[fields.c]\ntype = \"constant\"\n@@[grids.color]\nfield = \"c\"\n",
                {"[grids.color] needs ramp = "});
  // Equal positions are a hard step, allowed.
  EXPECT_EQ(errorOf(head + "ramp = [[0.5, \"#000000\"], [0.5, \"#ffffff\"]]\n"), "<parsed without error>");
}

TEST(RecipeErrors, ReservedAndInvalidFieldNames) {
  expectErrorAt(kMinimalHead + "[fields.@@x]\ntype = \"constant\"\n[grids.density]\nfield = \"x\"\n",
                {"field name `x` is reserved by expr"});
  expectErrorAt(kMinimalHead + "[fields.@@pi]\ntype = \"constant\"\n[grids.density]\nfield = \"pi\"\n",
                {"field name `pi` is reserved by expr"});
  expectErrorAt(kMinimalHead + "[fields.@@\"a b\"]\ntype = \"constant\"\n[grids.density]\nfield = \"a b\"\n",
                {"field name `a b` must be an identifier"});
  expectErrorAt(kMinimalHead + "[fields.@@2a]\ntype = \"constant\"\n[grids.density]\nfield = \"2a\"\n",
                {"must be an identifier"});
  // Not reserved: names that merely start like a builtin.
  EXPECT_EQ(errorOf(kMinimalHead + "[fields.xx]\ntype = \"constant\"\n[fields.pie]\ntype = \"expr\"\nexpr = \"xx + pi\"\n"
                                   "[grids.density]\nfield = \"pie\"\n"),
            "<parsed without error>");
}

TEST(RecipeErrors, BadName) {
  expectErrorAt("name = @@\"../evil\"\n" + kMinimalHead, {"name must be usable as a file name"});
  expectErrorAt("name = @@\"\"\n" + kMinimalHead, {"name must be usable as a file name"});
  expectErrorAt("name = @@\".hidden\"\n" + kMinimalHead, {"name must be usable as a file name"});
}

// ---- --set overrides ----------------------------------------------------------------------------

TEST(RecipeOverrides, ValidOverridesChangeValues) {
  const Recipe base = parseRecipe(kValid, "r.toml", {});
  const Recipe r = parseRecipe(kValid, "r.toml",
                               {"domain.voxel_size=0.5", "seed=7", "grids.density.threshold=0.75",
                                "preview.1.at=0.75", "preview.0.axis=\"y\"", "preview.0.at=0.6", "name=other"});
  EXPECT_EQ(base.domain.dims[0], 7);
  EXPECT_DOUBLE_EQ(r.domain.voxelSize, 0.5);
  EXPECT_EQ(r.domain.dims[0], 4);
  EXPECT_EQ(r.domain.dims[1], 2);
  EXPECT_EQ(r.seed, 7u);
  EXPECT_DOUBLE_EQ(r.grids[1].threshold, 0.75);
  EXPECT_EQ(r.previews[0].axis, 1);
  EXPECT_DOUBLE_EQ(r.previews[0].at, 0.6) << "a new key in an existing table";
  EXPECT_DOUBLE_EQ(r.previews[1].at, 0.75);
  EXPECT_EQ(r.name, "other") << "a bare word is taken as a string";
  // The recipe text itself is untouched.
  EXPECT_EQ(r.text, kValid);
  // Later overrides win.
  EXPECT_EQ(parseRecipe(kValid, "r.toml", {"seed=1", "seed=2"}).seed, 2u);
}

TEST(RecipeOverrides, OverrideCanSwitchVoxelSizeToResolution) {
  // Replacing a whole table via an inline table.
  const Recipe r = parseRecipe(kValid, "r.toml", {"domain={min=[0,0,0], max=[1,1,1], resolution=5}"});
  EXPECT_DOUBLE_EQ(r.domain.voxelSize, 0.2);
  EXPECT_EQ(r.domain.dims[2], 5);
}

TEST(RecipeOverrides, BadValue) {
  expectSetError(kValid, "fields.turb.octaves=-1", {"fields.turb.octaves = -1 is out of range [0, 64]"});
  expectSetError(kValid, "domain.voxel_size=abc", {"domain.voxel_size must be a number, not a string"});
  expectSetError(kValid, "domain.voxel_size=-1", {"out of range"});
  expectSetError(kValid, "domain.voxel_size=nan", {"domain.voxel_size must be finite"});
  expectSetError(kValid, "fields.turb.seed=2.0", {"must be an integer"});
  expectSetError(kValid, "fields.noise.type=perln", {"unknown field type `perln`", "(did you mean `perlin`?)"});
  expectSetError(kValid, "grids.density.field=noize", {"refers to no field `noize`", "(did you mean `noise`?)"});
  expectSetError(kValid, "fields.veins.expr=1 + * 2", {"expected an expression"});
  expectSetError(kValid, "domain.min=[0, 0]", {"domain.min must be an array of 3 numbers"});
}

TEST(RecipeOverrides, BadValueInsideAnArrayOrQuotedString) {
  // The offending node is an element of (or text inside) the --set value: the error must still
  // name the --set argument, not a position in the recipe file.
  expectSetError(kValid, "domain.min=[0, 0, nan]", {"domain.min[2] must be finite"});
  expectSetError(kValid, "fields.veins.expr=\"1 + * 2\"", {"expected an expression"});
  expectSetError(kValid, "output={halff=true}", {"unknown key `halff` in [output]"});
}

TEST(RecipeOverrides, UnknownKeyGivesDidYouMean) {
  expectSetError(kValid, "domain.voxel_sise=0.1", {"unknown key `voxel_sise` in [domain]", "(did you mean `voxel_size`?)"});
  expectSetError(kValid, "fields.turb.octave=3", {"unknown key `octave`", "(did you mean `octaves`?)"});
  expectSetError(kValid, "seeed=3", {"unknown key `seeed` in the recipe", "(did you mean `seed`?)"});
}

TEST(RecipeOverrides, MissingTable) {
  expectSetError(kValid, "domian.voxel_size=0.1", {"the recipe has no `domian`", "(did you mean `domain`?)"});
  expectSetError(kValid, "fields.turbb.octaves=3", {"the recipe has no `turbb`", "(did you mean `turb`?)"});
  expectSetError(kMinimalHead + "[fields.c]\ntype = \"constant\"\n[grids.density]\nfield = \"c\"\n", "output.half=true",
                 {"the recipe has no `output`"});
  expectSetError(kValid, "seed.x=1", {"can only set keys of tables"});
  expectSetError(kValid, "seed.x.y=1", {"`x` is a value, not a table"});
  expectSetError(kValid, "preview.5.at=0", {"`5` is not an index of an array of 2"});
  expectSetError(kValid, "preview.first.at=0", {"`first` is not an index of an array of 2"});
}

TEST(RecipeOverrides, HugeArrayIndexIsABadInputError) {
  // All digits but beyond unsigned long: still bad input, not a std::out_of_range escaping.
  expectSetError(kValid, "preview.99999999999999999999999.at=0", {"is not an index of an array of 2"});
}

TEST(RecipeOverrides, Malformed) {
  expectSetError(kValid, "domain.voxel_size", {"expected key=value"});
  expectSetError(kValid, "=0.1", {"expected key=value"});
  expectSetError(kValid, "", {"expected key=value"});
}

TEST(RecipeOverrides, FirstBadOverrideIsReported) {
  const std::string msg = errorOf(kValid, {"seed=1", "nope.x=2", "domain.voxel_size"});
  EXPECT_TRUE(startsWith(msg, "--set nope.x=2: ")) << msg;
}

// ---- loadRecipe ---------------------------------------------------------------------------------

TEST(RecipeLoad, MissingFile) {
  const std::string path = "/nonexistent-dir-vdbake/missing.toml";
  try {
    vdbake::loadRecipe(path, {});
    FAIL() << "loadRecipe of a missing file did not throw";
  } catch (const RecipeError& e) {
    const std::string msg = e.what();
    EXPECT_TRUE(startsWith(msg, path + ": cannot read the recipe file")) << msg;
    EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;
  }
}

TEST(RecipeLoad, ReadsTheBundledMarble) {
  // __FILE__ is .../tests/recipe_test.cpp; the recipes sit next to tests/.
  const std::string file = __FILE__;
  const std::string root = file.substr(0, file.rfind("tests/"));
  const Recipe r = vdbake::loadRecipe(root + "recipes/marble.toml", {"domain.voxel_size=0.1"});
  EXPECT_EQ(r.name, "marble");
  EXPECT_EQ(r.seed, 7u);
  EXPECT_EQ(r.domain.dims[0], 20);
  ASSERT_EQ(r.grids.size(), 2u);
  EXPECT_EQ(r.grids[0].name, "color");
  EXPECT_EQ(r.grids[1].name, "density");
  EXPECT_EQ(r.grids[0].mask, 1) << "color has no threshold: it follows density";
  ASSERT_EQ(r.previews.size(), 2u);
}

// ---- suggestions --------------------------------------------------------------------------------

TEST(RecipeSuggest, EditDistance) {
  EXPECT_EQ(vdbake::editDistance("", ""), 0u);
  EXPECT_EQ(vdbake::editDistance("abc", "abc"), 0u);
  EXPECT_EQ(vdbake::editDistance("", "abc"), 3u);
  EXPECT_EQ(vdbake::editDistance("abc", ""), 3u);
  EXPECT_EQ(vdbake::editDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(vdbake::editDistance("sitting", "kitten"), 3u);
  EXPECT_EQ(vdbake::editDistance("flaw", "lawn"), 2u);
  EXPECT_EQ(vdbake::editDistance("octave", "octaves"), 1u);
  EXPECT_EQ(vdbake::editDistance("perlin", "perln"), 1u);
  EXPECT_EQ(vdbake::editDistance("ab", "ba"), 1u);  // a swap is one edit
  EXPECT_EQ(vdbake::editDistance("nosie", "noise"), 1u);
  EXPECT_EQ(vdbake::didYouMean("trub", {"turb", "noise"}), " (did you mean `turb`?)");
}

TEST(RecipeSuggest, DidYouMean) {
  const std::vector<std::string> kinds = {"perlin", "fbm", "turbulence", "marble", "wood"};
  EXPECT_EQ(vdbake::didYouMean("perln", kinds), " (did you mean `perlin`?)");
  EXPECT_EQ(vdbake::didYouMean("turbulance", kinds), " (did you mean `turbulence`?)");
  EXPECT_EQ(vdbake::didYouMean("wod", kinds), " (did you mean `wood`?)");
  EXPECT_EQ(vdbake::didYouMean("granite", kinds), "");
  EXPECT_EQ(vdbake::didYouMean("perlin", {}), "");
  // The closest candidate wins, not the first close one.
  EXPECT_EQ(vdbake::didYouMean("octaves", {"octave_", "octaves2", "octaves"}), " (did you mean `octaves`?)");
  // At most a third of the letters (at least one) may differ.
  EXPECT_EQ(vdbake::didYouMean("abcdef", {"abcxyz"}), "");
  EXPECT_EQ(vdbake::didYouMean("abcdef", {"abcdxy"}), " (did you mean `abcdxy`?)");
  EXPECT_EQ(vdbake::didYouMean("x", {"y"}), " (did you mean `y`?)");
}

}  // namespace
