// The .vdb's leaf buffers, compressed on every thread and written in leaf order.
//
// OpenVDB writes a grid as header, metadata, transform, topology and then the buffers section:
// Grid::writeBuffers → Tree → RootNode (table order) → InternalNodes (child-mask order) →
// LeafNode::writeBuffers for each leaf, one after another, each Blosc-compressing its values.
// That last step is most of a bake's write time and it is serial. Grid::writeBuffers is virtual,
// so a shallow copy of the grid (sharing tree, metadata and transform) whose writeBuffers runs
// the same LeafNode::writeBuffers calls on many threads — each into a private string stream that
// carries the real stream's OpenVDB state (compression flags, grid background, stream metadata:
// everything io::writeCompressedValues reads) — and appends the strings in leaf order, writes
// the same bytes. Archive::write keeps doing everything else (descriptors, offsets, instancing).
#pragma once

#include <openvdb/openvdb.h>

namespace vdbake {

/// The grids to hand to io::Archive::write in place of `grids`: the float, double, vec3 and
/// int grids become shallow copies that write their leaves in parallel; other types (and grids
/// whose buffers OpenVDB writes in several passes) stay as they are. The copies share the trees,
/// so Archive still detects instanced (shared) trees.
openvdb::GridPtrVec withParallelLeafWrites(const openvdb::GridPtrVec& grids);

}  // namespace vdbake
