#include "cli/memory_limit.h"

#include "bake/memory_estimate.h"
#include "cli/commands.h"

namespace vdbake::cli {

uint64_t memoryLimitOption(const std::string& given) {
  uint64_t limit = defaultMemoryLimit();
  if (!given.empty() && !parseByteSize(given, &limit))
    throw UsageError("--max-memory " + given + ": expected a size like 512M, 20G or 2T");
  return limit;
}

}  // namespace vdbake::cli
