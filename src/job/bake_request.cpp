#include "job/bake_request.h"

#include <algorithm>
#include <optional>

#include "io/compression_kind.h"
#include "noise/precision.h"
#include "recipe/recipe.h"
#include "util/json.h"

namespace vdbake::job {
namespace {

std::string joined(const std::vector<std::string>& words, const std::string& separator) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : separator) + w;
  return s;
}

std::vector<std::string> precisionNames() {
  std::vector<std::string> names;
  for (noise::Precision p : {noise::Precision::kFloat, noise::Precision::kDouble})
    names.emplace_back(noise::precisionName(p));
  return names;
}

std::vector<std::string> progressNames() { return {"text", "json", "none"}; }

/// The quality presets with the default marked: "draft, preview (default), final, reference".
std::string presetList() {
  std::string s;
  for (const auto& name : qualityPresetNames()) s += (s.empty() ? "" : ", ") + name + (name == Quality().preset ? " (default)" : "");
  return s;
}

std::vector<BakeOption> declare() {
  const auto none = std::function<std::vector<std::string>()>();
  const std::string preview = Quality().preset;
  // The table. Order: as `bake --help` lists them. See the header for what each column means.
  return {
      {"out", "--out", "-o", OptionType::kString, "out", "out", none, 0, 0, false, "Output directory", KeyRole::kNone,
       kBake | kTradeoff, Forward::kPlan, ""},
      {"threads", "--threads", "", OptionType::kInt, "0", std::nullopt, none, 0, 4096, false, "Worker threads (0: all cores)",
       KeyRole::kNone, kBake | kTradeoff, Forward::kPlan, ""},
      {"set", "--set", "", OptionType::kString, std::nullopt, std::nullopt, none, 0, 0, true,
       "Override a recipe value: --set fields.turb.octaves=4 (repeatable)", KeyRole::kRecipe, kBake | kFarm | kTradeoff,
       Forward::kParts, "(passed to every task)"},
      {"half", "--half", "", OptionType::kBool, "false", std::nullopt, none, 0, 0, false,
       "Store float grids as half floats (half the file; Cycles renders half anyway)", KeyRole::kHalf, kBake | kFarm,
       Forward::kParts, ""},
      {"compression", "--compression", "", OptionType::kChoice, "auto", std::nullopt, compressionNames, 0, 0, false,
       "auto (default: Blosc where a sample of the leaves shrinks by 10% or more), blosc or none; the active mask always",
       KeyRole::kNone, kBake | kFarm, Forward::kPartsAndMerge, ""},
      {"verify", "--verify", "", OptionType::kBool, "false", std::nullopt, none, 0, 0, false,
       "With a target error: measure the chosen setting's error on boxes disjoint from the probe's (same cost cap) into "
       "the summary and metadata; above the target: exit 1, the files stay",
       KeyRole::kNone, kBake, Forward::kNone, ""},
      {"force", "--force", "", OptionType::kBool, "false", std::nullopt, none, 0, 0, false,
       "Bake even when the outputs are up to date", KeyRole::kNone, kBake, Forward::kNone, ""},
      {"stats", "--stats", "", OptionType::kBool, "false", std::nullopt, none, 0, 0, false,
       "Report how much the bounds pass culled at each level", KeyRole::kNone, kBake, Forward::kNone, ""},
      {"dry_run", "--dry-run", "", OptionType::kBool, "false", std::nullopt, none, 0, 0, false,
       "Count active voxels, memory and file size from the bounds alone (any domain size, no per-leaf memory); bake nothing",
       KeyRole::kNone, kBake, Forward::kNone, ""},
      {"no_fsync", "--no-fsync", "", OptionType::kBool, "false", std::nullopt, none, 0, 0, false,
       "Skip fsync before each rename, for preview bakes (a crash may lose the newest files); the write checks are never "
       "skipped, so a full disk still fails the bake",
       KeyRole::kNone, kBake, Forward::kNone, ""},
      {"no_cull", "--no-cull", "", OptionType::kBool, "false", std::nullopt, none, 0, 0, false,
       "Evaluate every leaf of the domain (the dense bake; same voxels, slower)", KeyRole::kNone, kBake | kFarm,
       Forward::kParts, ""},
      {"quality", "--quality", "", OptionType::kChoice, preview, std::nullopt,
       qualityPresetNames, 0, 0, false, "Preset: " + presetList(), KeyRole::kSampling, kBake | kFarm, Forward::kParts, ""},
      {"precision", "--precision", "", OptionType::kChoice, "float", std::nullopt, precisionNames, 0, 0, false,
       "Noise kernels: float (SIMD, default) or double (the reference kernels; the reference preset)", KeyRole::kSampling,
       kBake | kFarm, Forward::kParts, ""},
      {"target_error", "--target-error", "", OptionType::kString, std::nullopt, std::nullopt, none, 0, 0, false,
       "Cheapest sampling whose density RMSE is <= E (probed first): E, or grid=E,... for other grids", KeyRole::kTarget,
       kBake | kFarm, Forward::kParts,
       "(resolved once, here: every part gets the choice as --sampling beside it and reads the farm's probe results, so "
       "its key and accuracy metadata are the single bake's)"},
      {"sampling", "--sampling", "", OptionType::kString, std::nullopt, std::nullopt, none, 0, 0, false,
       "A sampling given explicitly, as --target-error chooses it: ssK or ssK-band (k^3 samples a voxel, K = 1..5), "
       "adaptive[-band][@TOL] (docs/accuracy.md); farm tasks get it",
       KeyRole::kSamplingGiven, kBake, Forward::kParts, ""},
      {"region", "--region", "", OptionType::kString, std::nullopt, std::nullopt, none, 0, 0, false,
       "Bake only the world box x0,y0,z0,x1,y1,z1 (same voxels as the full bake there) into NAME.region.vdb",
       KeyRole::kScope, kBake, Forward::kNone, ""},
      {"parts", "--parts", "", OptionType::kInt, std::nullopt, std::nullopt, none, 1, 100000, false,
       "Farm: split the domain into N leaf-aligned parts (with --part, or --dry-run)", KeyRole::kScope, kBake,
       Forward::kPlan, ""},
      {"part", "--part", "", OptionType::kInt, std::nullopt, std::nullopt, none, 0, 0, false,
       "Farm: bake part I (1 to N) of --parts N, as NAME.partIIofNN[_FFFF].vdb", KeyRole::kScope, kBake, Forward::kPlan,
       ""},
      {"frames", "--frames", "", OptionType::kString, std::nullopt, std::nullopt, none, 0, 0, false,
       "Bake these frames of an animated recipe: 12 or 10-20", KeyRole::kRecipe, kBake | kFarm, Forward::kPlan, ""},
      {"max_memory", "--max-memory", "", OptionType::kSize, std::nullopt, std::nullopt, none, 0, 0, false,
       "Memory the bake may use (default 80% of RAM), e.g. 16G", KeyRole::kNone, kBake | kFarm, Forward::kParts,
       "(passed to every task)"},
      {"progress", "--progress", "", OptionType::kChoice, "text", "text", progressNames, 0, 0, false,
       "text (a line on stderr), json (one JSON event a line on stdout; text then on stderr) or none", KeyRole::kNone,
       kBake, Forward::kNone, ""},
      {"no_previews", "--no-previews", "", OptionType::kBool, "false", std::nullopt, none, 0, 0, false,
       "Skip the EXR/PNG preview slices (live previews)", KeyRole::kNone, kBake, Forward::kNone, ""},
      {"nanovdb", "--nanovdb", "", OptionType::kBool, "false", std::nullopt, none, 0, 0, false,
       "Also write NAME[_FFFF].nvdb (NanoVDB) beside each .vdb: every grid, the same values and active voxels",
       KeyRole::kNone, kBake | kFarm, Forward::kMerge, "(each frame's merge writes it; parts never do)"},
      {"nanovdb_codec", "--nanovdb-codec", "", OptionType::kString, "float", std::nullopt, none, 0, 0, false,
       "How the .nvdb stores float grids: float (default: the .vdb's values), fp16, fp8, fp4 (bits per voxel between "
       "each leaf's minimum and maximum) or fpN (the fewest bits the --target-error budget allows); vector and color "
       "grids stay float",
       KeyRole::kNone, kBake | kFarm, Forward::kMerge, "(on each frame's merge; fpN spends the budget the merged frame's accuracy metadata leaves)"},
      {"usd", "--usd", "", OptionType::kBool, "false", std::nullopt, none, 0, 0, false,
       "Also write NAME.usda: a USD Volume with one OpenVDBAsset per grid, time-sampled per frame", KeyRole::kNone,
       kBake | kFarm, Forward::kNone, "(written over the job set's frames now, with the job set)"},
  };
}

