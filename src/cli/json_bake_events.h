// `bake --progress json`: the bake's events as one JSON object a line on stdout (README,
// "Machine-readable output"). Human text then goes to stderr (the text printer's).
#pragma once

#include <cstdio>
#include <mutex>

#include "job/bake_events.h"

namespace vdbake::cli {

using job::BakeEvents;
using job::BakeStart;

class JsonBakeEvents final : public BakeEvents {
 public:
  explicit JsonBakeEvents(std::FILE* out = stdout) : mOut(out) {}

  void start(const BakeStart& start) override;
  void beginFrame(int64_t frame) override;
  void frame(int64_t frame, const OutputPaths& paths, const BakeResult& result, const WriteStats& written) override;
  void upToDate(int64_t frame, const OutputPaths& paths) override;
  void usdLayer(const std::string& path, const UsdVolumeLayer& layer) override;
  void summary(uint64_t baked, uint64_t upToDate, double seconds) override;
  void error(const std::string& message) override;
  bool showsProgress() const override { return true; }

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
