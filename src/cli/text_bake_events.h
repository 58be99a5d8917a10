// The bake's events as text for people: a progress line on stderr (optional), each frame's
// summary and each up-to-date frame's note on `out` (stdout, or stderr when stdout carries JSON).
#pragma once

#include <cstdio>
#include <memory>
#include <string>

#include "job/bake_events.h"

namespace vdbake::cli {

using job::BakeEvents;
using job::BakeStart;

class TextBakeEvents final : public BakeEvents {
 public:
  /// `progress`: show the progress line (`--progress text`); `stats`: the cull levels per frame.
  TextBakeEvents(std::FILE* out, bool progress, bool stats) : mOut(out), mProgress(progress), mStats(stats) {}

  void start(const BakeStart& start) override;
  void beginFrame(int64_t) override {}
  void frame(int64_t frame, const OutputPaths& paths, const BakeResult& result, const WriteStats& written) override;
  void upToDate(int64_t frame, const OutputPaths& paths) override;
  void usdLayer(const std::string& path, const UsdVolumeLayer& layer) override;
  void summary(uint64_t, uint64_t, double) override {}
  /// Nothing: main prints every error on stderr.
  void error(const std::string&) override {}
  bool showsProgress() const override { return mProgress; }

  // ProgressSink: TextProgressSink's line, labelled with the recipe once start() names it.
  std::chrono::milliseconds firstDelay() const override { return mLine->firstDelay(); }
  std::chrono::milliseconds period() const override { return mLine->period(); }
  void report(const ProgressEvent& event) override { mLine->report(event); }

 private:
  std::FILE* mOut;
  bool mProgress, mStats;
  const Recipe* mRecipe = nullptr;
  std::string mExpectedError;
  std::unique_ptr<TextProgressSink> mLine;
};

}  // namespace vdbake::cli
