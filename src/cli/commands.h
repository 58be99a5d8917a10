// Subcommands. Each adds itself to the CLI11 app and returns the function that runs it; the
// function returns the exit status: 0 success, 2 bad input, 1 runtime failure.
#pragma once

#include <functional>
#include <stdexcept>

#include <CLI/CLI.hpp>

namespace vdbake::cli {

using Runner = std::function<int()>;

struct Command {
  CLI::App* app;  ///< the subcommand, to know whether it was chosen
  Runner run;
};

/// Bad command-line input that CLI11 itself cannot see (exit status 2).
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

Command addBakeCommand(CLI::App& app);
Command addListCommand(CLI::App& app);
Command addInfoCommand(CLI::App& app);
Command addSliceCommand(CLI::App& app);
Command addTradeoffCommand(CLI::App& app);
Command addLevelSetCommand(CLI::App& app);
Command addMergeCommand(CLI::App& app);
Command addCompareCommand(CLI::App& app);
Command addFarmCommand(CLI::App& app);
Command addConvertCommand(CLI::App& app);
Command addRecipeCommand(CLI::App& app);
Command addSetCommand(CLI::App& app);

constexpr int kExitOk = 0;
constexpr int kExitRuntime = 1;
constexpr int kExitBadInput = 2;

}  // namespace vdbake::cli
