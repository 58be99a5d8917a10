// The files a farm job set is made of, written whole or not at all (AtomicFile), and the
// commands it runs (sbatch, scancel, scontrol) through sh.
#pragma once

#include <string>

namespace vdbake::job {

/// The whole file; RequestError when it cannot be read.
std::string readText(const std::string& path);
/// Writes through AtomicFile, so a job set is never half written; `executable` sets 0755.
void writeText(const std::string& path, const std::string& text, bool executable = false);
/// Runs `command` through sh; its stdout and stderr, and its exit status in *status.
std::string runCommand(const std::string& command, int* status);

}  // namespace vdbake::job
