#include "io/fault_injection.h"

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace vdbake {
namespace {

struct FaultSpec {
  bool enabled = false;
  FaultPoint point = FaultPoint::kWrite;
  long long nth = 1;
  std::string error;  ///< non-empty when VDBAKE_FAULT is malformed
};

FaultSpec parseFaultSpec(const char* env) {
  FaultSpec s;
  if (!env || !*env) return s;
  const std::string text(env);
  const size_t colon = text.find(':');
  const std::string name = text.substr(0, colon);
  static const struct {
    const char* name;
    FaultPoint point;
  } kPoints[] = {{"write", FaultPoint::kWrite}, {"flush", FaultPoint::kFlush},   {"fsync", FaultPoint::kFsync},
                 {"close", FaultPoint::kClose}, {"rename", FaultPoint::kRename}, {"dirsync", FaultPoint::kDirSync}};
  bool known = false;
  for (const auto& p : kPoints)
    if (name == p.name) s.point = p.point, known = true;
  if (colon != std::string::npos) {
    char* end = nullptr;
    s.nth = std::strtoll(text.c_str() + colon + 1, &end, 10);
    if (*end != '\0' || end == text.c_str() + colon + 1 || s.nth < 1) known = false;
  }
  if (!known)
    s.error = "VDBAKE_FAULT=" + text + ": expected write:N, flush, fsync, close, rename or dirsync (each optionally :N, N >= 1)";
  s.enabled = known;
  return s;
}

const FaultSpec& faultSpec() {
  static const FaultSpec spec = parseFaultSpec(std::getenv("VDBAKE_FAULT"));
  return spec;
}

}  // namespace

void checkFaultInjectionSpec() {
  if (!faultSpec().error.empty()) throw std::runtime_error(faultSpec().error);
}

int injectedFault(FaultPoint point) noexcept {
  const FaultSpec& spec = faultSpec();
  if (!spec.enabled || spec.point != point) return 0;
  static std::atomic<long long> calls{0};
  if (calls.fetch_add(1, std::memory_order_relaxed) + 1 != spec.nth) return 0;
  return point == FaultPoint::kWrite || point == FaultPoint::kFlush ? ENOSPC : EIO;
}

}  // namespace vdbake
