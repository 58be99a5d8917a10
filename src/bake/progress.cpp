#include "bake/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace vdbake {

Progress::Progress(std::string label, uint64_t total)
    : mLabel(std::move(label)), mTotal(total), mStart(std::chrono::steady_clock::now()),
      mTerminal(isatty(STDERR_FILENO) != 0) {
  mThread = std::thread([this] { run(); });
}

Progress::~Progress() { finish(); }

void Progress::finish() {
  {
    std::lock_guard<std::mutex> lock(mMutex);
    if (mStop) return;
    mStop = true;
  }
  mWake.notify_all();
  mThread.join();
  if (mShown) print(true);
}

void Progress::run() {
  using namespace std::chrono_literals;
  const auto firstReport = mStart + 1s;
  const auto period = mTerminal ? std::chrono::milliseconds(250) : std::chrono::milliseconds(5000);
  std::unique_lock<std::mutex> lock(mMutex);
  if (mWake.wait_until(lock, firstReport, [this] { return mStop; })) return;
  while (true) {
    print(false);
    if (mWake.wait_for(lock, period, [this] { return mStop; })) return;
  }
}

void Progress::print(bool final) {
  mShown = true;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - mStart).count();
  const uint64_t total = mTotal.load(std::memory_order_relaxed);
  const uint64_t done = final ? total : std::min(total, mDone.load(std::memory_order_relaxed));
  const double pct = total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0;
  const double eta = done ? secs * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  std::fprintf(stderr, "%s%s %5.1f%%  %llu/%llu leaves  %.1fs elapsed  ~%.1fs left%s",
               mTerminal ? "\r" : "", mLabel.c_str(), pct, static_cast<unsigned long long>(done),
               static_cast<unsigned long long>(total), secs, eta,
               mTerminal && !final ? "   " : "\n");
  std::fflush(stderr);
}

}  // namespace vdbake
