#include "io/nanovdb_budget.h"

#include <cmath>
#include <regex>
#include <stdexcept>

#include "bake/target_error.h"
#include "io/vdb_file.h"

namespace vdbake {
namespace {

std::string text(const openvdb::MetaMap& m, const char* key) {
  return m[key] ? m.metaValue<std::string>(key) : std::string();
}

/// A grid's figure in "density RMSE <= 0.00066 (probe), ..." (vdbake:expected_error: the bound
/// the probe promised, its 95% confidence bound) or "density RMSE 0.0004 <= 0.001 (verify, ...)"
/// (vdbake:measured_error, `bake --verify`'s measurement on boxes disjoint from the probe's);
/// -1 when the text has none.
double errorFigure(const std::string& s, const std::string& grid) {
  static const std::regex entry(R"(([A-Za-z_][A-Za-z0-9_]*) RMSE (?:<= )?([0-9.eE+-]+))");
  for (std::sregex_iterator it(s.begin(), s.end(), entry), end; it != end; ++it)
    if ((*it)[1] == grid) return std::stod((*it)[2]);
  return -1;
}

}  // namespace

NanoBudgets nanoBudgetsOf(const openvdb::MetaMap& m) {
  NanoBudgets b;
  if (m[meta::kDomainMin] && m[meta::kDomainMax] && m[meta::kVoxelSize]) {
    const openvdb::Vec3d lo = m.metaValue<openvdb::Vec3d>(meta::kDomainMin);
    const openvdb::Vec3d hi = m.metaValue<openvdb::Vec3d>(meta::kDomainMax);
    const double vs = m.metaValue<double>(meta::kVoxelSize);
    double n = 1;
    for (int a = 0; a < 3; ++a) n *= std::max(1.0, std::round((hi[a] - lo[a]) / vs));
    if (std::isfinite(n) && n < 1.8e19) b.domainVoxels = static_cast<uint64_t>(n);
  }
  const std::string targets = text(m, "vdbake:target_error");
  if (targets.empty()) return b;
  std::vector<ErrorTarget> parsed;
  try {
    parsed = parseErrorTargets(targets);
  } catch (const std::invalid_argument&) {
    return b;  // not vdbake's text: no budget, so fpN adds no error
  }
  // s: the larger of the recorded figures (a measurement can exceed the probe's bound).
  const char* const keys[] = {"vdbake:expected_error", "vdbake:measured_error"};
  for (const ErrorTarget& t : parsed) {
    NanoBudgetSource g;
    g.grid = t.grid;
    g.target = t.rmse;
    double s = -1;
    for (const char* key : keys) {
      const double figure = errorFigure(text(m, key), t.grid);
      if (figure > s) {
        s = figure;
        g.samplingKey = key;
      }
    }
    if (s < 0) continue;  // no error recorded for this grid: it cannot be given a share
    g.sampling = s;
    g.added = s < t.rmse ? std::sqrt(t.rmse * t.rmse - s * s) : 0.0;
    b.grids.push_back(g);
  }
  return b;
}

NanoWriteOptions nanoWriteOptions(NanoCodec codec, const NanoBudgets& budgets) {
  NanoWriteOptions o;
  o.codec = codec;
  o.domainVoxels = budgets.domainVoxels;
  for (const auto& g : budgets.grids) o.budgets.push_back({g.grid, g.added});
  return o;
}

}  // namespace vdbake
