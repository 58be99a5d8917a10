// `vdbake tradeoff`: bakes a recipe (or a region) at each quality setting, measures time per
// voxel against error relative to a supersampled reference (bake/tradeoff.h), prints the table
// and writes NAME_tradeoff.csv and NAME_tradeoff.svg (a log-log plot); or redraws the plot from
// an earlier run's CSV.
#pragma once

#include <cstdio>
#include <string>

#include "job/bake_request.h"

namespace vdbake::job {

struct TradeoffRequest {
  std::string recipe;    ///< the recipe file
  BakeRequest request;   ///< -o, --threads, --set: the bake options tradeoff takes
  std::string region;    ///< its own: the default is a centred box, not the domain
  int referenceSamples = 6;
};

/// Measures every setting, prints the table to `out` and writes the CSV and the plot together.
/// RequestError / RecipeError for bad input.
void runTradeoff(const TradeoffRequest& request, std::FILE* out);
/// --replot: redraws NAME_tradeoff.svg from the CSV of an earlier run; measures nothing.
void replotTradeoff(const TradeoffRequest& request, std::FILE* out);

}  // namespace vdbake::job
