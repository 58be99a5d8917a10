#include "io/frame_sequence_writer.h"

#include <utility>

namespace vdbake {

FrameSequenceWriter::FrameSequenceWriter(bool overlap, WriteFrame write, Written written)
    : mOverlap(overlap), mWrite(std::move(write)), mWritten(std::move(written)) {}

FrameSequenceWriter::~FrameSequenceWriter() {
  // The frame's thread reads mInFlight's result and paths: it must end before they go.
  if (mInFlight && mInFlight->done.valid()) mInFlight->done.wait();
}

void FrameSequenceWriter::beforeBake() {
  if (!mOverlap) finish();
}

void FrameSequenceWriter::write(BakeResult result, OutputPaths paths, int64_t frame) {
  finish();
  auto f = std::make_unique<Frame>();
  f->result = std::move(result);
  f->paths = std::move(paths);
  f->frame = frame;
  Frame& w = *f;
  f->done = std::async(std::launch::async, [this, &w] { return mWrite(w.result, w.paths, w.frame); });
  mInFlight = std::move(f);
}

void FrameSequenceWriter::finish() {
  if (!mInFlight) return;
  // Released before its error propagates or it is reported, so a failed frame is never reported
  // twice and the destructor has nothing left to wait for.
  const std::unique_ptr<Frame> f = std::move(mInFlight);
  const WriteStats stats = f->done.get();
  mWritten(f->result, f->paths, f->frame, stats);
}

}  // namespace vdbake
