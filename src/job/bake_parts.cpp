#include "job/bake_parts.h"

#include <cstdio>

#include "bake/memory_estimate.h"
#include "job/request_error.h"
#include "io/bake_output.h"
#include "io/part_meta.h"

namespace vdbake::job {

std::optional<Partition> partitionFor(const Recipe& recipe, int count, bool hasRegion) {
  if (count == 0) return std::nullopt;
  if (hasRegion) throw RequestError("--parts cannot be combined with --region (a part is already a box of the domain)");
  std::string why;
  std::optional<Partition> p = partitionDomain(recipe.domain, count, &why);
  if (!p) throw RequestError("--parts " + std::to_string(count) + ": " + why);
  return p;
}

PartChoice choosePart(const Partition& partition, int index) {
  if (index < 1 || index > partition.count)
    throw RequestError("--part " + std::to_string(index) + ": parts are numbered 1 to " + std::to_string(partition.count));
  PartChoice c;
  c.partition = partition;
  c.index = index;
  c.range = partition.parts[static_cast<size_t>(index - 1)];
  c.suffix = partSuffix(index, partition.count);
  return c;
}

openvdb::MetaMap partMetadata(const PartChoice& part, const std::string& wholeKey) {
  openvdb::MetaMap m;
  const VoxelRange& r = part.range;
  m.insertMeta(meta::kPartCount, openvdb::Int64Metadata(part.partition.count));
  m.insertMeta(meta::kPartIndex, openvdb::Int64Metadata(part.index));
  m.insertMeta(meta::kPartBoxMin, openvdb::Vec3IMetadata(openvdb::Vec3i(static_cast<int>(r.lo[0]), static_cast<int>(r.lo[1]),
                                                                        static_cast<int>(r.lo[2]))));
  m.insertMeta(meta::kPartBoxMax, openvdb::Vec3IMetadata(openvdb::Vec3i(static_cast<int>(r.hi[0]), static_cast<int>(r.hi[1]),
                                                                        static_cast<int>(r.hi[2]))));
  m.insertMeta(meta::kWholeBakeKey, openvdb::StringMetadata(wholeKey));
  m.insertMeta(meta::kPartition, openvdb::StringMetadata(describePartition(part.partition)));
  return m;
}

std::string describePartition(const Partition& p) {
  return std::to_string(p.count) + " parts, " + std::to_string(p.splits[0]) + " x " + std::to_string(p.splits[1]) + " x " +
         std::to_string(p.splits[2]) + ", aligned to " + std::to_string(p.alignment) + " voxels";
}

VoxelRange largestPart(const Recipe& recipe, const Partition& partition) {
  size_t largest = 0;
  uint64_t largestBytes = 0;
  for (size_t i = 0; i < partition.parts.size(); ++i)
    if (const uint64_t bytes = estimateBakeBytes(recipe, partition.parts[i]); bytes > largestBytes) {
      largestBytes = bytes;
      largest = i;
    }
  return partition.parts[largest];
}

void printPartsDryRun(const Recipe& recipe, const Partition& partition, const BakeTime& when, bool cull) {
  std::printf("dry run of %s in %s\n", recipe.name.c_str(), describePartition(partition).c_str());
  size_t largest = 0;
  uint64_t largestBytes = 0;
  for (size_t i = 0; i < partition.parts.size(); ++i) {
    const VoxelRange& r = partition.parts[i];
    const uint64_t bytes = estimateBakeBytes(recipe, r);
    // Counted, never listed: a dry run must work on parts of domains far larger than memory.
    const LeafCount count = countLeaves(recipe, when, cull, r);
    std::printf("  part %zu: voxels [%lld..%lld] x [%lld..%lld] x [%lld..%lld] (%llu), memory <= %s; the bounds leave %s %.17g of %.17g leaves\n",
                i + 1, static_cast<long long>(r.lo[0]), static_cast<long long>(r.hi[0]), static_cast<long long>(r.lo[1]),
                static_cast<long long>(r.hi[1]), static_cast<long long>(r.lo[2]), static_cast<long long>(r.hi[2]),
                static_cast<unsigned long long>(rangeVoxels(r)), formatBytes(static_cast<double>(bytes)).c_str(),
                count.exact ? "exactly" : "at most", count.leavesKept, count.leavesTotal);
    if (bytes > largestBytes) {
      largestBytes = bytes;
      largest = i;
    }
  }
  std::printf("  largest: part %zu, memory <= %s (the single bake: %s)\n", largest + 1,
              formatBytes(static_cast<double>(largestBytes)).c_str(),
              formatBytes(static_cast<double>(estimateBakeBytes(recipe))).c_str());
}

}  // namespace vdbake::job
