#include "io/probe_cache.h"

#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "bake/cost_model.h"
#include "bake/pilot_census.h"
#include "io/atomic_file.h"
#include "recipe/hash.h"

namespace vdbake {
namespace {

constexpr const char* kMagic = "vdbake-probe 1";

std::string hex(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%a", v);
  return b;
}

bool readDouble(std::istream& in, double* v) {
  std::string s;
  if (!(in >> s)) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end && *end == '\0';
}

void writeFigures(std::ostream& out, const char* tag, const std::string& name, const std::vector<GridFigure>& grids) {
  for (const auto& g : grids) out << tag << ' ' << name << ' ' << g.grid << ' ' << hex(g.rmse) << ' ' << hex(g.bound) << ' ' << hex(g.flips) << '\n';
}

}  // namespace

std::string probeCacheKey(const Recipe& recipe, const std::vector<int64_t>& probedFrames, const std::string& targets) {
  std::string s = recipe.hash + " targets " + targets + " frames";
  for (int64_t f : probedFrames) s += " " + std::to_string(f);
  // Everything that shapes the figures besides the recipe: a sidecar of another probe method is
  // probed again, not read (the program version alone does not move when only the probe changes).
  s += " bound " + hex(kBoundConfidence) + " share " + hex(kProbeShare) + " floor " + hex(kProbeFloorSeconds) + " rate " +
       hex(kModelUnitsPerSecond) + " census " + hex(kCensusShare) + " measured";
  for (int k : kMeasuredSamples) s += " " + std::to_string(k);
  s += " " + std::string(VDBAKE_VERSION_STRING);
  return toHex(fnv1a64(s));
}

std::string probeCachePath(const Recipe& recipe, const std::string& dir) {
  return (std::filesystem::path(dir) / (recipe.name + ".probe")).string();
}

std::vector<int64_t> probedFramesOf(const std::string& path) {
  std::ifstream in(path);
  std::string line, tag;
  if (!std::getline(in, line) || line != kMagic || !std::getline(in, line) || !(in >> tag) || tag != "plan") return {};
  int edge = 0;
  size_t frames = 0, boxes = 0;
  uint64_t voxels = 0;
  int shrunk = 0;
  if (!(in >> edge >> frames >> boxes >> voxels >> shrunk) || frames > 3) return {};
  std::vector<int64_t> out;
  for (size_t i = 0; i < frames; ++i) {
    int64_t frame = 0;
    uint64_t blocks = 0;
    if (!(in >> frame >> blocks)) return {};
    out.push_back(frame);
  }
  return out;
}

bool readProbeCache(const std::string& path, const std::string& key, const Recipe& recipe, ProbeFigures* figures) {
  std::ifstream in(path);
  if (!in) return false;
  std::string line;
  if (!std::getline(in, line) || line != kMagic) return false;
  if (!std::getline(in, line) || line != "key " + key) return false;
  ProbeFigures f;
  std::string tag;
  while (in >> tag) {
    if (tag == "plan") {
      size_t frames = 0, boxes = 0;
      int shrunk = 0;
      if (!(in >> f.plan.edge >> frames >> boxes >> f.plan.voxels >> shrunk)) return false;
      f.plan.shrunk = shrunk != 0;
      for (size_t i = 0; i < frames; ++i) {
        int64_t frame = 0;
        uint64_t blocks = 0;
        if (!(in >> frame >> blocks)) return false;
        f.plan.frames.push_back(frame);
        f.plan.nonEmptyBlocks.push_back(blocks);
      }
      for (size_t i = 0; i < boxes; ++i) {
        ProbeBox b;
        if (!(in >> b.frame >> b.range.lo[0] >> b.range.lo[1] >> b.range.lo[2] >> b.range.hi[0] >> b.range.hi[1] >>
              b.range.hi[2]) ||
            !readDouble(in, &b.weight))
          return false;
        f.plan.boxes.push_back(b);
      }
    } else if (tag == "cost") {
      if (!readDouble(in, &f.modelledCost) || !readDouble(in, &f.capCost) || !readDouble(in, &f.seconds)) return false;
    } else if (tag == "census") {
      if (!(in >> f.censusSampled >> f.censusPopulation)) return false;
    } else if (tag == "cand") {  // before its figures: the candidate's cost and how its figures were made
      CandidateFigures c;
      if (!(in >> c.name) || !readDouble(in, &c.voxelCost) || !(in >> c.source)) return false;
      std::replace(c.source.begin(), c.source.end(), '_', ' ');
      f.candidates.push_back(c);
    } else if (tag == "gap" || tag == "est") {
      std::string name;
      GridFigure g;
      if (!(in >> name >> g.grid) || !readDouble(in, &g.rmse) || !readDouble(in, &g.bound) || !readDouble(in, &g.flips)) return false;
      std::vector<GridFigure>* into = &f.referenceGap;
      if (tag == "est") {
        if (f.candidates.empty() || f.candidates.back().name != name) return false;
        into = &f.candidates.back().grids;
      }
      into->push_back(g);
    } else {
      return false;
    }
  }
  // The figures must fit this recipe: one per grid, every candidate, in order.
  const std::vector<TargetCandidate> candidates = targetCandidates(recipe);
  if (f.referenceGap.size() != recipe.grids.size() || f.candidates.size() != candidates.size()) return false;
  for (size_t c = 0; c < candidates.size(); ++c)
    if (f.candidates[c].name != candidates[c].name || f.candidates[c].grids.size() != recipe.grids.size()) return false;
  for (size_t g = 0; g < recipe.grids.size(); ++g)
    if (f.referenceGap[g].grid != recipe.grids[g].name) return false;
  *figures = f;
  return true;
}

void writeProbeCache(const std::string& path, const std::string& key, const ProbeFigures& f) {
  try {
    makeDirectories(std::filesystem::path(path).parent_path().string());
    AtomicFile file(path);
    {
      std::ofstream out(file.tempPath());
      out << kMagic << "\nkey " << key << '\n';
      out << "plan " << f.plan.edge << ' ' << f.plan.frames.size() << ' ' << f.plan.boxes.size() << ' ' << f.plan.voxels << ' '
          << (f.plan.shrunk ? 1 : 0) << '\n';
      for (size_t i = 0; i < f.plan.frames.size(); ++i) out << f.plan.frames[i] << ' ' << f.plan.nonEmptyBlocks[i] << '\n';
      for (const auto& b : f.plan.boxes)
        out << b.frame << ' ' << b.range.lo[0] << ' ' << b.range.lo[1] << ' ' << b.range.lo[2] << ' ' << b.range.hi[0] << ' '
            << b.range.hi[1] << ' ' << b.range.hi[2] << ' ' << hex(b.weight) << '\n';
      out << "cost " << hex(f.modelledCost) << ' ' << hex(f.capCost) << ' ' << hex(f.seconds) << '\n';
      out << "census " << f.censusSampled << ' ' << f.censusPopulation << '\n';
      writeFigures(out, "gap", "reference", f.referenceGap);
      for (const auto& c : f.candidates) {
        std::string source = c.source;
        std::replace(source.begin(), source.end(), ' ', '_');
        out << "cand " << c.name << ' ' << hex(c.voxelCost) << ' ' << source << '\n';
        writeFigures(out, "est", c.name, c.grids);
      }
      out.flush();
      if (!out) throw std::runtime_error("cannot write " + file.tempPath());
    }
    file.commit();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "warning: probe results not cached (%s); the next bake probes again\n", e.what());
  }
}

}  // namespace vdbake
