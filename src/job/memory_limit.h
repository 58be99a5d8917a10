// `--max-memory SIZE` and the refusal of a bake that would not fit: one parser, one message,
// for bake, its dry run and farm.
#pragma once

#include <cstdint>
#include <string>

#include "bake/culling.h"
#include "recipe/recipe.h"

namespace vdbake::job {

/// The memory limit `--max-memory given` sets: the default (80% of RAM) when `given` is empty,
/// RequestError when it is not a size like 512M, 20G or 2T.
uint64_t memoryLimitOption(const std::string& given);

/// Refuses (RecipeError at the recipe's domain, the line bake prints) a bake of `range` whose
/// one-frame estimate exceeds `limit`; a dry run's message says the bake would be refused.
/// Returns true when two frames fit too (then a frame's write may overlap the next frame's bake).
bool refuseIfTooLarge(const Recipe& recipe, const VoxelRange& range, uint64_t limit, bool dryRun);

}  // namespace vdbake::job
