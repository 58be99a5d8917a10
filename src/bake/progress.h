// A progress line on stderr for long bakes: silent for the first second, then a line that
// refreshes in place (a terminal) or every few seconds (a log).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace vdbake {

class Progress {
 public:
  Progress(std::string label, uint64_t total);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void advance(uint64_t n = 1) { mDone.fetch_add(n, std::memory_order_relaxed); }
  /// The amount of work once known (culling decides how many leaves are left).
  void setTotal(uint64_t total) { mTotal.store(total, std::memory_order_relaxed); }
  /// Stops the reporter; clears the line if one was shown.
  void finish();

 private:
  void run();
  void print(bool final);

  std::string mLabel;
  std::atomic<uint64_t> mTotal;
  std::atomic<uint64_t> mDone{0};
  std::chrono::steady_clock::time_point mStart;
  bool mStop = false;
  bool mShown = false;
  bool mTerminal;
  std::mutex mMutex;
  std::condition_variable mWake;
  std::thread mThread;
};

}  // namespace vdbake
