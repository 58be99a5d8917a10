// How much error fpN may add to a bake: what --target-error E allowed minus what the sampling
// already spent. The bake's error s (the larger of the probe's promised bound,
// vdbake:expected_error, and --verify's measurement, vdbake:measured_error, when the file has
// it) and the quantization's q are independent, so they combine as
// sqrt(s^2 + q^2) <= E: q may be up to sqrt(E^2 - s^2). Read from a bake's .vdb metadata, so
// `bake --nanovdb-codec fpN` and `convert` of the same file agree.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>

#include "io/nanovdb_writer.h"

namespace vdbake {

/// One grid's budget and where its figures came from, for the report.
struct NanoBudgetSource {
  std::string grid;
  double target = 0;    ///< E, vdbake:target_error
  double sampling = 0;  ///< s
  std::string samplingKey;  ///< the metadata key s was read from
  double added = 0;     ///< sqrt(E^2 - s^2), 0 when s >= E
};

struct NanoBudgets {
  std::vector<NanoBudgetSource> grids;  ///< the grids vdbake:target_error names
  uint64_t domainVoxels = 0;            ///< from vdbake:domain_min/max and voxel_size; 0 when absent
};

/// The budgets a bake's file metadata gives; no grids when it has no vdbake:target_error.
NanoBudgets nanoBudgetsOf(const openvdb::MetaMap& fileMeta);

/// The writer's options for `codec` from `budgets`.
NanoWriteOptions nanoWriteOptions(NanoCodec codec, const NanoBudgets& budgets);

}  // namespace vdbake
