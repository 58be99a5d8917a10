// vdbake slice: maps its arguments to a slice request (job/slice_job.h writes the EXR, and the
// PNG when asked, through a grid of an existing .vdb).

#include <memory>

#include "cli/commands.h"
#include "cli/vdb_input.h"
#include "job/slice_job.h"

namespace vdbake::cli {

Command addSliceCommand(CLI::App& app) {
  auto args = std::make_shared<job::SliceRequest>();
  auto* cmd = app.add_subcommand("slice", "Write an EXR slice of a grid of a .vdb");
  cmd->add_option("file", args->file, "A .vdb file")->required();
  cmd->add_option("--grid", args->grid, "Grid name (density, color, ...)")->required();
  cmd->add_option("--axis", args->axis, "Axis normal to the slice")->check(CLI::IsMember({"x", "y", "z"}));
  cmd->add_option("--at", args->at, "World coordinate along the axis (default: the middle)");
  cmd->add_option("-o,--out", args->out, "Output .exr")->required();
  cmd->add_option("--png", args->png, "Also write a tonemapped PNG here");
  return {cmd, [args]() {
    job::writeSlice(*args, openVdbArgument(args->file));
    return kExitOk;
  }};
}

}  // namespace vdbake::cli
