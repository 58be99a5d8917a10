// The sidecar of accuracy-probe results (`NAME.probe` in the output directory), so a re-bake with
// the same recipe, overrides, frames and target does not probe again. Plain text, doubles in
// hexadecimal (exact round trip); a sidecar that does not parse or carries another key is ignored.
#pragma once

#include <string>
#include <vector>

#include "bake/target_error.h"

namespace vdbake {

/// Identifies a probe: the recipe hash (text, overrides, input files), the probed frames, the
/// targets, the program version and the model constants.
std::string probeCacheKey(const Recipe& recipe, const std::vector<int64_t>& probedFrames, const std::string& targets);

std::string probeCachePath(const Recipe& recipe, const std::string& dir);

/// Fills `figures` from the sidecar when it holds `key` and the recipe's grids; false otherwise.
bool readProbeCache(const std::string& path, const std::string& key, const Recipe& recipe, ProbeFigures* figures);

/// Writes the sidecar atomically (creating its directory). A failure is not fatal to the bake:
/// it is reported on stderr and the next bake probes again.
void writeProbeCache(const std::string& path, const std::string& key, const ProbeFigures& figures);

}  // namespace vdbake
