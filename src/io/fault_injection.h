// A test hook of the write layer: VDBAKE_FAULT makes one step of writing a file fail, so tests
// can prove that every failure leaves the earlier file intact and no temporary behind. It works
// under AddressSanitizer (an LD_PRELOAD interposer would not).
//
//   VDBAKE_FAULT=write:N   the N-th write(2) of the process fails with ENOSPC
//   VDBAKE_FAULT=flush[:N] the N-th final drain of a file's buffer fails with ENOSPC
//   VDBAKE_FAULT=fsync[:N] | close[:N] | rename[:N] | dirsync[:N]   the N-th such call fails with EIO
//
// N counts from 1 (default 1) over the whole process. Unset: no fault, one relaxed load per call.
#pragma once

namespace vdbake {

enum class FaultPoint { kWrite, kFlush, kFsync, kClose, kRename, kDirSync };

/// The errno to fail this call with, or 0 to go ahead. Never throws (it runs inside libpng's
/// and OpenEXR's callbacks); a malformed VDBAKE_FAULT injects nothing here.
int injectedFault(FaultPoint point) noexcept;

/// Throws std::runtime_error when VDBAKE_FAULT is set but malformed (the write layer calls it
/// before it creates a file, so a mistyped hook fails the test loudly instead of passing).
void checkFaultInjectionSpec();

}  // namespace vdbake
