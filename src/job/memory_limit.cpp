#include "job/memory_limit.h"

#include "bake/memory_estimate.h"
#include "job/request_error.h"

namespace vdbake::job {

uint64_t memoryLimitOption(const std::string& given) {
  uint64_t limit = defaultMemoryLimit();
  if (!given.empty() && !parseByteSize(given, &limit))
    throw RequestError("--max-memory " + given + ": expected a size like 512M, 20G or 2T");
  return limit;
}

bool refuseIfTooLarge(const Recipe& recipe, const VoxelRange& range, uint64_t limit, bool dryRun) {
  const uint64_t need = estimateBakeBytes(recipe, range);
  if (need <= limit) return need <= limit / 2;
  std::string dims;
  for (int a = 0; a < 3; ++a) dims += (a ? " x " : "") + std::to_string(range.extent(a));
  throw RecipeError(recipe.domainLocation + ": this bake may need up to " + formatBytes(static_cast<double>(need)) +
                    " (" + dims + " voxels, " + std::to_string(recipe.grids.size()) +
                    " grids) but the memory limit is " + formatBytes(static_cast<double>(limit)) +
                    "; use a larger voxel_size, --region, or --max-memory SIZE (e.g. --max-memory " +
                    std::to_string(need / (uint64_t{1} << 30) + 1) + "G) to try anyway" +
                    (dryRun ? "; bake refuses it (dry run: nothing baked)" : "; --dry-run counts without baking"));
}

}  // namespace vdbake::job
