#include "job/farm_plan.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "bake/memory_estimate.h"
#include "job/bake_accuracy.h"
#include "job/bake_key.h"
#include "job/bake_parts.h"
#include "job/request_error.h"
#include "job/frames.h"
#include "io/bake_output.h"
#include "util/json.h"

namespace vdbake::job {
namespace {

/// A task's memory: the worst-case estimate plus what the process needs besides its grids
/// (the measured rule, README: 1.25 x grids + 64 MiB).
uint64_t withOverhead(uint64_t grids) { return static_cast<uint64_t>(1.25 * static_cast<double>(grids)) + (uint64_t{64} << 20); }

/// Threads for a part from its size: one per 16 M voxels, 1 to 8.
int cpusFor(uint64_t voxels) { return static_cast<int>(std::clamp<uint64_t>((voxels + (16u << 20) - 1) / (16u << 20), 1, 8)); }

std::vector<std::string> frameArgs(const FarmPlan& plan, int64_t frame) {
  if (!plan.animated) return {};
  return {"--frames", std::to_string(frame)};
}

/// What a frame's merge writes: the single bake's files, and the .nvdb with --nanovdb (the
/// merge writes it, never a part).
OutputPaths mergedPaths(const Recipe& recipe, const FarmSpec& spec, int64_t frame) {
  OutputPaths p = outputPaths(recipe, spec.outDir, frame);
  if (spec.request.flag("nanovdb")) p.nvdb = nanoVdbPathOf(p.vdb);
  return p;
}

}  // namespace

const char* taskKindName(TaskKind kind) { return kind == TaskKind::kPart ? "part" : "merge"; }

FarmPlan buildFarmPlan(const Recipe& recipe, const FarmSpec& spec) {
  FarmPlan plan;
  plan.partition = *partitionFor(recipe, spec.parts, false);
  plan.frames = framesToBake(recipe, spec.request.text("frames"));
  plan.animated = recipe.animation.enabled;
  // The settings every part bakes with, as its bake resolves them from the options it is given
  // (so a task's key here is the key its output will carry).
  const BakeRequest& r = spec.request;
  BakeSettings settings = requestedSettings(recipe, r.flag("half") || recipe.half,
                                            {r.text("quality"), r.text("precision"), r.text("sampling"), r.text("target_error")});
  if (!r.text("sampling").empty()) settings.target = r.text("target_error");  // the farm's resolution: keyed by its target
  const std::string wholeKey = wholeBakeKey(recipe, settings);
  const std::vector<std::string> options = spec.partOptions();
  // A merge holds the output and one part. The worst case (every voxel active) is what makes a
  // sparse frame too big for one node, so the merge asks for the bounds pass's bound instead:
  // the frame's leaves that can hold an active voxel, twice (output, and a part within it).
  const Quality& quality = settings.quality;
  const auto bytesPerLeaf = static_cast<uint64_t>(bakeBytesPerLeaf(recipe));
  for (int64_t frame : plan.frames) {
    const LeafPlan bound = planLeaves(recipe, bakeTimeOf(recipe, frame, quality), !r.flag("no_cull"), VoxelRange::whole(recipe.domain));
    FarmTask merge;
    merge.kind = TaskKind::kMerge;
    merge.frame = frame;
    merge.id = "merge_" + std::to_string(frame);
    merge.key = wholeKey;
    for (int i = 1; i <= plan.partition.count; ++i) {
      const PartChoice part = choosePart(plan.partition, i);
      FarmTask t;
      t.kind = TaskKind::kPart;
      t.frame = frame;
      t.part = i;
      t.id = "part_" + std::to_string(frame) + "_" + std::to_string(i);
      t.command = {spec.vdbake, "bake", spec.recipe, "-o", spec.outDir, "--parts", std::to_string(plan.partition.count),
                   "--part", std::to_string(i)};
      const auto f = frameArgs(plan, frame);
      t.command.insert(t.command.end(), f.begin(), f.end());
      t.command.insert(t.command.end(), {"--threads", "$SLURM_CPUS_PER_TASK"});
      t.command.insert(t.command.end(), options.begin(), options.end());
      t.inputs = {spec.recipe};
      t.outputs = {outputPaths(recipe, spec.outDir, frame, part.suffix).vdb};
      t.memoryBytes = withOverhead(estimateBakeBytes(recipe, part.range));
      t.cpus = spec.cpusPerTask > 0 ? spec.cpusPerTask : cpusFor(rangeVoxels(part.range));
      t.key = partBakeKey(recipe, settings, part.suffix);
      merge.inputs.push_back(t.outputs[0]);
      merge.after.push_back(t.id);
      plan.tasks.push_back(std::move(t));
    }
    merge.command = {spec.vdbake, "merge"};
    const std::vector<std::string> mergeOptions = spec.mergeOptions();
    merge.command.insert(merge.command.end(), mergeOptions.begin(), mergeOptions.end());
    const OutputPaths out = mergedPaths(recipe, spec, frame);
    merge.command.insert(merge.command.end(), {"-o", out.vdb});
    merge.command.insert(merge.command.end(), merge.inputs.begin(), merge.inputs.end());
    merge.outputs = out.previews;
    if (!out.nvdb.empty()) merge.outputs.push_back(out.nvdb);
    merge.outputs.push_back(out.vdb);
    const uint64_t kept = bound.stats.leavesKept + bound.tiles.size();
    merge.memoryBytes = withOverhead(2 * kept * bytesPerLeaf);
    merge.cpus = 1;
    plan.tasks.push_back(std::move(merge));
  }
  return plan;
}

bool taskDone(const Recipe& recipe, const FarmTask& task, const FarmSpec& spec, const FarmPlan& plan) {
  if (task.kind == TaskKind::kMerge) return outputsUpToDate(mergedPaths(recipe, spec, task.frame), task.key);
  OutputPaths p = outputPaths(recipe, spec.outDir, task.frame, partSuffix(task.part, plan.partition.count));
  p.previews.clear();
  return outputsUpToDate(p, task.key);
}

std::string farmPlanJson(const FarmPlan& plan, const FarmSpec& spec) {
  json::Writer w;
  w.beginObject();
  w.key("vdbake").value(spec.vdbake);
  w.key("version").value(VDBAKE_VERSION);
  w.key("recipe").value(spec.recipe);
  w.key("out").value(spec.outDir);
  w.key("parts").value(plan.partition.count);
  w.key("partition").value(describePartition(plan.partition));
  w.key("frames").beginArray();
  for (int64_t f : plan.frames) w.value(f);
  w.end();
  // A target error is resolved once, here: its choice is in every part's command (--sampling).
  for (const char* name : {"target_error", "sampling"}) {
    if (spec.request.text(name).empty()) w.key(name).null();
    else w.key(name).value(spec.request.text(name));
  }
  w.key("tasks").beginArray();
  for (const FarmTask& t : plan.tasks) {
    w.beginObject();
    w.key("id").value(t.id);
    w.key("kind").value(taskKindName(t.kind));
    w.key("frame").value(t.frame);
    if (t.kind == TaskKind::kPart) w.key("part").value(t.part);
    const auto list = [&w](const char* name, const std::vector<std::string>& items) {
      w.key(name).beginArray();
      for (const auto& s : items) w.value(s);
      w.end();
    };
    list("command", t.command);
    list("inputs", t.inputs);
    list("outputs", t.outputs);
    list("after", t.after);
    w.key("resources").beginObject();
    w.key("memory_bytes").value(t.memoryBytes);
    w.key("cpus").value(t.cpus);
    w.end();
    w.key("key").value(t.key);
    w.end();
  }
  w.end();
  w.end();
  return w.str();
}

std::string shellQuote(const std::string& s) {
  // $SLURM_CPUS_PER_TASK stays a variable for the shell to expand at run time.
  if (s == "$SLURM_CPUS_PER_TASK") return "\"$SLURM_CPUS_PER_TASK\"";
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace vdbake::job
