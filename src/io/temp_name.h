// Names of temporary files and the sweep of ones a killed process left behind. A temporary sits
// beside its target (the rename never crosses file systems) and is named
//   .TARGETNAME.tmp.HOST.PID.RANDOM
// The leading dot keeps it out of Blender's sequence detection; host and pid say who wrote it,
// so on shared storage (NFS, a farm's output directory) a sweep never removes a temporary that a
// bake on another machine is still writing; the random part keeps two writers of one target apart.
#pragma once

#include <string>

namespace vdbake {

/// A fresh temporary path for `target` (the file name part shortened when the name would
/// exceed NAME_MAX).
std::string temporaryPathFor(const std::string& target);

struct TemporaryOwner {
  std::string host;
  long long pid = 0;
};

/// True when `fileName` (no directory) is a temporary's name; fills `owner`.
bool parseTemporaryName(const std::string& fileName, TemporaryOwner* owner);

/// This machine's name as it appears in temporary names (letters, digits and '-').
std::string temporaryHostName();

/// Removes the temporaries in `dir` whose writer is gone: written on this host by a pid that no
/// longer runs, or (any host) last modified more than a day ago. Returns how many it removed;
/// errors (an unreadable directory, a file another process removed first) are skipped.
int sweepStaleTemporaries(const std::string& dir);

}  // namespace vdbake
