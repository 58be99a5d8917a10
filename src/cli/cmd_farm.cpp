// vdbake farm: writes (and with --submit, submits) a self-contained Slurm job set for a bake
// split into frames x parts, merged per frame; `farm status OUTDIR` reads its state from the files.

#include <sys/wait.h>

#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bake/memory_estimate.h"
#include "cli/bake_accuracy.h"
#include "cli/bake_parts.h"
#include "cli/commands.h"
#include "cli/compression_option.h"
#include "cli/farm_plan.h"
#include "cli/frames.h"
#include "cli/memory_limit.h"
#include "cli/nanovdb_option.h"
#include "io/atomic_file.h"
#include "io/usd_volume.h"
#include "io/vdb_file.h"

namespace vdbake::cli {
namespace {

namespace fs = std::filesystem;

struct FarmArgs {
  std::string recipe;
  bool slurm = false;
  int parts = 1;
  std::string frames;
  std::string partition;
  int maxParallel = 0;
  bool submit = false;
  std::string outDir = "out";
  std::string plan;
  std::vector<std::string> sets;
  bool half = false;
  std::string compression;  ///< --compression (cli/compression_option.h)
  std::string quality, precision;
  std::string targetError;
  std::string maxMemory;
  bool noCull = false;
  int cpusPerTask = 0;
  std::string statusDir;
  bool nanovdb = false;
  std::string nanoCodec;
  bool usd = false;
};

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(path + ": cannot read it");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Writes through AtomicFile, so a job set is never half written.
void writeText(const std::string& path, const std::string& text, bool executable = false) {
  AtomicFile out(path);
  {
    std::ofstream f(out.tempPath(), std::ios::binary);
    f << text;
    if (!f.flush()) throw std::runtime_error("cannot write " + path);
  }
  if (executable) fs::permissions(out.tempPath(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                                      fs::perms::others_read | fs::perms::others_exec);
  out.commit();
}

/// Runs `command` through sh; its stdout, or UsageError/runtime_error with what it said.
std::string run(const std::string& command, int* status) {
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) throw std::runtime_error("cannot run " + command);
  std::string out;
  char buf[4096];
  for (size_t n; (n = fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int s = pclose(p);
  *status = WIFEXITED(s) ? WEXITSTATUS(s) : 128;
  return out;
}

/// Slurm's MaxArraySize (array indices must stay below it); 1001, its default, when unknown.
int maxArraySize() {
  int status = 0;
  const std::string out = run("scontrol show config 2>/dev/null | sed -n 's/^MaxArraySize *= *//p'", &status);
  const int v = std::atoi(out.c_str());
  return v > 1 ? v : 1001;
}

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

std::string joinQuoted(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : " ") + shellQuote(w);
  return s;
}

std::string megabytes(uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20); }

/// The batch scripts: part.sbatch runs line $SLURM_ARRAY_TASK_ID (+ offset) of a task list,
/// merge.sbatch runs the merge it is given.
void writeScripts(const FarmPlan& plan, const FarmSpec& spec, const Recipe& recipe) {
  uint64_t mem = 0, mergeMem = 0;
  int cpus = 1;
  for (const FarmTask& t : plan.tasks) {
    if (t.kind == "part") {
      mem = std::max(mem, t.memoryBytes);
      cpus = std::max(cpus, t.cpus);
    } else {
      mergeMem = std::max(mergeMem, t.memoryBytes);
    }
  }
  const std::string logs = spec.jobDir + "/logs";
  const std::string partition = spec.partition.empty() ? "" : "#SBATCH --partition=" + spec.partition + "\n";
  std::string part = "#!/bin/sh\n# vdbake " VDBAKE_VERSION " job set: one farm part (frame, part from line " +
                     std::string("SLURM_ARRAY_TASK_ID + VDBAKE_TASK_OFFSET + 1 of the task list $1)\n") +
                     "#SBATCH --job-name=vdbake-" + recipe.name + "-part\n#SBATCH --cpus-per-task=" + std::to_string(cpus) +
                     "\n#SBATCH --mem=" + megabytes(mem) + "M\n#SBATCH --requeue\n#SBATCH --output=" + logs +
                     "/slurm-%A_%a.out\n" + partition + "set -eu\n" +
                     "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + ${VDBAKE_TASK_OFFSET:-0} + 1))p\" \"$1\")\n" +
                     "frame=${line%% *}\npart=${line##* }\n" + "exec >" + shellQuote(logs) +
                     "/part_\"$frame\"_\"$part\".log 2>&1\n" + "exec " +
                     joinQuoted({spec.vdbake, "bake", spec.recipe, "-o", spec.outDir, "--parts",
                                 std::to_string(plan.partition.count)}) +
                     " --part \"$part\"" + (plan.animated ? " --frames \"$frame\"" : "") +
                     " --threads \"${SLURM_CPUS_PER_TASK:-1}\"" +
                     (spec.bakeOptions().empty() ? "" : " " + joinQuoted(spec.bakeOptions())) + "\n";
  writeText(spec.jobDir + "/part.sbatch", part, true);
  std::string merge = "#!/bin/sh\n# vdbake " VDBAKE_VERSION " job set: merge one frame's parts (the merge's arguments follow)\n"
                      "#SBATCH --job-name=vdbake-" + recipe.name + "-merge\n#SBATCH --cpus-per-task=1\n#SBATCH --mem=" +
                      megabytes(mergeMem) + "M\n#SBATCH --requeue\n#SBATCH --output=" + logs + "/slurm-%j.out\n" +
                      partition + "set -eu\nframe=$1\nshift\nexec >" + shellQuote(logs) +
                      "/merge_\"$frame\".log 2>&1\nexec " + shellQuote(spec.vdbake) + " merge \"$@\"\n";
  writeText(spec.jobDir + "/merge.sbatch", merge, true);
}

/// A submit script for `tasks` (a subset of the plan: those not done): job arrays of at most
/// MaxArraySize parts, throttled by %K, then each frame's merge after its parts. It prints
/// "job ID" for every job it submits.
std::string submitScript(const FarmPlan& plan, const FarmSpec& spec, const std::vector<const FarmTask*>& tasks,
                         const std::string& taskList) {
  std::vector<const FarmTask*> parts;
  for (const FarmTask* t : tasks)
    if (t->kind == "part") parts.push_back(t);
  std::string list;
  for (const FarmTask* t : parts) list += std::to_string(t->frame) + " " + std::to_string(t->part) + "\n";
  writeText(taskList, list);
  const int chunk = maxArraySize() - 1;  // indices 0 .. MaxArraySize - 1 are allowed; keep one spare
  std::string s = "#!/bin/sh\n# Submits the vdbake job set (sbatch, then merges after their parts).\nset -eu\ncd " +
                  shellQuote(spec.jobDir) + "\n";
  std::map<std::string, std::string> element;  // part task id -> ${aN}_index
  for (size_t off = 0, n = 0; off < parts.size(); off += static_cast<size_t>(chunk), ++n) {
    const size_t count = std::min(parts.size() - off, static_cast<size_t>(chunk));
    const std::string var = "a" + std::to_string(n);
    s += var + "=$(sbatch --parsable --array=0-" + std::to_string(count - 1) +
         (spec.maxParallel > 0 ? "%" + std::to_string(spec.maxParallel) : "") + " --export=ALL,VDBAKE_TASK_OFFSET=" +
         std::to_string(off) + " part.sbatch " + shellQuote(taskList) + ")\n" + var + "=${" + var + "%%;*}\necho \"job $" +
         var + "\"\n";
    for (size_t i = 0; i < count; ++i) element[parts[off + i]->id] = "${" + var + "}_" + std::to_string(i);
  }
  int m = 0;
  for (const FarmTask* t : tasks) {
    if (t->kind != "merge") continue;
    std::string deps;
    for (const auto& a : t->after)
      if (element.count(a)) deps += ":" + element[a];
    const std::vector<std::string> args(t->command.begin() + 2, t->command.end());
    const std::string var = "m" + std::to_string(m++);
    s += var + "=$(sbatch --parsable" + (deps.empty() ? "" : " --dependency=afterok" + deps + " --kill-on-invalid-dep=yes") +
         " merge.sbatch " + std::to_string(t->frame) + " " + joinQuoted(args) + ")\n" + var + "=${" + var +
         "%%;*}\necho \"job $" + var + "\"\n";
  }
  (void)plan;
  return s;
}

FarmSpec specOf(const FarmArgs& a) {
  FarmSpec s;
  std::error_code ec;
  s.vdbake = fs::read_symlink("/proc/self/exe", ec).string();
  s.outDir = fs::absolute(a.outDir).lexically_normal().string();
  s.jobDir = s.outDir + "/farm";
  s.sets = a.sets;
  s.half = a.half;
  s.compression = a.compression;
  s.quality = a.quality;
  s.precision = a.precision;
  s.maxMemory = a.maxMemory;
  s.noCull = a.noCull;
  s.parts = a.parts;
  s.frames = a.frames;
  s.partition = a.partition;
  s.maxParallel = a.maxParallel;
  s.cpusPerTask = a.cpusPerTask;
  s.nanovdb = a.nanovdb;
  s.nanoCodec = a.nanoCodec;
  s.usd = a.usd;
  return s;
}

/// Cancels the pending jobs of the previous submission (running ones finish: their outputs are
/// written atomically and count by their keys).
void cancelPending(const std::string& jobsFile) {
  if (!fs::exists(jobsFile)) return;
  std::string ids;
  std::istringstream in(readText(jobsFile));
  for (std::string id; in >> id;) ids += " " + id;
  if (ids.empty()) return;
  int status = 0;
  run("scancel --state=PENDING" + ids, &status);
  std::printf("cancelled the pending jobs of the previous submission (%s)\n", ids.substr(1).c_str());
}

int runStatus(const std::string& outDir) {
  const std::string specFile = (fs::path(outDir) / "farm" / "spec").string();
  if (!fs::exists(specFile)) throw UsageError(outDir + ": no farm job set here (" + specFile + " is missing)");
  const FarmSpec spec = FarmSpec::parse(readText(specFile));
  const Recipe recipe = loadRecipe(spec.recipe, spec.sets);
  const FarmPlan plan = buildFarmPlan(recipe, spec);
  std::map<int64_t, bool> frameDone;
  int done = 0, stale = 0, missing = 0, failed = 0, merged = 0;
  for (const FarmTask& t : plan.tasks)
    if (t.kind == "merge" && taskDone(recipe, t, spec, plan)) frameDone[t.frame] = true;
  for (const FarmTask& t : plan.tasks) {
    if (t.kind == "merge") {
      if (frameDone[t.frame]) ++merged;
      std::printf("frame %lld: %s\n", static_cast<long long>(t.frame), frameDone[t.frame] ? "merged" : "not merged");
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
    std::printf("  part %d of frame %lld: %s\n", t.part, static_cast<long long>(t.frame), state.c_str());
  }
  std::printf("%d of %zu frames merged; parts of the rest: %d done, %d stale, %d missing, %d failed\n", merged,
              plan.frames.size(), done, stale, missing, failed);
  return kExitOk;
}

int runFarm(const FarmArgs& args) {
  if (args.recipe.empty()) throw UsageError("farm needs a recipe (or: farm status OUTDIR)");
  if (!args.slurm && args.plan.empty()) throw UsageError("farm writes Slurm job sets: pass --slurm (or --plan json for the task graph)");
  FarmSpec spec = specOf(args);
  if (!args.nanoCodec.empty() && !args.nanovdb) throw UsageError("--nanovdb-codec needs --nanovdb");
  // fpN takes its budget from a bake's target and expected error; the parts bake the resolved
  // --sampling and carry neither, so their merges would have no budget to spend.
  if (nanoCodecOption(args.nanoCodec) == NanoCodec::kFpN)
    throw UsageError("--nanovdb-codec fpN: a farm's parts carry no error budget (they bake the resolved --sampling); "
                     "use fp16, fp8 or fp4, or convert the merged frames of a --target-error bake");
  memoryLimitOption(args.maxMemory);  // refused before anything is written; each task applies it
  const Recipe original = loadRecipe(args.recipe, args.sets);
  partitionFor(original, args.parts, false);  // refuses a count the domain cannot take before writing
  // A target error (flag or the recipe's) is resolved here, once, for every frame of the set:
  // each part then bakes the chosen sampling (--sampling) instead of probing the whole domain
  // itself, and all parts of a frame use the same one. The probe's sidecar lands in OUTDIR.
  BakeSettings settings = requestedSettings(original, false, {args.quality, args.precision, "", args.targetError});
  const BakeAccuracy accuracy = resolveBakeAccuracy(original, framesToBake(original, args.frames),
                                                    {spec.outDir, 0, false, args.plan == "json" ? stderr : stdout}, &settings);
  if (accuracy.resolution) {
    spec.sampling = accuracy.resolution->choice.candidate;
    spec.targetError = formatTargets(accuracy.resolution->targets);
  }
  fs::create_directories(spec.jobDir + "/logs");
  spec.recipe = snapshotRecipe(args.recipe, args.sets, spec.jobDir + "/recipe");
  const Recipe recipe = loadRecipe(spec.recipe, spec.sets);
  if (recipe.hash != original.hash)
    throw UsageError(args.recipe + ": its snapshot in " + spec.jobDir +
                     "/recipe bakes something else (a file it reads lies outside its directory?)");
  const FarmPlan plan = buildFarmPlan(recipe, spec);
  writeText(spec.jobDir + "/spec", spec.serialise());
  writeText(spec.jobDir + "/VERSION", std::string("vdbake " VDBAKE_VERSION " at ") + spec.vdbake + "\n");
  writeText(spec.jobDir + "/plan.json", farmPlanJson(plan, spec) + "\n");
  writeScripts(plan, spec, recipe);
  std::vector<const FarmTask*> all;
  for (const FarmTask& t : plan.tasks) all.push_back(&t);
  writeText(spec.jobDir + "/submit.sh", submitScript(plan, spec, all, spec.jobDir + "/tasks.txt"), true);
  // The USD layer now, with the job set: the farm knows every frame's path and grid; the extent
  // is the domain (which holds every active voxel), since nothing is baked yet.
  std::string layerPath;
  if (spec.usd) {
    std::vector<UsdVolumeFrame> frames;
    for (int64_t f : plan.frames) frames.push_back({f, outputPaths(recipe, spec.outDir, f).vdb});
    layerPath = usdLayerPath(recipe, spec.outDir);
    writeUsdLayer(layerPath, usdLayerFromRecipe(recipe, frames));
  }
  if (args.plan == "json") {
    std::printf("%s\n", farmPlanJson(plan, spec).c_str());
    return kExitOk;
  }
  if (!args.submit) {
    std::printf("wrote the job set for %s (%zu frames x %d parts, %s) in %s:\n", recipe.name.c_str(), plan.frames.size(),
                plan.partition.count, describePartition(plan.partition).c_str(), spec.jobDir.c_str());
    std::printf("  recipe snapshot %s\n  part.sbatch, merge.sbatch, tasks.txt, plan.json, spec, VERSION\n", spec.recipe.c_str());
    if (!layerPath.empty()) std::printf("  USD layer %s (the frames' .vdb as they are merged)\n", layerPath.c_str());
    std::printf("submit with:\n  sh %s/submit.sh\n(its first line: cd %s && sbatch --parsable --array=0-%zu%s part.sbatch tasks.txt)\n",
                spec.jobDir.c_str(), spec.jobDir.c_str(), std::min<size_t>(plan.tasks.size() - plan.frames.size(), 1000) - 1,
                spec.maxParallel > 0 ? ("%" + std::to_string(spec.maxParallel)).c_str() : "");
    return kExitOk;
  }
  // Re-submission: the old set's pending jobs go; only what is missing or stale runs again.
  const std::string jobsFile = spec.jobDir + "/jobs";
  cancelPending(jobsFile);
  std::map<int64_t, bool> frameDone;
  for (const FarmTask& t : plan.tasks)
    if (t.kind == "merge") frameDone[t.frame] = taskDone(recipe, t, spec, plan);
  std::vector<const FarmTask*> todo;
  for (const FarmTask& t : plan.tasks) {
    if (frameDone[t.frame]) continue;
    if (t.kind == "part" && taskDone(recipe, t, spec, plan)) continue;
    todo.push_back(&t);
  }
  if (todo.empty()) {
    std::printf("every frame of %s is merged and up to date in %s; nothing to submit\n", recipe.name.c_str(), spec.outDir.c_str());
    writeText(jobsFile, "");
    return kExitOk;
  }
  const std::string stamp = std::to_string(std::time(nullptr));
  const std::string script = spec.jobDir + "/submit_" + stamp + ".sh";
  writeText(script, submitScript(plan, spec, todo, spec.jobDir + "/tasks_" + stamp + ".txt"), true);
  int status = 0;
  const std::string out = run("sh " + shellQuote(script), &status);
  std::string ids;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("job ", 0) == 0) ids += line.substr(4) + "\n";
  writeText(jobsFile, ids);
  if (status != 0) throw std::runtime_error("sbatch failed (" + script + "): " + out);
  size_t parts = 0;
  for (const FarmTask* t : todo) parts += t->kind == "part";
  std::printf("submitted %zu part tasks and %zu merges of %s; job ids:\n%s", parts, todo.size() - parts, recipe.name.c_str(),
              ids.c_str());
  return kExitOk;
}

}  // namespace

Command addFarmCommand(CLI::App& app) {
  auto args = std::make_shared<FarmArgs>();
  auto* cmd = app.add_subcommand("farm", "Write (and submit) a Slurm job set: frames x parts, merged per frame");
  cmd->add_option("recipe", args->recipe, "Recipe file (TOML)");
  cmd->add_flag("--slurm", args->slurm, "Write a Slurm job set (sbatch scripts and a submit script)");
  cmd->add_option("--parts", args->parts, "Parts per frame (the domain's fixed partition)")->check(CLI::Range(1, 100000));
  cmd->add_option("--frames", args->frames, "Frames of an animated recipe: 12 or 10-20");
  cmd->add_option("--partition", args->partition, "Slurm partition to submit to (default: the cluster's)");
  cmd->add_option("--max-parallel", args->maxParallel, "Run at most K part tasks at once (the array's %K)")->check(CLI::Range(1, 1000000));
  cmd->add_option("--cpus-per-task", args->cpusPerTask, "Threads per part task (default: from the part's size, 1 to 8)")
      ->check(CLI::Range(1, 4096));
  cmd->add_flag("--submit", args->submit, "Submit it (sbatch); again after a failure, it re-runs only what is missing or stale");
  cmd->add_option("-o,--out", args->outDir, "Output directory (shared by every node); the job set goes to OUT/farm")
      ->capture_default_str();
  cmd->add_option("--plan", args->plan, "Print the task graph for other farm managers")->check(CLI::IsMember({"json"}));
  cmd->add_option("--set", args->sets, "Override a recipe value (passed to every task)");
  cmd->add_flag("--half", args->half, "Store float grids as half floats");
  addCompressionOption(*cmd, args->compression);
  cmd->add_option("--quality", args->quality, "Preset: draft, preview, final, reference")
      ->check(CLI::IsMember({"draft", "preview", "final", "reference"}));
  cmd->add_option("--precision", args->precision, "Noise kernels: float or double")->check(CLI::IsMember({"float", "double"}));
  cmd->add_flag("--no-cull", args->noCull, "Evaluate every leaf (same voxels, slower)");
  cmd->add_option("--target-error", args->targetError,
                  "Resolved once, here: every part bakes the cheapest sampling meeting E (E, or grid=E,...)");
  cmd->add_option("--max-memory", args->maxMemory, "Memory each task's bake may use (passed to every task), e.g. 16G");
  cmd->add_flag("--nanovdb", args->nanovdb, "Each frame's merge also writes NAME[_FFFF].nvdb (parts never do)");
  addNanoCodecOption(*cmd, args->nanoCodec);
  cmd->add_flag("--usd", args->usd, "Write NAME.usda over the job set's frames now, with the job set");
  auto* status = cmd->add_subcommand("status", "Which frames and parts of a job set are done, stale, missing or failed");
  status->add_option("outdir", args->statusDir, "The job set's output directory")->required();
  return {cmd, [args, status]() { return status->parsed() ? runStatus(args->statusDir) : runFarm(*args); }};
}

}  // namespace vdbake::cli
