// A bake, start to end: the recipe and its overrides loaded, the settings resolved (quality,
// target error, parts or region), the memory refusal, the dry run, and the frame loop that bakes
// each frame not up to date and writes it while the next one bakes. It reports through
// BakeEvents and never prints but the dry run's text.
#pragma once

#include <cstdio>

#include "job/bake_events.h"
#include "job/bake_request.h"
#include "recipe/recipe.h"

namespace vdbake::job {

/// Bakes `request` of the recipe `input` (the bake options of job/bake_request.h), telling
/// `events` what happens; `out` takes the dry run's text and a target error's choice.
/// RequestError / RecipeError for bad input (a dry run of a bake too big for memory included,
/// after its text), std::runtime_error for a failure on the way.
void runBake(const RecipeInput& input, const BakeRequest& request, BakeEventList& events, std::FILE* out);

}  // namespace vdbake::job
