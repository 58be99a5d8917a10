// Temporary files to remove when SIGINT or SIGTERM ends the process mid-write. The signal
// handler may only call async-signal-safe functions, so the paths live in a fixed table of
// fixed buffers (no allocation, no locks) and the handler does nothing but unlink(2) and _exit(2).
#pragma once

#include <string>

namespace vdbake {

/// Remembers `path` for removal on a signal; returns a slot for forgetTemporary, or -1 when the
/// table is full or the path too long (then only the stale-file sweep will remove it).
int registerTemporary(const std::string& path) noexcept;
/// Forgets a slot from registerTemporary (after the file was renamed or removed); -1 is ignored.
void forgetTemporary(int slot) noexcept;

/// Unlinks every registered temporary (async-signal-safe; also the last resort before exit).
void removeRegisteredTemporaries() noexcept;

/// Installs SIGINT and SIGTERM handlers that unlink every registered temporary, say so on
/// stderr, and exit with status 128 + the signal number (the shell's convention).
void removeTemporariesOnSignals();

}  // namespace vdbake
