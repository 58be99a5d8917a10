#include "io/temp_registry.h"

#include <limits.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace vdbake {
namespace {

// A bake stages its .vdb and two files per preview at once; 64 leaves room for many previews.
constexpr int kSlots = 64;

enum SlotState : int { kFree = 0, kFilling = 1, kReady = 2 };

// Every member initialised, so gSlots is constant-initialised (zeroed memory at load) rather
// than built by a static constructor that touched its 64 pages at every start (0.7 ms, perf).
struct Slot {
  std::atomic<int> state{kFree};
  char path[PATH_MAX] = {};
};
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler reads slot states");

Slot gSlots[kSlots];

void writeText(const char* s) {
  ssize_t ignored = ::write(STDERR_FILENO, s, std::strlen(s));  // strlen is async-signal-safe
  (void)ignored;
}

extern "C" void removeTemporariesAndExit(int sig) {
  removeRegisteredTemporaries();
  writeText(sig == SIGINT   ? "error: interrupted (SIGINT); temporary files removed\n"
            : sig == SIGHUP ? "error: hung up (SIGHUP); temporary files removed\n"
                            : "error: terminated (SIGTERM); temporary files removed\n");
  ::_exit(128 + sig);
}

}  // namespace

int registerTemporary(const std::string& path) noexcept {
  if (path.size() >= PATH_MAX) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (!gSlots[i].state.compare_exchange_strong(expected, kFilling, std::memory_order_acq_rel)) continue;
    std::memcpy(gSlots[i].path, path.c_str(), path.size() + 1);
    gSlots[i].state.store(kReady, std::memory_order_release);
    return i;
  }
  return -1;
}

void removeRegisteredTemporaries() noexcept {
  for (Slot& s : gSlots)
    if (s.state.load(std::memory_order_acquire) == kReady) ::unlink(s.path);
}

void forgetTemporary(int slot) noexcept {
  if (slot >= 0 && slot < kSlots) gSlots[slot].state.store(kFree, std::memory_order_release);
}

void removeTemporariesOnSignals() {
  struct sigaction sa {};
  sa.sa_handler = removeTemporariesAndExit;
  sigemptyset(&sa.sa_mask);
  // SIGHUP too: a closed terminal or a dropped ssh session ends a bake the same way. All three
  // are blocked while the handler runs, so a second signal cannot cut the cleanup short.
  const int signals[] = {SIGINT, SIGTERM, SIGHUP};
  for (int sig : signals) sigaddset(&sa.sa_mask, sig);
  for (int sig : signals) sigaction(sig, &sa, nullptr);
}

}  // namespace vdbake
