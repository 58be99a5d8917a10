// Checks a .vdb file's framing before OpenVDB reads it: OpenVDB trusts the lengths and offsets
// it reads, so a truncated or damaged file makes it seek past the end, read garbage counts and
// ask for absurd allocations (and leak on the way out). Everything OpenVDB would size from the
// header, the file metadata and the grid descriptors is checked against the file's real size.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

namespace vdbake {

/// A file that is not a well-formed .vdb (a broken file: exit 1).
struct VdbFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Throws VdbFileError ("PATH: damaged .vdb file: REASON") unless `path` has a VDB header of a
/// supported version, file metadata whose every length lies inside the file, at least one grid
/// descriptor, and descriptors whose grids (their metadata, transform type and data) lie inside
/// the file in order. The grids' voxel data is left to OpenVDB.
void checkVdbFile(const std::string& path);

}  // namespace vdbake
