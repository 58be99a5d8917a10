#include "bake/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace vdbake {

Progress::Progress(ProgressSink* sink, uint64_t total)
    : mSink(sink), mTotal(total), mStart(std::chrono::steady_clock::now()) {
  if (mSink) mThread = std::thread([this] { run(); });
}

Progress::~Progress() { finish(); }

void Progress::finish() {
  {
    std::lock_guard<std::mutex> lock(mMutex);
    if (mStop) return;
    mStop = true;
  }
  if (!mSink) return;
  mWake.notify_all();
  mThread.join();
  if (mShown || mSink->reportsFinalAlways()) mSink->report(snapshot(true));
}

void Progress::run() {
  const auto firstReport = mStart + mSink->firstDelay();
  const auto period = mSink->period();
  std::unique_lock<std::mutex> lock(mMutex);
  if (mWake.wait_until(lock, firstReport, [this] { return mStop; })) return;
  while (true) {
    mShown = true;
    mSink->report(snapshot(false));
    if (mWake.wait_for(lock, period, [this] { return mStop; })) return;
  }
}

ProgressEvent Progress::snapshot(bool final) const {
  ProgressEvent e;
  e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - mStart).count();
  e.total = mTotal.load(std::memory_order_relaxed);
  e.done = final ? e.total : std::min(e.total, mDone.load(std::memory_order_relaxed));
  e.final = final;
  e.totalKnown = mTotalKnown.load(std::memory_order_relaxed);
  return e;
}

TextProgressSink::TextProgressSink(std::string label)
    : mLabel(std::move(label)), mTerminal(isatty(STDERR_FILENO) != 0) {}

std::chrono::milliseconds TextProgressSink::period() const {
  return mTerminal ? std::chrono::milliseconds(250) : std::chrono::milliseconds(5000);
}

void TextProgressSink::report(const ProgressEvent& e) {
  const double pct = e.total ? 100.0 * static_cast<double>(e.done) / static_cast<double>(e.total) : 100.0;
  const double eta = e.done ? e.seconds * static_cast<double>(e.total - e.done) / static_cast<double>(e.done) : 0.0;
  std::fprintf(stderr, "%s%s %5.1f%%  %llu/%llu leaves  %.1fs elapsed  ~%.1fs left%s",
               mTerminal ? "\r" : "", mLabel.c_str(), pct, static_cast<unsigned long long>(e.done),
               static_cast<unsigned long long>(e.total), e.seconds, eta,
               mTerminal && !e.final ? "   " : "\n");
  std::fflush(stderr);
}

}  // namespace vdbake
