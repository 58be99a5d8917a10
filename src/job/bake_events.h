// A bake as events: start, progress (leaves evaluated after culling, per frame), frame (each
// written frame, or one found up to date), the USD layer, summary, error. One interface, consumed by the text
// printer (cli/text_bake_events.h) and the JSON printer (`--progress json`,
// cli/json_bake_events.h); `bake` only says what happened and never prints itself.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bake/baker.h"
#include "bake/progress.h"
#include "io/bake_output.h"
#include "io/usda_writer.h"
#include "recipe/recipe.h"

namespace vdbake::job {

/// What a bake is about to do, once its settings are resolved and before the first frame.
struct BakeStart {
  const Recipe& recipe;
  const std::vector<int64_t>& frames;
  const Quality& quality;
  const std::string& outDir;
  std::string expectedError;  ///< the accuracy the settings promise (bake_accuracy.h)
};

/// One consumer of a bake's events. Progress comes through ProgressSink (on the reporter
/// thread); the others come from the bake's thread, in order: start, then per frame
/// beginFrame and frame (or upToDate alone), then summary; error instead of what is left.
class BakeEvents : public ProgressSink {
 public:
  virtual void start(const BakeStart& start) = 0;
  /// The frame the following progress events belong to.
  virtual void beginFrame(int64_t frame) = 0;
  virtual void frame(int64_t frame, const OutputPaths& paths, const BakeResult& result, const WriteStats& written) = 0;
  virtual void upToDate(int64_t frame, const OutputPaths& paths) = 0;
  /// The USD layer written over the frames (--usd), after the last frame.
  virtual void usdLayer(const std::string& path, const UsdVolumeLayer& layer) = 0;
  virtual void summary(uint64_t baked, uint64_t upToDate, double seconds) = 0;
  virtual void error(const std::string& message) = 0;
  /// Whether this consumer shows progress (only one of a list does: the first that does).
  virtual bool showsProgress() const = 0;
};

/// Hands every event to each consumer in turn (JSON on stdout and text on stderr), and names
/// the one that shows progress.
class BakeEventList {
 public:
  explicit BakeEventList(std::vector<BakeEvents*> consumers) : mConsumers(std::move(consumers)) {}
  void start(const BakeStart& start);
  void beginFrame(int64_t frame);
  void frame(int64_t frame, const OutputPaths& paths, const BakeResult& result, const WriteStats& written);
  void upToDate(int64_t frame, const OutputPaths& paths);
  void usdLayer(const std::string& path, const UsdVolumeLayer& layer);
  void summary(uint64_t baked, uint64_t upToDate, double seconds);
  void error(const std::string& message);
  /// The first consumer that shows progress, or null (nothing shown).
  ProgressSink* progressSink() const;

 private:
  std::vector<BakeEvents*> mConsumers;
};

}  // namespace vdbake::job