[[noreturn]] void undeclared(const std::string& name) {
  throw std::logic_error("bake option `" + name + "` is not declared in job/bake_request.cpp");
}

/// An option's value as command-line arguments; none when it is not given.
void appendArguments(const BakeOption& o, const BakeRequest::Value& v, std::vector<std::string>& out) {
  if (o.repeatable) {
    for (const auto& item : v.list) out.insert(out.end(), {o.flag, item});
    return;
  }
  switch (o.type) {
    case OptionType::kBool:
      if (v.on) out.emplace_back(o.flag);
      break;
    case OptionType::kInt:
      if (v.integer != 0) out.insert(out.end(), {o.flag, std::to_string(v.integer)});
      break;
    case OptionType::kFloat:
      if (v.real != 0) out.insert(out.end(), {o.flag, json::Writer().value(v.real).str()});
      break;
    default:
      if (!v.text.empty() && (!o.heldDefault || v.text != *o.heldDefault)) out.insert(out.end(), {o.flag, v.text});
  }
}

}  // namespace

const char* optionTypeName(OptionType type) {
  switch (type) {
    case OptionType::kBool: return "bool";
    case OptionType::kInt: return "int";
    case OptionType::kFloat: return "float";
    case OptionType::kString: return "string";
    case OptionType::kChoice: return "choice";
    case OptionType::kSize: return "size";
  }
  return "string";
}

