// A float or vec3 leaf's buffer bytes, written the way LeafNode::writeBuffers writes them,
// without its per-voxel work. Profile (perf, fbm8 256³ --half, no Blosc, AMD EPYC): OpenVDB's own
// path spent 60% of the write in the mask iterator that gathers active values one findNextOn at
// a time, the scalar half conversion and the vector that holds it. Here a fully active leaf is
// written from its buffer as it is, a partial one gathers its active values by mask word, and
// the halves come from noise::floatToHalf, which gives Imath's bits. The bytes are the same: a
// test compares them with LeafNode::writeBuffers for every compression the writer uses.
#pragma once

#include <ostream>

#include <openvdb/openvdb.h>

namespace vdbake {

/// Writes `leaf`'s buffers to `os` (with its OpenVDB compression state) as
/// leaf.writeBuffers(os, toHalf) would, and returns true; or writes nothing and returns false
/// for the cases left to OpenVDB: values out of core, zip compression, no active voxel, and
/// inactive values other than the grid's background under active-mask compression.
bool writeLeafBuffersFast(std::ostream& os, const openvdb::FloatTree::LeafNodeType& leaf, bool toHalf);
/// The same for a vec3 leaf (colors, velocities): halves per component, as Vec3<half>.
bool writeLeafBuffersFast(std::ostream& os, const openvdb::Vec3STree::LeafNodeType& leaf, bool toHalf);

}  // namespace vdbake
