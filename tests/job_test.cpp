// The bake request's one declaration (job/bake_request.h) and what is made from it: the farm's
// spec file round trip and each part's and merge's command line, over every option of the
// table (an option added to the table is covered without a new test).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "job/bake_request.h"
#include "job/farm_spec.h"
#include "recipe/recipe.h"

namespace vdbake::job {
namespace {

/// A value for `o` that differs from its held default (and from "not given").
void giveValue(const BakeOption& o, BakeRequest& r) {
  BakeRequest::Value& v = r.slot(o.name);
  if (o.repeatable) v.list = {std::string(o.name) + ".a=1", std::string(o.name) + ".b=two words"};
  else if (o.type == OptionType::kBool) v.on = true;
  else if (o.type == OptionType::kInt) v.integer = 3;
  else if (o.type == OptionType::kFloat) v.real = 0.25;
  else if (o.type == OptionType::kChoice) v.text = o.choices().back();
  else v.text = std::string("value of ") + o.name;
}

bool sameValue(const BakeRequest::Value& a, const BakeRequest::Value& b) {
  return a.on == b.on && a.integer == b.integer && a.real == b.real && a.text == b.text && a.list == b.list;
}

bool hasFlag(const std::vector<std::string>& argv, const std::string& flag) {
  return std::find(argv.begin(), argv.end(), flag) != argv.end();
}

TEST(BakeRequest, TableNamesAndFlagsAreUnique) {
  std::set<std::string> names, flags;
  for (const BakeOption& o : bakeOptions()) {
    EXPECT_TRUE(names.insert(o.name).second) << o.name;
    EXPECT_TRUE(flags.insert(o.flag).second) << o.flag;
    EXPECT_EQ(std::string(o.flag).rfind("--", 0), 0u) << o.flag;
    EXPECT_FALSE(o.help.empty()) << o.name;
    if (o.type == OptionType::kChoice) {
      ASSERT_TRUE(o.choices) << o.name;
      EXPECT_FALSE(o.choices().empty()) << o.name;
    } else {
      EXPECT_FALSE(o.choices) << o.name << ": choices on an option that is no choice";
    }
  }
}

TEST(BakeRequest, QualityChoicesComeFromThePresetTable) {
  EXPECT_EQ(bakeOption("quality").choices(), qualityPresetNames());
  EXPECT_EQ(*bakeOption("quality").shownDefault, Quality().preset);
  EXPECT_NE(bakeOption("quality").help.find("preview (default)"), std::string::npos);
}

TEST(BakeRequest, UndeclaredNameIsAProgrammingError) {
  BakeRequest r;
  EXPECT_THROW(r.text("no_such_option"), std::logic_error);
  EXPECT_THROW(bakeOption("no_such_option"), std::logic_error);
}

TEST(BakeRequest, HeldDefaultsAreNotPassedOn) {
  const BakeRequest r;
  EXPECT_EQ(r.text("out"), "out");
  EXPECT_EQ(r.text("progress"), "text");
  EXPECT_TRUE(r.arguments({Forward::kNone, Forward::kParts, Forward::kPartsAndMerge, Forward::kMerge, Forward::kPlan}).empty());
}

TEST(FarmSpec, RoundTripsEveryOptionFarmKeeps) {
  FarmSpec spec;
  spec.vdbake = "/opt/vd bake/vdbake";
  spec.recipe = "/jobs/a b/recipe/marble.toml";
  spec.outDir = "/jobs/a b";
  spec.parts = 12;
  spec.partition = "batch";
  spec.maxParallel = 5;
  spec.cpusPerTask = 3;
  std::vector<std::string> kept;
  for (const BakeOption& o : bakeOptions())
    if ((o.commands & kFarm) || o.forward == Forward::kParts || o.forward == Forward::kPartsAndMerge) {
      giveValue(o, spec.request);
      kept.push_back(o.name);
    }
  ASSERT_FALSE(kept.empty());
  const FarmSpec back = FarmSpec::parse(spec.serialise());
  EXPECT_EQ(back.vdbake, spec.vdbake);
  EXPECT_EQ(back.recipe, spec.recipe);
  EXPECT_EQ(back.outDir, spec.outDir);
  EXPECT_EQ(back.jobDir, "/jobs/a b/farm");
  EXPECT_EQ(back.parts, 12);
  EXPECT_EQ(back.partition, "batch");
  EXPECT_EQ(back.maxParallel, 5);
  EXPECT_EQ(back.cpusPerTask, 3);
  for (const std::string& name : kept) EXPECT_TRUE(sameValue(back.request.slot(name), spec.request.slot(name))) << name;
  EXPECT_EQ(back.serialise(), spec.serialise());
}

TEST(FarmSpec, ReadsTheSpecFilesOfEarlierVersions) {
  const FarmSpec s = FarmSpec::parse(
      "vdbake=/b/vdbake\nrecipe=/o/farm/recipe/m.toml\nout=/o\nparts=4\nframes=1-3\npartition=\nmax_parallel=2\n"
      "cpus_per_task=0\nhalf=1\ncompression=none\nquality=final\nprecision=\nsampling=\ntarget_error=\n"
      "max_memory=16G\nno_cull=1\nset=fields.a.b=1\nset=seed=3\n");
  EXPECT_EQ(s.parts, 4);
  EXPECT_EQ(s.maxParallel, 2);
  EXPECT_TRUE(s.request.flag("half"));
  EXPECT_TRUE(s.request.flag("no_cull"));
  EXPECT_EQ(s.request.text("frames"), "1-3");
  EXPECT_EQ(s.request.text("compression"), "none");
  EXPECT_EQ(s.request.text("max_memory"), "16G");
  EXPECT_EQ(s.request.list("set"), (std::vector<std::string>{"fields.a.b=1", "seed=3"}));
  EXPECT_EQ(s.partOptions(), (std::vector<std::string>{"--set", "fields.a.b=1", "--set", "seed=3", "--half", "--compression",
                                                       "none", "--no-cull", "--quality", "final", "--max-memory", "16G"}));
  EXPECT_EQ(s.mergeOptions(), (std::vector<std::string>{"--compression", "none"}));
}

TEST(FarmSpec, PartsAndMergesGetWhatTheTableSays) {
  FarmSpec spec;
  for (const BakeOption& o : bakeOptions()) giveValue(o, spec.request);
  const std::vector<std::string> part = spec.partOptions(), merge = spec.mergeOptions();
  for (const BakeOption& o : bakeOptions()) {
    const bool toParts = o.forward == Forward::kParts || o.forward == Forward::kPartsAndMerge;
    EXPECT_EQ(hasFlag(part, o.flag), toParts) << o.flag;
    EXPECT_EQ(hasFlag(merge, o.flag), o.forward == Forward::kPartsAndMerge || o.forward == Forward::kMerge) << o.flag;
  }
  // A repeatable option: one flag per value, in order.
  EXPECT_EQ(std::count(part.begin(), part.end(), "--set"), 2);
}

TEST(FarmSpec, BadNumberIsOneLine) {
  EXPECT_THROW(FarmSpec::parse("parts=many\n"), RequestError);
}

}  // namespace
}  // namespace vdbake::job
