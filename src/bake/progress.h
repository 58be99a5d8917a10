// Progress of a long bake as events: Progress counts the leaves evaluated (the total is the
// leaves left after culling, set once the bounds pass knows it) and hands snapshots to a sink
// on a reporter thread; the sink decides how to show them (a text line, a JSON object a line).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace vdbake {

struct ProgressEvent {
  uint64_t done = 0;
  uint64_t total = 0;
  double seconds = 0;  ///< since the bake started
  bool final = false;  ///< the last event: the bake finished (done == total)
  bool totalKnown = false;  ///< setTotal was called (before it, `total` is the caller's guess)
};

/// Shows progress events. `report` runs on the reporter thread, one call at a time.
class ProgressSink {
 public:
  virtual ~ProgressSink() = default;
  /// Silence before the first event (short bakes show nothing on a terminal).
  virtual std::chrono::milliseconds firstDelay() const = 0;
  virtual std::chrono::milliseconds period() const = 0;
  virtual void report(const ProgressEvent& event) = 0;
  /// Whether the final event is sent even when no earlier one was.
  virtual bool reportsFinalAlways() const { return false; }
};

/// A line on stderr: silent for the first second, then refreshed in place (a terminal) or
/// every few seconds (a log).
class TextProgressSink : public ProgressSink {
 public:
  explicit TextProgressSink(std::string label);
  std::chrono::milliseconds firstDelay() const override { return std::chrono::milliseconds(1000); }
  std::chrono::milliseconds period() const override;
  void report(const ProgressEvent& event) override;

 private:
  std::string mLabel;
  bool mTerminal;
};

class Progress {
 public:
  /// `sink` may be null (nothing shown); it must outlive the Progress.
  Progress(ProgressSink* sink, uint64_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(uint64_t n = 1) { mDone.fetch_add(n, std::memory_order_relaxed); }
  /// The amount of work once known (culling decides how many leaves are left).
  void setTotal(uint64_t total) {
    mTotal.store(total, std::memory_order_relaxed);
    mTotalKnown.store(true, std::memory_order_relaxed);
  }
  /// Stops the reporter; sends the final event if the sink showed any (or always wants it).
  void finish();

 private:
  void run();
  ProgressEvent snapshot(bool final) const;

  ProgressSink* mSink;
  std::atomic<uint64_t> mTotal;
  std::atomic<uint64_t> mDone{0};
  std::atomic<bool> mTotalKnown{false};
  std::chrono::steady_clock::time_point mStart;
  bool mStop = false;
  bool mShown = false;
  std::mutex mMutex;
  std::condition_variable mWake;
  std::thread mThread;
};

}  // namespace vdbake
