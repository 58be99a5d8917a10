#include "job/farm_job.h"

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/bake_output.h"
#include "io/usd_volume.h"
#include "io/usda_writer.h"
#include "job/bake_accuracy.h"
#include "job/bake_parts.h"
#include "job/frames.h"
#include "job/job_files.h"
#include "job/memory_limit.h"
#include "job/nanovdb_request.h"
#include "job/request_error.h"
#include "job/slurm_scripts.h"

namespace vdbake::job {
namespace {

namespace fs = std::filesystem;

/// The recipe's files copied into `dir`: the TOML and every relative `file = "..."` it (or a
/// --set) names, at the same relative place, so the job set does not depend on the checkout.
std::string snapshotRecipe(const std::string& recipePath, const std::vector<std::string>& sets, const std::string& dir) {
  fs::create_directories(dir);
  const fs::path src(recipePath);
  const fs::path target = fs::path(dir) / src.filename();
  const std::string text = readText(recipePath);
  writeText(target.string(), text);
  std::vector<std::string> files;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const size_t k = line.find_first_not_of(" \t");
    if (k == std::string::npos || line.compare(k, 4, "file") != 0) continue;
    const size_t q0 = line.find('"'), q1 = q0 == std::string::npos ? q0 : line.find('"', q0 + 1);
    if (q1 != std::string::npos) files.push_back(line.substr(q0 + 1, q1 - q0 - 1));
  }
  for (const auto& s : sets)
    if (const size_t eq = s.find('='); eq != std::string::npos && s.compare(0, eq, "file") != 0 && eq >= 5 &&
                                       s.compare(eq - 5, 5, ".file") == 0)
      files.push_back(s.substr(eq + 1));
  for (std::string f : files) {
    if (!f.empty() && f.front() == '"') f = f.substr(1, f.size() - 2);
    const fs::path rel(f);
    if (rel.is_absolute() || f.find("..") != std::string::npos) continue;  // stays where it is
    const fs::path from = src.parent_path() / rel;
    if (!fs::exists(from)) continue;  // the recipe's own error says so when loaded
    fs::create_directories((fs::path(dir) / rel).parent_path());
    fs::copy_file(from, fs::path(dir) / rel, fs::copy_options::overwrite_existing);
  }
  return fs::absolute(target).string();
}

/// Cancels the pending jobs of the previous submission (running ones finish: their outputs are
/// written atomically and count by their keys); returns what it says.
std::string cancelPending(const std::string& jobsFile) {
  if (!fs::exists(jobsFile)) return "";
  std::string ids;
  std::istringstream in(readText(jobsFile));
  for (std::string id; in >> id;) ids += " " + id;
  if (ids.empty()) return "";
  int status = 0;
  runCommand("scancel --state=PENDING" + ids, &status);
  return "cancelled the pending jobs of the previous submission (" + ids.substr(1) + ")\n";
}

}  // namespace

FarmJobSet writeFarmJobSet(const std::string& recipePath, FarmSpec spec, std::FILE* report) {
  const BakeRequest& r = spec.request;
  requestedNanoCodec(r);  // an unknown codec refused before anything is written
  memoryLimitOption(r.text("max_memory"));  // refused before anything is written; each task applies it
  const std::vector<std::string> sets = r.list("set");
  const Recipe original = loadRecipe(recipePath, sets);
  partitionFor(original, spec.parts, false);  // refuses a count the domain cannot take before writing
  sbatchOutput(spec.jobDir + "/logs", "");  // refuses an output directory sbatch cannot take, likewise
  // A target error (flag or the recipe's) is resolved here, once, for every frame of the set:
  // each part then bakes the chosen sampling (--sampling) instead of probing the whole domain
  // itself, and all parts of a frame use the same one. The probe's sidecar lands in OUTDIR.
  BakeSettings settings = requestedSettings(original, false, {r.text("quality"), r.text("precision"), "", r.text("target_error")});
  const BakeAccuracy accuracy =
      resolveBakeAccuracy(original, framesToBake(original, r.text("frames")), {spec.outDir, 0, false, false, report}, &settings);
  if (accuracy.resolution) {
    spec.request.slot("sampling").text = accuracy.resolution->choice.candidate;
    spec.request.slot("target_error").text = formatTargets(accuracy.resolution->targets);
  }
  fs::create_directories(spec.jobDir + "/logs");
  spec.recipe = snapshotRecipe(recipePath, sets, spec.jobDir + "/recipe");
  FarmJobSet set{spec, loadRecipe(spec.recipe, sets), {}};
  if (set.recipe.hash != original.hash)
    throw RequestError(recipePath + ": its snapshot in " + spec.jobDir +
                       "/recipe bakes something else (a file it reads lies outside its directory?)");
  set.plan = buildFarmPlan(set.recipe, spec);
  writeText(spec.jobDir + "/spec", spec.serialise());
  writeText(spec.jobDir + "/VERSION", std::string("vdbake " VDBAKE_VERSION " at ") + spec.vdbake + "\n");
  writeText(spec.jobDir + "/plan.json", farmPlanJson(set.plan, spec) + "\n");
  writeBatchScripts(set.plan, spec, set.recipe);
  std::vector<const FarmTask*> all;
  for (const FarmTask& t : set.plan.tasks) all.push_back(&t);
  writeText(spec.jobDir + "/submit.sh", submitScript(spec, all, spec.jobDir + "/tasks.txt", maxArraySize()), true);
  // The USD layer now, with the job set: the farm knows every frame's path and grid; the extent
  // is the domain (which holds every active voxel), since nothing is baked yet.
  if (r.flag("usd")) {
    std::vector<UsdVolumeFrame> frames;
    for (int64_t f : set.plan.frames) frames.push_back({f, outputPaths(set.recipe, spec.outDir, f).vdb});
    writeUsdLayer(usdLayerPath(set.recipe, spec.outDir), usdLayerFromRecipe(set.recipe, frames));
  }
  return set;
}