const char* keyRoleText(KeyRole role) {
  switch (role) {
    case KeyRole::kNone: return "no";
    case KeyRole::kHalf: return "half or full";
    case KeyRole::kSampling:
    case KeyRole::kSamplingGiven:
    case KeyRole::kTarget: return "as given (sampling)";
    case KeyRole::kScope: return "the voxels covered";
    case KeyRole::kRecipe: return "through the recipe";
  }
  return "no";
}

const std::vector<BakeOption>& bakeOptions() {
  static const std::vector<BakeOption> table = declare();
  return table;
}

const BakeOption& bakeOption(const std::string& name) {
  for (const BakeOption& o : bakeOptions())
    if (name == o.name) return o;
  undeclared(name);
}

BakeRequest::BakeRequest() {
  for (const BakeOption& o : bakeOptions()) {
    Value v;
    if (o.heldDefault) {
      const std::string& held = *o.heldDefault;
      if (o.type == OptionType::kInt) v.integer = std::stoi(held);
      else if (o.type == OptionType::kFloat) v.real = std::stod(held);
      else if (o.type == OptionType::kBool) v.on = held == "true";
      else v.text = held;
    }
    mValues.emplace(o.name, std::move(v));
  }
}

BakeRequest::Value& BakeRequest::slot(const std::string& name) {
  const auto it = mValues.find(name);
  if (it == mValues.end()) undeclared(name);
  return it->second;
}

const BakeRequest::Value& BakeRequest::slot(const std::string& name) const {
  const auto it = mValues.find(name);
  if (it == mValues.end()) undeclared(name);
  return it->second;
}

bool BakeRequest::flag(const std::string& name) const { return slot(name).on; }
int BakeRequest::integer(const std::string& name) const { return slot(name).integer; }
double BakeRequest::real(const std::string& name) const { return slot(name).real; }
const std::string& BakeRequest::text(const std::string& name) const { return slot(name).text; }
const std::vector<std::string>& BakeRequest::list(const std::string& name) const { return slot(name).list; }

