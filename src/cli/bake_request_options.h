// The CLI11 options of a bake request, made from its one declaration (job/bake_request.h):
// `bake`, `farm` and `tradeoff` each add the options the table gives them.
#pragma once

#include <CLI/CLI.hpp>

#include "job/bake_request.h"

namespace vdbake::cli {

/// Adds to `cmd` every option of the table that `command` (a job::Commands bit) takes, bound to
/// `request` (which must outlive the parse). Farm's help carries the table's farm note.
void addBakeRequestOptions(CLI::App& cmd, job::BakeRequest& request, job::Commands command);

}  // namespace vdbake::cli
