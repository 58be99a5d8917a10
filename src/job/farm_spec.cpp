#include "job/farm_spec.h"

#include <filesystem>
#include <sstream>

namespace vdbake::job {

std::vector<std::string> FarmSpec::partOptions() const { return request.arguments({Forward::kParts, Forward::kPartsAndMerge}); }

std::vector<std::string> FarmSpec::mergeOptions() const { return request.arguments({Forward::kPartsAndMerge, Forward::kMerge}); }

std::string FarmSpec::serialise() const {
  std::ostringstream o;
  o << "vdbake=" << vdbake << "\nrecipe=" << recipe << "\nout=" << outDir << "\nparts=" << parts << "\npartition=" << partition
    << "\nmax_parallel=" << maxParallel << "\ncpus_per_task=" << cpusPerTask << "\n";
  // Every option farm takes, and those it passes on (a resolved target's --sampling).
  for (const auto& [key, value] : request.specLines(kFarm, {Forward::kParts, Forward::kPartsAndMerge}))
    o << key << "=" << value << "\n";
  return o.str();
}

FarmSpec FarmSpec::parse(const std::string& text) {
  FarmSpec s;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string k = line.substr(0, eq), v = line.substr(eq + 1);
    try {
      if (k == "vdbake") s.vdbake = v;
      else if (k == "recipe") s.recipe = v;
      else if (k == "out") s.outDir = v;
      else if (k == "parts") s.parts = std::stoi(v);
      else if (k == "partition") s.partition = v;
      else if (k == "max_parallel") s.maxParallel = std::stoi(v);
      else if (k == "cpus_per_task") s.cpusPerTask = std::stoi(v);
      else s.request.readSpecLine(k, v);  // an unknown key (a later version's) is left alone
    } catch (const std::logic_error&) {
      throw RequestError("spec line " + line + ": not a number");
    }
  }
  s.jobDir = (std::filesystem::path(s.outDir) / "farm").string();
  return s;
}

}  // namespace vdbake::job