std::string describeJobSet(const FarmJobSet& set) {
  const FarmSpec& spec = set.spec;
  const FarmPlan& plan = set.plan;
  return "wrote the job set for " + set.recipe.name + " (" + std::to_string(plan.frames.size()) + " frames x " +
         std::to_string(plan.partition.count) + " parts, " + describePartition(plan.partition) + ") in " + spec.jobDir +
         ":\n  recipe snapshot " + spec.recipe + "\n  part.sbatch, merge.sbatch, tasks.txt, plan.json, spec, VERSION\n" +
         (spec.request.flag("usd")
              ? "  USD layer " + usdLayerPath(set.recipe, spec.outDir) + " (the frames' .vdb as they are merged)\n"
              : std::string()) +
         "submit with:\n  sh " + spec.jobDir + "/submit.sh\n(its first line: " +
         firstArrayLine(spec, plan.tasks.size() - plan.frames.size(), maxArraySize()) + ")\n";
}

std::string submitFarmJobSet(const FarmJobSet& set) {
  const FarmSpec& spec = set.spec;
  const FarmPlan& plan = set.plan;
  const Recipe& recipe = set.recipe;
  // Re-submission: the old set's pending jobs go; only what is missing or stale runs again.
  const std::string jobsFile = spec.jobDir + "/jobs";
  std::string said = cancelPending(jobsFile);
  std::map<int64_t, bool> frameDone;
  for (const FarmTask& t : plan.tasks)
    if (t.kind == TaskKind::kMerge) frameDone[t.frame] = taskDone(recipe, t, spec, plan);
  std::vector<const FarmTask*> todo;
  for (const FarmTask& t : plan.tasks) {
    if (frameDone[t.frame]) continue;
    if (t.kind == TaskKind::kPart && taskDone(recipe, t, spec, plan)) continue;
    todo.push_back(&t);
  }
  if (todo.empty()) {
    writeText(jobsFile, "");
    return said + "every frame of " + recipe.name + " is merged and up to date in " + spec.outDir + "; nothing to submit\n";
  }
  const std::string stamp = std::to_string(std::time(nullptr));
  const std::string script = spec.jobDir + "/submit_" + stamp + ".sh";
  writeText(script, submitScript(spec, todo, spec.jobDir + "/tasks_" + stamp + ".txt", maxArraySize()), true);
  int status = 0;
  const std::string out = runCommand("sh " + shellQuote(script), &status);
  std::string ids;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("job ", 0) == 0) ids += line.substr(4) + "\n";
  writeText(jobsFile, ids);
  if (status != 0) throw std::runtime_error("sbatch failed (" + script + "): " + out);
  size_t parts = 0;
  for (const FarmTask* t : todo) parts += t->kind == TaskKind::kPart;
  return said + "submitted " + std::to_string(parts) + " part tasks and " + std::to_string(todo.size() - parts) + " merges of " +
         recipe.name + "; job ids:\n" + ids;
}

std::string farmStatus(const std::string& outDir) {
  std::string out;
  const std::string specFile = (fs::path(outDir) / "farm" / "spec").string();
  if (!fs::exists(specFile)) throw RequestError(outDir + ": no farm job set here (" + specFile + " is missing)");
  const FarmSpec spec = FarmSpec::parse(readText(specFile));
  const Recipe recipe = loadRecipe(spec.recipe, spec.request.list("set"));
  const FarmPlan plan = buildFarmPlan(recipe, spec);
  std::map<int64_t, bool> frameDone;
  int done = 0, stale = 0, missing = 0, failed = 0, merged = 0;
  for (const FarmTask& t : plan.tasks)
    if (t.kind == TaskKind::kMerge && taskDone(recipe, t, spec, plan)) frameDone[t.frame] = true;
  for (const FarmTask& t : plan.tasks) {
    if (t.kind == TaskKind::kMerge) {
      if (frameDone[t.frame]) ++merged;
      out += "frame " + std::to_string(t.frame) + ": " + (frameDone[t.frame] ? "merged" : "not merged") + "\n";
      continue;
    }
    if (frameDone[t.frame]) continue;  // the merged frame is the result; its parts may be gone
    std::string state;
    if (taskDone(recipe, t, spec, plan)) {
      state = "done";
      ++done;
    } else {
      const std::string log = spec.jobDir + "/logs/part_" + std::to_string(t.frame) + "_" + std::to_string(t.part) + ".log";
      const bool errored = fs::exists(log) && readText(log).find("error:") != std::string::npos;
      if (errored) {
        state = "failed (see " + log + ")";
        ++failed;
      } else if (fs::exists(t.outputs[0])) {
        state = "stale (another recipe, settings or version)";
        ++stale;
      } else {
        state = "missing";
        ++missing;
      }
    }
    out += "  part " + std::to_string(t.part) + " of frame " + std::to_string(t.frame) + ": " + state + "\n";
  }
  out += std::to_string(merged) + " of " + std::to_string(plan.frames.size()) + " frames merged; parts of the rest: " +
         std::to_string(done) + " done, " + std::to_string(stale) + " stale, " + std::to_string(missing) + " missing, " +
         std::to_string(failed) + " failed\n";
  return out;
}


}  // namespace vdbake::job
