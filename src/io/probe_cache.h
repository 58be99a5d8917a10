// The sidecar of probe results (`NAME.probe` in the output directory) that a target error's
// resolution (job/target_resolution.h) reads and writes, so a re-bake with the same recipe,
// overrides, frames and target does not probe again. Plain text, doubles in hexadecimal (exact
// round trip); a sidecar that does not parse or carries another key is ignored. In io, not bake:
// it is written through io/atomic_file.h.
#pragma once

#include <string>
#include <vector>

#include "bake/target_error.h"

namespace vdbake {

/// Identifies a probe: the recipe hash (text, overrides, input files), the probed frames, the
/// targets, the program version and the model constants.
std::string probeCacheKey(const Recipe& recipe, const std::vector<int64_t>& probedFrames, const std::string& targets);

std::string probeCachePath(const Recipe& recipe, const std::string& dir);

/// The frames the sidecar at `path` was probed at (its plan); empty when it does not parse.
std::vector<int64_t> probedFramesOf(const std::string& path);

/// Fills `figures` from the sidecar when it holds `key` and the recipe's grids; false otherwise.
bool readProbeCache(const std::string& path, const std::string& key, const Recipe& recipe, ProbeFigures* figures);

/// Writes the sidecar atomically (creating its directory). A failure is not fatal to the bake:
/// it is reported on stderr and the next bake probes again.
void writeProbeCache(const std::string& path, const std::string& key, const ProbeFigures& figures);

}  // namespace vdbake
