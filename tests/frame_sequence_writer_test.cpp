// The sequence writer: frames reported in order, at most one write in flight, no overlap when
// two frames do not fit, and a failed write stops the sequence with its own error.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "io/frame_sequence_writer.h"

namespace vdbake {
namespace {

struct Recorder {
  std::atomic<int> inFlight{0};
  std::atomic<int> mostInFlight{0};
  std::vector<int64_t> reported;
  int64_t failAt = -1;

  FrameSequenceWriter::WriteFrame writeFn() {
    return [this](const BakeResult&, const OutputPaths& paths, int64_t frame) {
      const int now = ++inFlight;
      int most = mostInFlight.load();
      while (now > most && !mostInFlight.compare_exchange_weak(most, now)) {
      }
      // Later frames finish sooner: only the writer's order can keep the reports in frame order.
      std::this_thread::sleep_for(std::chrono::milliseconds(frame % 2 ? 1 : 20));
      --inFlight;
      if (frame == failAt) throw std::runtime_error(paths.vdb + ": disk full");
      return WriteStats{0.0, static_cast<uint64_t>(frame) * 10, std::nullopt};
    };
  }
  FrameSequenceWriter::Written writtenFn() {
    return [this](const BakeResult&, const OutputPaths& paths, int64_t frame, const WriteStats& stats) {
      EXPECT_EQ(paths.vdb, "f" + std::to_string(frame) + ".vdb");
      EXPECT_EQ(stats.vdbBytes, static_cast<uint64_t>(frame) * 10);
      reported.push_back(frame);
    };
  }
};

OutputPaths pathsOf(int64_t frame) { return OutputPaths{"f" + std::to_string(frame) + ".vdb", "", {}}; }

TEST(FrameSequenceWriter, ReportsInFrameOrderWithOneWriteInFlight) {
  Recorder rec;
  FrameSequenceWriter writer(true, rec.writeFn(), rec.writtenFn());
  for (int64_t f = 1; f <= 6; ++f) {
    writer.beforeBake();
    EXPECT_EQ(rec.reported.size(), static_cast<size_t>(f > 1 ? f - 2 : 0));  // overlap: the previous frame may still write
    writer.write(BakeResult{}, pathsOf(f), f);
    EXPECT_TRUE(writer.writing());
  }
  writer.finish();
  EXPECT_FALSE(writer.writing());
  EXPECT_EQ(rec.reported, (std::vector<int64_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(rec.mostInFlight.load(), 1);
  writer.finish();  // nothing in flight: no second report
  EXPECT_EQ(rec.reported.size(), 6u);
}

TEST(FrameSequenceWriter, WithoutOverlapAFrameIsWrittenBeforeTheNextBakes) {
  Recorder rec;
  FrameSequenceWriter writer(false, rec.writeFn(), rec.writtenFn());
  for (int64_t f = 1; f <= 3; ++f) {
    writer.beforeBake();
    EXPECT_FALSE(writer.writing());
    EXPECT_EQ(rec.reported.size(), static_cast<size_t>(f - 1));
    writer.write(BakeResult{}, pathsOf(f), f);
  }
  writer.finish();
  EXPECT_EQ(rec.reported, (std::vector<int64_t>{1, 2, 3}));
}

TEST(FrameSequenceWriter, AFailedWriteStopsTheSequenceWithItsError) {
  Recorder rec;
  rec.failAt = 2;
  FrameSequenceWriter writer(true, rec.writeFn(), rec.writtenFn());
  writer.write(BakeResult{}, pathsOf(1), 1);
  writer.write(BakeResult{}, pathsOf(2), 2);
  try {
    writer.write(BakeResult{}, pathsOf(3), 3);
    FAIL() << "frame 2's write failed; frame 3 must not start";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "f2.vdb: disk full");
  }
  EXPECT_FALSE(writer.writing());
  EXPECT_EQ(rec.reported, (std::vector<int64_t>{1}));  // the failed frame is never reported
  writer.finish();
  EXPECT_EQ(rec.reported, (std::vector<int64_t>{1}));
}

TEST(FrameSequenceWriter, DestroyedWithAWriteInFlightWaitsForIt) {
  Recorder rec;
  {
    FrameSequenceWriter writer(true, rec.writeFn(), rec.writtenFn());
    writer.write(BakeResult{}, pathsOf(2), 2);  // 20 ms
  }
  EXPECT_EQ(rec.inFlight.load(), 0);
  EXPECT_TRUE(rec.reported.empty());  // unreported: the caller is already failing
}

}  // namespace
}  // namespace vdbake
