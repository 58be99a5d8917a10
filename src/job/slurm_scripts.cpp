#include "job/slurm_scripts.h"

#include <algorithm>
#include <cstdlib>
#include <map>

#include "job/job_files.h"
#include "job/request_error.h"

namespace vdbake::job {
namespace {

std::string joinQuoted(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : " ") + shellQuote(w);
  return s;
}

std::string megabytes(uint64_t bytes) { return std::to_string((bytes + (1u << 20) - 1) >> 20); }

/// `--array=0-N[%K]` for an array of `count` tasks.
std::string arrayOption(const FarmSpec& spec, size_t count) {
  return "--array=0-" + std::to_string(count - 1) + (spec.maxParallel > 0 ? "%" + std::to_string(spec.maxParallel) : "");
}

}  // namespace

int maxArraySize() {
  int status = 0;
  const std::string out = runCommand("scontrol show config 2>/dev/null | sed -n 's/^MaxArraySize *= *//p'", &status);
  const int v = std::atoi(out.c_str());
  return v > 1 ? v : 1001;
}

std::string sbatchOutput(const std::string& dir, const std::string& pattern) {
  if (dir.find_first_of("\n\r") != std::string::npos)
    throw RequestError(dir + ": a path with a line break cannot go into an #SBATCH line");
  if (dir.find('%') != std::string::npos)
    throw RequestError(dir + ": sbatch reads % in --output as a pattern (%A, %a, %j); choose an output directory without %");
  const std::string path = dir + "/" + pattern;
  if (path.find_first_of(" \t\"'\\#") == std::string::npos) return path;  // as sbatch reads it already
  std::string q = "\"";
  for (char c : path) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

void writeBatchScripts(const FarmPlan& plan, const FarmSpec& spec, const Recipe& recipe) {
  uint64_t mem = 0, mergeMem = 0;
  int cpus = 1;
  for (const FarmTask& t : plan.tasks) {
    if (t.kind == TaskKind::kPart) {
      mem = std::max(mem, t.memoryBytes);
      cpus = std::max(cpus, t.cpus);
    } else {
      mergeMem = std::max(mergeMem, t.memoryBytes);
    }
  }
  const std::string logs = spec.jobDir + "/logs";
  const std::string partition = spec.partition.empty() ? "" : "#SBATCH --partition=" + spec.partition + "\n";
  const std::vector<std::string> options = spec.partOptions();
  std::string part = "#!/bin/sh\n# vdbake " VDBAKE_VERSION " job set: one farm part (frame, part from line " +
                     std::string("SLURM_ARRAY_TASK_ID + VDBAKE_TASK_OFFSET + 1 of the task list $1)\n") +
                     "#SBATCH --job-name=vdbake-" + recipe.name + "-part\n#SBATCH --cpus-per-task=" + std::to_string(cpus) +
                     "\n#SBATCH --mem=" + megabytes(mem) + "M\n#SBATCH --requeue\n#SBATCH --output=" +
                     sbatchOutput(logs, "slurm-%A_%a.out") + "\n" + partition + "set -eu\n" +
                     "line=$(sed -n \"$((SLURM_ARRAY_TASK_ID + ${VDBAKE_TASK_OFFSET:-0} + 1))p\" \"$1\")\n" +
                     "frame=${line%% *}\npart=${line##* }\n" + "exec >" + shellQuote(logs) +
                     "/part_\"$frame\"_\"$part\".log 2>&1\n" + "exec " +
                     joinQuoted({spec.vdbake, "bake", spec.recipe, "-o", spec.outDir, "--parts",
                                 std::to_string(plan.partition.count)}) +
                     " --part \"$part\"" + (plan.animated ? " --frames \"$frame\"" : "") +
                     " --threads \"${SLURM_CPUS_PER_TASK:-1}\"" + (options.empty() ? "" : " " + joinQuoted(options)) + "\n";
  writeText(spec.jobDir + "/part.sbatch", part, true);
  std::string merge = "#!/bin/sh\n# vdbake " VDBAKE_VERSION " job set: merge one frame's parts (the merge's arguments follow)\n"
                      "#SBATCH --job-name=vdbake-" + recipe.name + "-merge\n#SBATCH --cpus-per-task=1\n#SBATCH --mem=" +
                      megabytes(mergeMem) + "M\n#SBATCH --requeue\n#SBATCH --output=" + sbatchOutput(logs, "slurm-%j.out") + "\n" + partition + "set -eu\nframe=$1\nshift\nexec >" + shellQuote(logs) +
                      "/merge_\"$frame\".log 2>&1\nexec " + shellQuote(spec.vdbake) + " merge \"$@\"\n";
  writeText(spec.jobDir + "/merge.sbatch", merge, true);
}

std::string firstArrayLine(const FarmSpec& spec, size_t parts, int arraySize) {
  const size_t chunk = static_cast<size_t>(arraySize - 1);  // indices 0 .. MaxArraySize - 1; keep one spare
  return "cd " + spec.jobDir + " && sbatch --parsable " + arrayOption(spec, std::min(parts, chunk)) + " part.sbatch tasks.txt";
}

std::string submitScript(const FarmSpec& spec, const std::vector<const FarmTask*>& tasks, const std::string& taskList,
                         int arraySize) {
  std::vector<const FarmTask*> parts;
  for (const FarmTask* t : tasks)
    if (t->kind == TaskKind::kPart) parts.push_back(t);
  std::string list;
  for (const FarmTask* t : parts) list += std::to_string(t->frame) + " " + std::to_string(t->part) + "\n";
  writeText(taskList, list);
  const int chunk = arraySize - 1;  // indices 0 .. MaxArraySize - 1 are allowed; keep one spare
  std::string s = "#!/bin/sh\n# Submits the vdbake job set (sbatch, then merges after their parts).\nset -eu\ncd " +
                  shellQuote(spec.jobDir) + "\n";
  std::map<std::string, std::string> element;  // part task id -> ${aN}_index
  for (size_t off = 0, n = 0; off < parts.size(); off += static_cast<size_t>(chunk), ++n) {
    const size_t count = std::min(parts.size() - off, static_cast<size_t>(chunk));
    const std::string var = "a" + std::to_string(n);
    // %K throttles one array only: under --max-parallel the next array waits for this one, so
    // no more than K part tasks of the whole set run at once.
    const std::string after =
        spec.maxParallel > 0 && n > 0 ? " --dependency=afterany:$a" + std::to_string(n - 1) : std::string();
    s += var + "=$(sbatch --parsable " + arrayOption(spec, count) + after + " --export=ALL,VDBAKE_TASK_OFFSET=" +
         std::to_string(off) + " part.sbatch " + shellQuote(taskList) + ")\n" + var + "=${" + var + "%%;*}\necho \"job $" +
         var + "\"\n";
    for (size_t i = 0; i < count; ++i) element[parts[off + i]->id] = "${" + var + "}_" + std::to_string(i);
  }
  int m = 0;
  for (const FarmTask* t : tasks) {
    if (t->kind != TaskKind::kMerge) continue;
    std::string deps;
    for (const auto& a : t->after)
      if (element.count(a)) deps += ":" + element[a];
    const std::vector<std::string> args(t->command.begin() + 2, t->command.end());
    const std::string var = "m" + std::to_string(m++);
    s += var + "=$(sbatch --parsable" + (deps.empty() ? "" : " --dependency=afterok" + deps + " --kill-on-invalid-dep=yes") +
         " merge.sbatch " + std::to_string(t->frame) + " " + joinQuoted(args) + ")\n" + var + "=${" + var +
         "%%;*}\necho \"job $" + var + "\"\n";
  }
  return s;
}

}  // namespace vdbake::job
