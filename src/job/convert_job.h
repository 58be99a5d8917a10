// `vdbake convert`: .vdb files already baked -> .nvdb beside each, and/or a .usda layer of them.
// Every input is checked (grid types, fpN budgets, the layer's paths) before anything is written.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace vdbake::job {

struct ConvertRequest {
  std::vector<std::string> inputs;  ///< .vdb files, a directory of one sequence, or a pattern
  bool nanovdb = false;
  std::string codec;    ///< --nanovdb-codec (empty: float)
  bool usd = false;
  std::string usdPath;  ///< --usd-out for the layer; default NAME.usda beside the files
};

/// Converts, then prints what it wrote to `out`. RequestError for bad input.
void runConvert(const ConvertRequest& request, std::FILE* out);

}  // namespace vdbake::job
