// Which compression a .vdb's grids are written with. The active mask always (it drops inactive
// voxels that equal the background, at no cost). Blosc (LZ4 behind a byte shuffle) is what
// OpenVDB writes by default, but on detailed noise it saves little and is most of the write:
// measured on fbm8 256³ --half (AMD EPYC, 2 threads), Blosc saved 5% of the file and took the
// write from 0.08 s to 0.20 s, because OpenVDB compresses every leaf twice (once to size the
// delayed-load metadata, once to write it). Smoother textures save 15-25% (bundled gallery,
// 192³). Below a 10% saving the compression costs more time than the saved bytes would take to
// write even to a 100 MB/s network share, so `auto` (the default) keeps Blosc only from there.
#pragma once

#include <cstdint>
#include <string>

#include <openvdb/openvdb.h>

#include "io/compression_kind.h"

namespace vdbake {

/// Under `auto`, Blosc is kept when a sample of the leaves shrinks to at most this share.
constexpr double kBloscMaxShare = 0.9;

/// The OpenVDB archive flags (io::COMPRESS_*) to write `grids` with. Under `auto`, compresses up
/// to 64 leaves spread over each float and vec3 grid the way the writer would (their active
/// values, as halves where the grid is saved as half) and keeps Blosc when the sample shrinks
/// to at most kBloscMaxShare, or when the grids hold no leaf (their tile tables compress well).
/// The sample depends only on the grids, so the same grids always get the same flags.
uint32_t archiveCompression(const openvdb::GridPtrVec& grids, VdbCompression c);

}  // namespace vdbake
