// Accuracy on demand through the sidecar of probe results (`NAME.probe` in the output
// directory), so a re-bake with the same recipe, overrides, frames and target does not probe
// again. Plain text, doubles in hexadecimal (exact round trip); a sidecar that does not parse or
// carries another key is ignored. In io, not bake: it is written through io/atomic_file.h.
#pragma once

#include <string>
#include <vector>

#include "bake/target_error.h"

namespace vdbake {

struct ResolveOptions {
  int threads = 0;
  /// Where the sidecar of probe results lives (`NAME.probe` inside); empty: none.
  std::string cacheDir;
  bool writeCache = true;  ///< false: read the sidecar only (a dry run writes nothing)
  /// Never probe: a sidecar that does not hold this resolution is a RecipeError (a farm part
  /// reading its farm's resolution).
  bool requireCache = false;
};

/// Resolves `targets` for the frames `frames` of `recipe` to one Quality: reads the sidecar
/// when it holds this recipe hash (overrides included), these frames and targets, else probes
/// and writes it. Throws as chooseCandidate (and checkTargetGrids, before any probe).
TargetResolution resolveTargetError(const Recipe& recipe, const std::vector<int64_t>& frames,
                                    const std::vector<ErrorTarget>& targets, const ResolveOptions& options);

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
