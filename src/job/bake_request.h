// The bake request, declared once: every option of a bake (its flag, type, default, choices,
// help, how it enters the bake key, which commands take it and whether a farm's parts and
// merges receive it) is one entry of the table in bake_request.cpp. From that table come the
// CLI11 options of `bake`, `farm` and `tradeoff` (cli/bake_request_options.h), the farm's spec
// file (job/farm_spec.h, write and read), each farm part's and merge's command line, the
// `bake_options` section of `vdbake list --json` (the Blender add-on builds its menus from it)
// and the option table of docs/cli.md (`vdbake list --bake-options-markdown`, checked by the
// docs_cli_options test).
//
// Adding an option is one entry in kOptions (bake_request.cpp): name, flag, type, defaults,
// choices (a function returning them from their one source), help, key role, the commands that
// take it and what a farm does with it. The code that acts on it reads it by name from the
// request (request.flag("verify"), request.text("sampling"), ...); a name the table does not
// declare is a programming error (std::logic_error), never a silent default.
//
// This file is light (no OpenVDB): `vdbake list` links it in the executable.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "job/request_error.h"

namespace vdbake::json {
class Writer;
}

namespace vdbake::job {

/// An option's value type, as `list --json` names it.
enum class OptionType { kBool, kInt, kFloat, kString, kChoice, kSize };
const char* optionTypeName(OptionType type);  ///< "bool", "int", "float", "string", "choice", "size"

/// The commands that take an option (a bit set).
enum Commands : unsigned { kBake = 1, kFarm = 2, kTradeoff = 4 };

/// What a farm does with an option it (or the plan) gives a bake.
enum class Forward {
  kNone,           ///< the bake on this machine only (--force, --dry-run, --progress, ...)
  kParts,          ///< passed as given to every part task
  kPartsAndMerge,  ///< passed to every part task and every merge
  kMerge,          ///< passed to every merge only (--nanovdb: a part is a piece of a frame)
  kPlan,           ///< written per task by the plan (-o, --frames, --parts, --part, --threads)
};

/// How an option enters the bake key (job/bake_key.h builds the key from these roles, in table
/// order): keys of earlier bakes stay the same.
enum class KeyRole {
  kNone,           ///< not in the key: it changes how, not what, is baked (threads, culling, memory ...)
  kHalf,           ///< half or full floats
  kSampling,       ///< a sampling lever as given: " NAME VALUE" in the key text, always (even empty)
  kSamplingGiven,  ///< " NAME VALUE" only when given and no target error was resolved (which names it)
  kTarget,         ///< the resolved target error: " target TARGETS" when there is one
  kScope,          ///< which voxels: whole domain, region or part
  kRecipe,         ///< through the recipe's hash (overrides, frames of an animation)
};
const char* keyRoleText(KeyRole role);  ///< a phrase for docs

struct BakeOption {
  const char* name;        ///< "max_memory": the request's, spec file's and JSON's name
  const char* flag;        ///< "--max-memory"
  const char* shortFlag;   ///< "-o", or "" when none
  OptionType type;
  /// The default a reader is told (JSON `default`, docs); nullopt: none (null in JSON), e.g.
  /// "the recipe's" or "80% of RAM", which `help` then says.
  std::optional<std::string> shownDefault;
  /// The value held when the option is not given (CLI11 shows it as the default). nullopt: not
  /// given reads as empty / false / 0, which the bake takes as "the recipe's" or "auto".
  std::optional<std::string> heldDefault;
  std::function<std::vector<std::string>()> choices;  ///< kChoice: from their one source
  double min = 0, max = 0;  ///< kInt: the accepted range when max > min
  bool repeatable = false;  ///< --set: a list of values, one per use
  std::string help;
  KeyRole key;
  unsigned commands;        ///< Commands bits
  Forward forward;
  std::string farmNote;     ///< appended to farm's help ("" when none): what farm does with it
};

/// Every bake option, in the order `bake --help` lists them.
const std::vector<BakeOption>& bakeOptions();
/// The option called `name`; std::logic_error when the table declares none.
const BakeOption& bakeOption(const std::string& name);

/// The options of one bake, by name. Every declared option has a value (its held default when
/// not given). The CLI fills it (cli/bake_request_options.h), a farm spec reads it back.
class BakeRequest {
 public:
  /// One option's storage; the member its type uses holds the value.
  struct Value {
    bool on = false;                ///< kBool
    int integer = 0;                ///< kInt
    double real = 0;                ///< kFloat
    std::string text;               ///< kString, kChoice, kSize (empty: not given)
    std::vector<std::string> list;  ///< repeatable
  };

  BakeRequest();

  bool flag(const std::string& name) const;
  int integer(const std::string& name) const;
  double real(const std::string& name) const;
  const std::string& text(const std::string& name) const;
  const std::vector<std::string>& list(const std::string& name) const;
  /// The storage of `name`, for CLI11 to bind to and for setters; logic_error when undeclared.
  Value& slot(const std::string& name);
  const Value& slot(const std::string& name) const;

  /// The command-line arguments of the options whose Forward is one of `which`, in table order,
  /// for those that differ from "not given" (a farm part's or merge's argv).
  std::vector<std::string> arguments(std::initializer_list<Forward> which) const;
  /// The value of `name` as one spec line's text ("1"/"0" for a bool); a repeatable one has a
  /// line per item (see specLines).
  std::vector<std::pair<std::string, std::string>> specLines(unsigned commands, std::initializer_list<Forward> also) const;
  /// Reads back one spec line; false when `key` is no option of the table.
  bool readSpecLine(const std::string& key, const std::string& value);

 private:
  std::map<std::string, Value> mValues;
};

/// The `bake_options` array of `list --json`: name, flag, type, default, choices, help.
void writeBakeOptionsJson(json::Writer& w);
/// The option table of docs/cli.md (Markdown, between the bake-options markers).
std::string bakeOptionsMarkdown();

}  // namespace vdbake::job
