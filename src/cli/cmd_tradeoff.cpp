// vdbake tradeoff: maps its arguments to a tradeoff request (job/tradeoff_job.h measures,
// prints the table and writes the CSV and the plot).

#include <memory>

#include "cli/bake_request_options.h"
#include "cli/commands.h"
#include "job/tradeoff_job.h"

namespace vdbake::cli {

Command addTradeoffCommand(CLI::App& app) {
  auto args = std::make_shared<job::TradeoffRequest>();
  auto replot = std::make_shared<bool>(false);
  auto* cmd = app.add_subcommand("tradeoff", "Measure time per voxel against error for each quality setting");
  cmd->add_option("recipe", args->recipe, "Recipe file (TOML)")->required();
  addBakeRequestOptions(*cmd, args->request, job::kTradeoff);
  cmd->add_option("--region", args->region,
                  "Measure only the world box x0,y0,z0,x1,y1,z1 (default: the domain, or a centred 64^3 box of a "
                  "domain over 96^3)");
  cmd->add_option("--reference-samples", args->referenceSamples, "Supersample K of the reference (also bakes K-2)")
      ->capture_default_str()
      ->check(CLI::Range(1, 8));
  cmd->add_flag("--replot", *replot, "Redraw OUTDIR/NAME_tradeoff.svg from the CSV of an earlier run; measures nothing");
  return {cmd, [args, replot]() {
    if (*replot) job::replotTradeoff(*args, stdout);
    else job::runTradeoff(*args, stdout);
    return kExitOk;
  }};
}

}  // namespace vdbake::cli
