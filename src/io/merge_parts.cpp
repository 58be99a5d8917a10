#include "io/merge_parts.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <openvdb/tools/Prune.h>

#include "io/bake_output.h"
#include "io/image_writers.h"
#include "io/nanovdb_budget.h"
#include "io/output_set.h"
#include "io/part_meta.h"
#include "io/slice.h"
#include "io/vdb_file.h"
#include "recipe/recipe.h"

namespace vdbake {
namespace {

namespace fs = std::filesystem;

/// NAME.partIIofNN[_FFFF].vdb: name, index, count, frame (empty when none).
const std::regex& partNamePattern() {
  static const std::regex re(R"(^(.+)\.part([0-9]+)of([0-9]+)(?:_(-?[0-9]+))?\.vdb$)");
  return re;
}

std::string text(const openvdb::MetaMap& m, const char* key) {
  const auto v = m[key];
  return v ? v->str() : std::string();
}

/// A metadata value on one line of a message (overrides are one per line).
std::string shown(std::string v) {
  while (!v.empty() && v.back() == '\n') v.pop_back();
  std::replace(v.begin(), v.end(), '\n', ' ');
  return v.empty() ? "none" : v;
}

/// What every part of one bake must agree on, as (metadata key, what it means).
const std::vector<std::pair<const char*, const char*>>& agreedKeys() {
  static const std::vector<std::pair<const char*, const char*>> keys = {
      // Overrides before the hash they change, so the message names the cause.
      {meta::kVersion, "program version"},     {meta::kOverrides, "overrides (--set)"},
      {meta::kRecipeHash, "recipe hash"},      {meta::kQuality, "quality"},
      {meta::kHalf, "half flag"},              {meta::kSeed, "seed"},
      {meta::kWholeBakeKey, "bake settings"},  {meta::kPartCount, "part count"},
      {meta::kFrame, "frame"},                 {meta::kDomainMin, "domain"},
      {meta::kDomainMax, "domain"},            {meta::kVoxelSize, "voxel size"},
      {meta::kPartition, "partition"}};
  return keys;
}

struct PartFile {
  std::string path;
  openvdb::MetaMap::Ptr meta;
  int64_t index = 0;
};

/// Reads and checks every part's metadata before any grid is read, so a bad set is refused at once.
std::vector<PartFile> checkedParts(const std::vector<std::string>& paths) {
  if (paths.empty()) throw MergeInputError("no parts to merge");
  std::vector<PartFile> parts;
  for (const std::string& p : paths) {
    if (!fs::is_regular_file(p)) throw MergeInputError(p + ": no such file");
    PartFile f{p, readVdbMetadata(p), 0};
    if (!f.meta) throw MergeInputError(p + ": not a readable .vdb file (truncated or foreign)");
    if (!(*f.meta)[meta::kPartIndex] || !(*f.meta)[meta::kPartCount] || !(*f.meta)[meta::kWholeBakeKey])
      throw MergeInputError(p + ": not a vdbake farm part (no " + meta::kPartIndex + " metadata)");
    f.index = f.meta->metaValue<int64_t>(meta::kPartIndex);
    parts.push_back(std::move(f));
  }
  const PartFile& first = parts.front();
  for (const PartFile& f : parts)
    for (const auto& [key, what] : agreedKeys())
      if (text(*f.meta, key) != text(*first.meta, key))
        throw MergeInputError(f.path + ": its " + what + " (" + shown(text(*f.meta, key)) + ") differs from " + first.path +
                              "'s (" + shown(text(*first.meta, key)) + "): not parts of the same bake");
  const int64_t count = first.meta->metaValue<int64_t>(meta::kPartCount);
  std::map<int64_t, std::string> byIndex;
  for (const PartFile& f : parts) {
    if (f.index < 1 || f.index > count)
      throw MergeInputError(f.path + ": part " + std::to_string(f.index) + " of " + std::to_string(count) + " is out of range");
    const auto [it, fresh] = byIndex.emplace(f.index, f.path);
    if (!fresh) throw MergeInputError("part " + std::to_string(f.index) + " is given twice: " + it->second + " and " + f.path);
  }
  for (int64_t i = 1; i <= count; ++i)
    if (!byIndex.count(i))
      throw MergeInputError("part " + std::to_string(i) + " of " + std::to_string(count) + " is missing (have " +
                            std::to_string(byIndex.size()) + " parts)");
  std::sort(parts.begin(), parts.end(), [](const PartFile& a, const PartFile& b) { return a.index < b.index; });
  return parts;
}

/// Moves `from`'s nodes into `into`: parts are disjoint and leaf-aligned, so whole leaves and
/// tiles move and internal nodes both parts touch are merged child by child.
template <typename GridT>
bool mergeTyped(openvdb::GridBase& into, openvdb::GridBase& from) {
  auto* a = dynamic_cast<GridT*>(&into);
  auto* b = dynamic_cast<GridT*>(&from);
  if (!a || !b) return false;
  a->tree().merge(b->tree(), openvdb::MERGE_ACTIVE_STATES);
  return true;
}

template <typename GridT>
bool pruneTyped(openvdb::GridBase& grid) {
  auto* g = dynamic_cast<GridT*>(&grid);
  if (!g) return false;
  openvdb::tools::prune(g->tree());
  return true;
}

void checkSameGrids(const PartFile& part, const openvdb::GridPtrVec& grids, const openvdb::GridPtrVec& reference) {
  bool same = grids.size() == reference.size();
  for (size_t i = 0; same && i < grids.size(); ++i)
    same = grids[i]->getName() == reference[i]->getName() && grids[i]->type() == reference[i]->type() &&
           grids[i]->transform() == reference[i]->transform() && grids[i]->getGridClass() == reference[i]->getGridClass();
  if (!same) throw MergeInputError(part.path + ": its grids differ from the first part's (names, types or transforms)");
}

std::string withoutPartSuffix(const std::string& path) {
  const fs::path p(path);
  std::smatch m;
  const std::string file = p.filename().string();
  if (!std::regex_match(file, m, partNamePattern()))
    throw MergeInputError(path + ": the merged file's name cannot be derived from it; pass -o OUT.vdb");
  return (p.parent_path() / (m[1].str() + (m[4].matched ? "_" + m[4].str() : std::string()) + ".vdb")).string();
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> lines;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

/// The recipe's preview slices of the merged grids, named after the output as `bake` names them.
std::vector<std::string> writePreviews(const openvdb::MetaMap& m, const openvdb::GridPtrVec& grids, const std::string& out,
                                       OutputSet& set) {
  Recipe recipe;
  try {
    recipe = parseRecipe(text(m, meta::kRecipe), text(m, meta::kRecipePath), splitLines(text(m, meta::kOverrides)));
  } catch (const std::exception& e) {
    throw MergeInputError(std::string("the parts' recipe cannot be read again for the previews (") + e.what() +
                          "); merge with --no-previews");
  }
  const fs::path p(out);
  const std::string stem = (p.parent_path() / p.stem()).string();
  std::vector<std::string> written;
  const openvdb::CoordBBox box = domainIndexBox(recipe.domain);
  for (size_t i = 0; i < recipe.previews.size(); ++i) {
    const SliceImage img = sliceGrids(grids, box, recipe.previews[i].axis, recipe.previews[i].at);
    const std::string base = stem + "_slice" + std::to_string(i) + "_" + "xyz"[recipe.previews[i].axis];
    writeExr(set.add(base + ".exr"), img);
    writePng(set.add(base + ".png"), img.width, img.height, tonemap(img));
    written.push_back(base + ".exr");
    written.push_back(base + ".png");
  }
  return written;
}

}  // namespace

MergeReport mergeParts(const std::vector<std::string>& paths, const MergeOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<PartFile> parts = checkedParts(paths);
  MergeReport report;
  report.parts = static_cast<int>(parts.size());
  report.output = options.output.empty() ? withoutPartSuffix(parts.front().path) : options.output;
  for (const PartFile& p : parts)
    if (fs::exists(report.output) && fs::equivalent(p.path, report.output))
      throw MergeInputError(report.output + ": the output would overwrite one of its parts");
  openvdb::GridPtrVec merged;
  for (const PartFile& part : parts) {
    VdbContents c;
    try {
      c = readVdb(part.path);
    } catch (const std::exception& e) {
      throw MergeInputError(part.path + ": truncated or damaged (" + e.what() + ")");
    }
    uint64_t bytes = 0;
    for (const auto& g : c.grids) {
      // OpenVDB records each grid's active voxel count on write; a short read shows here.
      const auto stored = (*g)[openvdb::GridBase::META_FILE_VOXEL_COUNT];
      if (stored && g->metaValue<openvdb::Int64>(openvdb::GridBase::META_FILE_VOXEL_COUNT) !=
                        static_cast<openvdb::Int64>(g->activeVoxelCount()))
        throw MergeInputError(part.path + ": grid " + g->getName() + " is damaged (active voxels differ from the count stored)");
      bytes += g->memUsage();
    }
    report.largestPartBytes = std::max<uint64_t>(report.largestPartBytes, bytes);
    if (merged.empty()) {
      merged = std::move(c.grids);
      continue;
    }
    checkSameGrids(part, c.grids, merged);
    for (size_t i = 0; i < merged.size(); ++i)
      if (!mergeTyped<openvdb::FloatGrid>(*merged[i], *c.grids[i]) && !mergeTyped<openvdb::Vec3SGrid>(*merged[i], *c.grids[i]))
        throw MergeInputError(part.path + ": grid " + c.grids[i]->getName() + " has a type vdbake does not write");
  }
  // Each part pruned its own nodes; nodes spanning parts (and a root tile over several) are
  // constant only once merged, as in the single bake's prune.
  for (auto& g : merged) {
    if (!pruneTyped<openvdb::FloatGrid>(*g)) pruneTyped<openvdb::Vec3SGrid>(*g);
    report.activeVoxels += g->activeVoxelCount();
    report.outputBytes += g->memUsage();
    g->removeMeta(openvdb::GridBase::META_FILE_BBOX_MIN);
    g->removeMeta(openvdb::GridBase::META_FILE_BBOX_MAX);
    g->removeMeta(openvdb::GridBase::META_FILE_MEM_BYTES);
    g->removeMeta(openvdb::GridBase::META_FILE_VOXEL_COUNT);
    g->removeMeta(openvdb::GridBase::META_FILE_COMPRESSION);
    g->removeMeta(openvdb::GridBase::META_FILE_DELAYED_LOAD);
  }
  const auto mergedAt = std::chrono::steady_clock::now();
  report.seconds = std::chrono::duration<double>(mergedAt - start).count();

  // The single bake's metadata: the parts' (they agree), with the single bake's key as the key
  // and the partition kept; what only a part has goes.
  openvdb::MetaMap fileMeta = *parts.front().meta;
  const std::string wholeKey = text(fileMeta, meta::kWholeBakeKey);
  for (const char* key : {meta::kPartIndex, meta::kPartBoxMin, meta::kPartBoxMax, meta::kWholeBakeKey})
    fileMeta.removeMeta(key);
  fileMeta.removeMeta(meta::kBakeKey);
  fileMeta.insertMeta(meta::kBakeKey, openvdb::StringMetadata(wholeKey));
  // Staged as one set, as `bake` writes: nothing is renamed unless every file was written, and
  // the .vdb (whose key marks the outputs current) is renamed last.
  OutputSet set;
  if (options.previews) report.previews = writePreviews(fileMeta, merged, report.output, set);
  if (options.nanovdb) {
    report.nanovdb = nanoVdbPathOf(report.output);
    writeNanoVdb(set.add(report.nanovdb), merged, nanoWriteOptions(*options.nanovdb, nanoBudgetsOf(fileMeta)));
  }
  VdbWriteOptions write;
  write.compression = options.compression;
  writeVdb(set.add(report.output), merged, fileMeta, write);
  set.commitAll();
  report.writeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - mergedAt).count();
  if (options.removeParts)
    for (const PartFile& p : parts) fs::remove(p.path);
  return report;
}

std::vector<std::string> findFrameParts(const std::string& dir, std::optional<int64_t> frame) {
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) throw MergeInputError("--dir " + dir + ": " + ec.message());
  std::vector<std::string> found;
  std::set<std::string> sets;
  for (const auto& entry : it) {
    std::smatch m;
    const std::string file = entry.path().filename().string();
    if (!std::regex_match(file, m, partNamePattern())) continue;
    if (m[4].matched != frame.has_value()) continue;
    if (frame && std::stoll(m[4].str()) != *frame) continue;
    found.push_back(entry.path().string());
    sets.insert(m[1].str() + " in " + m[3].str() + " parts");
  }
  const std::string which = frame ? "frame " + std::to_string(*frame) : std::string("an unanimated recipe");
  if (found.empty()) throw MergeInputError("--dir " + dir + ": no parts of " + which + " (NAME.partIIofNN[_FFFF].vdb)");
  if (sets.size() > 1) {
    std::string list;
    for (const auto& s : sets) list += (list.empty() ? "" : ", ") + s;
    throw MergeInputError("--dir " + dir + ": parts of several bakes for " + which + " (" + list + "); name the parts");
  }
  std::sort(found.begin(), found.end());
  return found;
}

}  // namespace vdbake
