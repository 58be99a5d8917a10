// `bake --progress json`: the bake as events, one JSON object a line on stdout (README,
// "Machine-readable output"): start, progress (leaves evaluated after culling, per frame),
// frame (each written frame), summary, error. Human text then goes to stderr.
#pragma once

#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <vector>

#include "bake/baker.h"
#include "bake/progress.h"
#include "io/bake_output.h"
#include "recipe/recipe.h"

namespace vdbake::cli {

class JsonBakeEvents : public ProgressSink {
 public:
  explicit JsonBakeEvents(std::FILE* out = stdout) : mOut(out) {}

  void start(const Recipe& recipe, const std::vector<int64_t>& frames, const Quality& quality,
             const std::string& outDir);
  /// The frame the following progress events belong to.
  void beginFrame(int64_t frame);
  void frame(int64_t frame, const OutputPaths& paths, const BakeResult& result, const WriteStats& written);
  void upToDate(int64_t frame, const OutputPaths& paths);
  void summary(uint64_t baked, uint64_t upToDate, double seconds);
  void error(const std::string& message);

  // ProgressSink: an event every 100 ms from the start (programs want the bar to move).
  std::chrono::milliseconds firstDelay() const override { return std::chrono::milliseconds(100); }
  std::chrono::milliseconds period() const override { return std::chrono::milliseconds(100); }
  bool reportsFinalAlways() const override { return true; }
  void report(const ProgressEvent& event) override;

 private:
  void line(const std::string& json);
  std::FILE* mOut;
  std::mutex mMutex;
  int64_t mFrame = 0;
};

}  // namespace vdbake::cli
