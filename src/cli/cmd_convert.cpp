// vdbake convert: maps its arguments to a convert request (job/convert_job.h writes .nvdb files
// beside .vdb files already baked, and/or a .usda layer of them).

#include <memory>

#include "cli/commands.h"
#include "cli/nanovdb_option.h"
#include "job/convert_job.h"

namespace vdbake::cli {

Command addConvertCommand(CLI::App& app) {
  auto args = std::make_shared<job::ConvertRequest>();
  auto* cmd = app.add_subcommand("convert", "Write NanoVDB (.nvdb) or a USD layer (.usda) for .vdb files already baked");
  cmd->add_option("inputs", args->inputs,
                  "A .vdb, several, a directory holding one frame sequence, or a pattern (out/flame_####.vdb, out/flame_*.vdb)")
      ->required();
  cmd->add_flag("--nanovdb", args->nanovdb, "Write IN.nvdb beside each IN.vdb: every grid, the same values and active voxels");
  addNanoCodecOption(*cmd, args->codec);
  cmd->add_flag("--usd", args->usd, "Write NAME.usda: a Volume prim with one OpenVDBAsset per grid, time-sampled per frame");
  cmd->add_option("--usd-out", args->usdPath, "Where the .usda goes (default: NAME.usda beside the .vdb files)");
  return {cmd, [args]() {
    job::runConvert(*args, stdout);
    return kExitOk;
  }};
}

}  // namespace vdbake::cli