std::vector<std::string> BakeRequest::arguments(std::initializer_list<Forward> which) const {
  std::vector<std::string> out;
  for (const BakeOption& o : bakeOptions())
    if (std::find(which.begin(), which.end(), o.forward) != which.end()) appendArguments(o, slot(o.name), out);
  return out;
}

std::vector<std::pair<std::string, std::string>> BakeRequest::specLines(unsigned commands,
                                                                        std::initializer_list<Forward> also) const {
  std::vector<std::pair<std::string, std::string>> lines;
  for (const BakeOption& o : bakeOptions()) {
    if (!(o.commands & commands) && std::find(also.begin(), also.end(), o.forward) == also.end()) continue;
    const Value& v = slot(o.name);
    if (o.repeatable) {
      for (const auto& item : v.list) lines.emplace_back(o.name, item);
      continue;
    }
    switch (o.type) {
      case OptionType::kBool: lines.emplace_back(o.name, v.on ? "1" : "0"); break;
      case OptionType::kInt: lines.emplace_back(o.name, std::to_string(v.integer)); break;
      case OptionType::kFloat: lines.emplace_back(o.name, json::Writer().value(v.real).str()); break;
      default: lines.emplace_back(o.name, v.text);
    }
  }
  return lines;
}

bool BakeRequest::readSpecLine(const std::string& key, const std::string& value) {
  const auto it = mValues.find(key);
  if (it == mValues.end()) return false;
  const BakeOption& o = bakeOption(key);
  Value& v = it->second;
  try {
    if (o.repeatable) v.list.push_back(value);
    else if (o.type == OptionType::kBool) v.on = value == "1";
    else if (o.type == OptionType::kInt) v.integer = value.empty() ? 0 : std::stoi(value);
    else if (o.type == OptionType::kFloat) v.real = value.empty() ? 0 : std::stod(value);
    else v.text = value;
  } catch (const std::exception&) {
    throw RequestError(key + "=" + value + ": not a number");
  }
  return true;
}

void writeBakeOptionsJson(json::Writer& w) {
  w.key("bake_options").beginArray();
  for (const BakeOption& o : bakeOptions()) {
    w.beginObject().key("name").value(o.name).key("flag").value(o.flag).key("type").value(optionTypeName(o.type));
    w.key("default");
    if (!o.shownDefault) w.null();
    else if (o.type == OptionType::kBool) w.value(*o.shownDefault == "true");
    else if (o.type == OptionType::kInt) w.value(static_cast<int64_t>(std::stoll(*o.shownDefault)));
    else if (o.type == OptionType::kFloat) w.value(std::stod(*o.shownDefault));
    else w.value(*o.shownDefault);
    w.key("choices").beginArray();
    if (o.choices)
      for (const auto& c : o.choices()) w.value(c);
    w.end().key("help").value(o.help).end();
  }
  w.end();
}

std::string bakeOptionsMarkdown() {
  std::string s =
      "| option | type | default | choices | bake key | bake | farm | tradeoff | farm parts | merge | meaning |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const BakeOption& o : bakeOptions()) {
    const std::string flag = std::string(*o.shortFlag ? std::string("`") + o.shortFlag + "`, " : "") + "`" + o.flag + "`";
    const bool parts = o.forward == Forward::kParts || o.forward == Forward::kPartsAndMerge || o.forward == Forward::kPlan;
    const char* partsText = o.forward == Forward::kPlan ? "per task" : parts ? "yes" : "no";
    s += "| " + flag + (o.repeatable ? " (repeatable)" : "") + " | " + optionTypeName(o.type) + " | " +
         (o.shownDefault ? "`" + *o.shownDefault + "`" : std::string("-")) + " | " +
         (o.choices ? joined(o.choices(), ", ") : std::string("-")) + " | " + keyRoleText(o.key) + " | " +
         (o.commands & kBake ? "yes" : "-") + " | " + (o.commands & kFarm ? "yes" : "-") + " | " +
         (o.commands & kTradeoff ? "yes" : "-") + " | " + partsText + " | " +
         (o.forward == Forward::kPartsAndMerge || o.forward == Forward::kMerge ? "yes" : "no") + " | " + o.help + " |\n";
  }
  return s;
}

}  // namespace vdbake::job
