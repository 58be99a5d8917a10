// vdbake farm: maps its arguments to a farm spec and prints what the job room did with it
// (job/farm_job.h): writes (and with --submit, submits) a self-contained Slurm job set for a bake
// split into frames x parts, merged per frame; `farm status OUTDIR` reads its state from the files.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli/bake_request_options.h"
#include "cli/commands.h"
#include "job/farm_job.h"

namespace vdbake::cli {
namespace {

namespace fs = std::filesystem;

struct FarmArgs {
  std::string recipe;
  bool slurm = false;
  bool submit = false;
  std::string plan;
  std::string outDir = "out";
  std::string statusDir;
  job::FarmSpec spec;  ///< --parts, --partition, --max-parallel, --cpus-per-task and the bake options
};

int runFarm(FarmArgs& args) {
  if (args.recipe.empty()) throw UsageError("farm needs a recipe (or: farm status OUTDIR)");
  if (!args.slurm && args.plan.empty()) throw UsageError("farm writes Slurm job sets: pass --slurm (or --plan json for the task graph)");
  job::FarmSpec& spec = args.spec;
  std::error_code ec;
  spec.vdbake = fs::read_symlink("/proc/self/exe", ec).string();
  spec.outDir = fs::absolute(args.outDir).lexically_normal().string();
  spec.jobDir = spec.outDir + "/farm";
  const bool json = args.plan == "json";
  const job::FarmJobSet set = job::writeFarmJobSet(args.recipe, spec, json ? stderr : stdout);
  if (json) std::printf("%s\n", job::farmPlanJson(set.plan, set.spec).c_str());
  else std::printf("%s", (args.submit ? job::submitFarmJobSet(set) : job::describeJobSet(set)).c_str());
  return kExitOk;
}

}  // namespace

Command addFarmCommand(CLI::App& app) {
  auto args = std::make_shared<FarmArgs>();
  auto* cmd = app.add_subcommand("farm", "Write (and submit) a Slurm job set: frames x parts, merged per frame");
  cmd->add_option("recipe", args->recipe, "Recipe file (TOML)");
  cmd->add_flag("--slurm", args->slurm, "Write a Slurm job set (sbatch scripts and a submit script)");
  cmd->add_option("--parts", args->spec.parts, "Parts per frame (the domain's fixed partition)")->check(CLI::Range(1, 100000));
  cmd->add_option("--partition", args->spec.partition, "Slurm partition to submit to (default: the cluster's)");
  cmd->add_option("--max-parallel", args->spec.maxParallel, "Run at most K part tasks at once over the whole set (each array's %K, arrays one after another)")->check(CLI::Range(1, 1000000));
  cmd->add_option("--cpus-per-task", args->spec.cpusPerTask, "Threads per part task (default: from the part's size, 1 to 8)")
      ->check(CLI::Range(1, 4096));
  cmd->add_flag("--submit", args->submit, "Submit it (sbatch); again after a failure, it re-runs only what is missing or stale");
  cmd->add_option("-o,--out", args->outDir, "Output directory (shared by every node); the job set goes to OUT/farm")
      ->capture_default_str();
  cmd->add_option("--plan", args->plan, "Print the task graph for other farm managers")->check(CLI::IsMember({"json"}));
  addBakeRequestOptions(*cmd, args->spec.request, job::kFarm);
  auto* status = cmd->add_subcommand("status", "Which frames and parts of a job set are done, stale, missing or failed");
  status->add_option("outdir", args->statusDir, "The job set's output directory")->required();
  return {cmd, [args, status]() {
    if (!status->parsed()) return runFarm(*args);
    std::printf("%s", job::farmStatus(args->statusDir).c_str());
    return kExitOk;
  }};
}

}  // namespace vdbake::cli
