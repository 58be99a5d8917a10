// A sequence's frames written while the next frame bakes. OpenVDB writes a grid serially
// (~0.4 GB/s of float input), so each frame's files are written on a thread of their own: at
// most one write in flight, so at most two frames' grids in memory (only when two fit; else
// frame by frame). Frames are reported in order; a failed write stops the sequence with its error.
#pragma once

#include <cstdint>
#include <functional>
#include <future>
#include <memory>

#include "bake/baker.h"
#include "io/bake_output.h"

namespace vdbake {

class FrameSequenceWriter {
 public:
  /// Writes one frame's files (writeBakeOutputs with the bake's key and metadata); runs on the
  /// writer's thread.
  using WriteFrame = std::function<WriteStats(const BakeResult& result, const OutputPaths& paths, int64_t frame)>;
  /// Told of each written frame, in frame order, on the caller's thread (summaries, JSON events).
  using Written = std::function<void(const BakeResult& result, const OutputPaths& paths, int64_t frame, const WriteStats& stats)>;

  /// `overlap`: a frame's write may run while the next frame bakes (the memory estimate says two
  /// frames fit).
  FrameSequenceWriter(bool overlap, WriteFrame write, Written written);
  /// Waits for a write still in flight, without reporting it (a failure is already being reported).
  ~FrameSequenceWriter();
  FrameSequenceWriter(const FrameSequenceWriter&) = delete;
  FrameSequenceWriter& operator=(const FrameSequenceWriter&) = delete;

  /// Before a frame bakes: without overlap, the frame in flight finishes (and is reported) first.
  void beforeBake();
  /// Finishes the frame in flight, then starts writing this one.
  void write(BakeResult result, OutputPaths paths, int64_t frame);
  /// Waits for the frame in flight and reports it; rethrows its write's error. A no-op when none.
  void finish();
  /// True while a frame is being written (or written and not yet reported).
  bool writing() const { return static_cast<bool>(mInFlight); }

 private:
  struct Frame {
    BakeResult result;
    OutputPaths paths;
    int64_t frame = 0;
    std::future<WriteStats> done;
  };
  bool mOverlap;
  WriteFrame mWrite;
  Written mWritten;
  std::unique_ptr<Frame> mInFlight;
};

}  // namespace vdbake
