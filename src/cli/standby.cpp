#include "cli/standby.h"

#include <unistd.h>

#include <cstring>

#include "cli/commands.h"
#include "util/command_line.h"
#include "util/limits.h"

namespace vdbake::cli {

const char kStandbyHelp[] =
    "vdbake --standby: start now, then wait for one command line on stdin, a line holding a JSON\n"
    "array of strings (e.g. [\"bake\", \"marble.toml\", \"-o\", \"out\"]), and run it as if given as\n"
    "arguments; the rest of stdin is the command's stdin. Stdin ending first: exit 0.";

bool isStandby(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--standby") != 0) return false;
  if (argc > 2) throw UsageError("--standby takes no arguments: the command comes on stdin as a JSON array of strings");
  return true;
}

std::optional<std::vector<std::string>> readStandbyCommand() {
  const std::optional<std::string> line = readLine(STDIN_FILENO, limits::kMaxCommandLineBytes);
  if (!line) return std::nullopt;
  return parseCommandLine(*line);
}

}  // namespace vdbake::cli
