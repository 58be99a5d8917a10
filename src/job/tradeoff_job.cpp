#include "job/tradeoff_job.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

#include "bake/region.h"
#include "bake/tradeoff.h"
#include "io/atomic_file.h"
#include "io/checked_streambuf.h"
#include "io/output_set.h"
#include "io/plot_svg.h"
#include "job/request_error.h"

namespace vdbake::job {
namespace {

/// The plot of one grid's rows: error against time, each point named by its setting.
void writePlot(AtomicFile& file, const std::string& recipeName, const std::string& grid,
               const std::vector<PlotPoint>& points) {
  PlotText text;
  text.title = recipeName + ": error against cost of each quality setting (grid " + grid + ")";
  text.xTitle = "evaluation time per voxel (ns, log scale)";
  text.yTitle = "RMSE against the reference (" + grid + " units, log scale)";
  writeLogLogSvg(file, points, text);
}

/// --region, or the default: the domain, or a centred box of a domain over 96^3 (said on `out`).
VoxelRange regionOf(const Recipe& recipe, const std::string& arg, std::FILE* out) {
  if (arg.empty()) {
    bool shrunk = false;
    const VoxelRange r = defaultTradeoffRegion(recipe.domain, &shrunk);
    if (shrunk)
      std::fprintf(out,
                   "the domain has %llu voxels (more than 96^3): measuring a centred box of %lld x %lld x %lld voxels "
                   "[%lld..%lld, %lld..%lld, %lld..%lld]; --region chooses another\n",
                   static_cast<unsigned long long>(recipe.domain.voxelCount()), static_cast<long long>(r.extent(0)),
                   static_cast<long long>(r.extent(1)), static_cast<long long>(r.extent(2)),
                   static_cast<long long>(r.lo[0]), static_cast<long long>(r.hi[0]), static_cast<long long>(r.lo[1]),
                   static_cast<long long>(r.hi[1]), static_cast<long long>(r.lo[2]), static_cast<long long>(r.hi[2]));
    return r;
  }
  VoxelRange r;
  std::string why;
  if (!parseRegion(recipe.domain, arg, &r, &why)) throw RequestError("--region " + arg + ": " + why);
  return r;
}

std::string fmtPsnr(double p) {
  if (std::isinf(p)) return "inf";
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", p);
  return b;
}

}  // namespace

void runTradeoff(const TradeoffRequest& args, std::FILE* out) {
  const Recipe recipe = loadRecipe(args.recipe, args.request.list("set"));
  TradeoffOptions options;
  options.region = regionOf(recipe, args.region, out);
  options.referenceSamples = args.referenceSamples;
  options.threads = args.request.integer("threads");
  const std::vector<TradeoffSetting> settings = defaultTradeoffSettings();
  std::fprintf(out, "tradeoff of %s: %zu settings and a supersample-%d double-kernel reference\n", recipe.name.c_str(),
               settings.size(), args.referenceSamples);
  const TradeoffReport report = measureTradeoff(recipe, settings, options);
  if (report.rows.empty()) throw RequestError(recipe.path + " has no float grid to measure");

  // The plotted grid: the primary one (density) if there is one, else the first float grid.
  std::string plotGrid = report.rows.front().grid;
  for (const auto& r : report.rows)
    if (r.grid == primaryGridName()) plotGrid = r.grid;

  std::fprintf(out, "%llu voxels compared per grid (inactive = 0); peak for PSNR = max |reference|\n",
               static_cast<unsigned long long>(report.voxels));
  std::fprintf(out, "%3s %-14s %-12s %9s %8s %11s %11s %8s %9s %9s\n", "#", "setting", "grid", "ns/voxel", "speedup",
               "rmse", "max_abs", "psnr_dB", "gained", "lost");
  std::vector<PlotPoint> points;
  std::vector<int> index(report.rows.size(), 0);
  for (size_t i = 0; i < report.rows.size(); ++i) {
    const TradeoffRow& r = report.rows[i];
    if (r.grid == plotGrid) {
      points.push_back({r.nsPerVoxel, r.rmse, r.setting});
      index[i] = static_cast<int>(points.size());
    }
    const std::string gained = r.thresholded ? std::to_string(r.gained) : "-";
    const std::string lost = r.thresholded ? std::to_string(r.lost) : "-";
    std::fprintf(out, "%3s %-14s %-12s %9.1f %8.2f %11.3e %11.3e %8s %9s %9s\n",
                 index[i] ? std::to_string(index[i]).c_str() : "", r.setting.c_str(), r.grid.c_str(), r.nsPerVoxel,
                 r.speedup, r.rmse, r.maxAbs, fmtPsnr(r.psnr).c_str(), gained.c_str(), lost.c_str());
  }
  // Convergence: the K-2 reference against the K one, beside the smallest preset error.
  for (const auto& r : report.rows)
    if (r.grid == plotGrid && r.setting == "reference-" + std::to_string(args.referenceSamples - 2)) {
      double best = 0;
      bool any = false;
      for (const auto& s : report.rows)
        if (s.grid == plotGrid && (s.setting == "draft" || s.setting == "preview" || s.setting == "final"))
          if (!any || s.rmse < best) best = s.rmse, any = true;
      std::fprintf(out,
                   "convergence (%s): rmse(supersample %d vs %d) = %.3e; smallest preset rmse %.3e (%.1fx larger)\n",
                   plotGrid.c_str(), args.referenceSamples - 2, args.referenceSamples, r.rmse, best,
                   r.rmse > 0 ? best / r.rmse : 0.0);
    }

  for (const auto& g : report.precisionGaps)
    std::fprintf(out, "double against float kernels (%s sampling, %s): rmse %.3e, max |difference| %.3e\n",
                 g.setting.c_str(), g.grid.c_str(), g.rmse, g.maxAbs);

  makeDirectories(args.request.text("out"));
  const std::string stem = args.request.text("out") + "/" + recipe.name + "_tradeoff";
  {
    // The CSV and the plot are replaced together (one checked write layer, one set).
    OutputSet set;
    AtomicFile& file = set.add(stem + ".csv");
    CheckedStreamBuf buf(file.open());
    std::ostream csv(&buf);
    csv << "plot_index,plot_color,setting,grid,seconds,ns_per_voxel,speedup,rmse,max_abs,psnr_db,gained,lost\n";
    char line[512];
    for (size_t i = 0; i < report.rows.size(); ++i) {
      const TradeoffRow& r = report.rows[i];
      std::snprintf(line, sizeof line, "%s,%s,%s,%s,%.6f,%.3f,%.4f,%.6e,%.6e,%s,%s,%s\n",
                    index[i] ? std::to_string(index[i]).c_str() : "",
                    index[i] ? plotColor(static_cast<size_t>(index[i] - 1)).c_str() : "", r.setting.c_str(),
                    r.grid.c_str(), r.seconds, r.nsPerVoxel, r.speedup, r.rmse, r.maxAbs, fmtPsnr(r.psnr).c_str(),
                    r.thresholded ? std::to_string(r.gained).c_str() : "",
                    r.thresholded ? std::to_string(r.lost).c_str() : "");
      csv << line;
    }
    if (!csv) file.fail("write failed");
    writePlot(set.add(stem + ".svg"), recipe.name, plotGrid, points);
    set.commitAll();
  }
  std::fprintf(out,
               "wrote %s.csv and %s.svg (%s: rmse against ns/voxel, log-log; points numbered as in the # column, "
               "the zero-error reference is not drawn)\n",
               stem.c_str(), stem.c_str(), plotGrid.c_str());
}

// The points of an earlier run's CSV (rows with a plot index, in that order).
void replotTradeoff(const TradeoffRequest& args, std::FILE* out) {
  const Recipe recipe = loadRecipe(args.recipe, args.request.list("set"));
  const std::string stem = args.request.text("out") + "/" + recipe.name + "_tradeoff";
  std::ifstream csv(stem + ".csv");
  if (!csv) throw RequestError("--replot: no " + stem + ".csv (run vdbake tradeoff without --replot first)");
  std::string line, grid;
  std::getline(csv, line);  // header
  std::vector<PlotPoint> points;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    size_t start = 0;
    for (size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
      cells.push_back(line.substr(start, comma - start));
    cells.push_back(line.substr(start));
    if (cells.size() < 8)
      throw RequestError(stem + ".csv: a row with " + std::to_string(cells.size()) + " columns, expected 12");
    if (cells[0].empty()) continue;  // not plotted
    grid = cells[3];
    try {
      points.push_back({std::stod(cells[5]), std::stod(cells[7]), cells[2]});
    } catch (const std::exception&) {
      throw RequestError(stem + ".csv: ns_per_voxel or rmse is not a number in: " + line);
    }
  }
  OutputSet set;
  writePlot(set.add(stem + ".svg"), recipe.name, grid, points);
  set.commitAll();
  std::fprintf(out, "wrote %s.svg from %s.csv\n", stem.c_str(), stem.c_str());
}

}  // namespace vdbake::job
