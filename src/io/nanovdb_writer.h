// .nvdb files: every grid of a bake (or of a .vdb) as NanoVDB, for GPU renderers and real-time
// engines. The values and active voxels are the .vdb's: a grid the .vdb stores as half is
// rounded to half first, exactly as OpenVDB's writer rounds it. Float grids may be quantized by
// NanoVDB's codecs (fp16, fp8, fp4: a fixed number of bits per voxel between the leaf's minimum
// and maximum; fpN: the fewest bits per leaf that keep every voxel within a tolerance); every
// other grid (vectors, colors) is stored at full precision. NanoVDB's headers are heavy: they
// are compiled in nanovdb_writer.cpp alone.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>

#include "io/nanovdb_codec.h"

namespace vdbake {

class AtomicFile;

/// A grid NanoVDB cannot hold (a string or point grid, a vec3i ...): bad input, caught before
/// anything is written.
struct NanoVdbInputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// fpN: the RMSE the quantization may add to one float grid, measured over `domainVoxels`
/// voxels (the bake's whole domain, inactive voxels counting as exact zeros: the convention of
/// --target-error and `vdbake tradeoff`).
struct NanoErrorBudget {
  std::string grid;
  double addedRmse = 0;
};

struct NanoWriteOptions {
  NanoCodec codec = NanoCodec::kFloat;
  /// fpN only: one budget per float grid; a float grid without one is stored as float (fpN
  /// never adds an error nobody allowed).
  std::vector<NanoErrorBudget> budgets;
  /// The voxel count RMSEs are taken over (the domain's); 0: each grid's active voxel count.
  uint64_t domainVoxels = 0;
};

struct NanoGridReport {
  std::string grid;
  std::string stored;       ///< "float", "fp16", "fp8", "fp4", "fpN", "vec3f", ...
  double tolerance = 0;     ///< fpN: the per-voxel tolerance chosen; 0 otherwise
  double maxError = 0;      ///< largest |nvdb - vdb| over the active voxels
  double rmse = 0;          ///< sqrt(sum of squared errors / the RMSE's voxel count)
  uint64_t activeVoxels = 0;
  uint64_t bytes = 0;       ///< the grid's bytes in the file
};

struct NanoWriteReport {
  std::vector<NanoGridReport> grids;  ///< in file order
  uint64_t bytes = 0;                 ///< the file's size
  double seconds = 0;                 ///< conversion, measurement and write
};

/// Throws NanoVdbInputError naming the first grid whose type NanoVDB cannot hold; `source`
/// names the file in the message.
void checkNanoVdbGrids(const openvdb::GridPtrVec& grids, const std::string& source);

/// Converts every grid and writes them, uncompressed (readers map .nvdb files straight into
/// memory or onto the GPU), into `out` (opened here; the caller commits, or adds it to an
/// OutputSet). Throws NanoVdbInputError as checkNanoVdbGrids, std::runtime_error naming the
/// target on a failed write.
NanoWriteReport writeNanoVdb(AtomicFile& out, const openvdb::GridPtrVec& grids, const NanoWriteOptions& options);

}  // namespace vdbake
