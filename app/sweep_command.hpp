#pragma once
// `luxgrid sweep SCENE --set POINTER=V1,V2,... [--set ...] [-o FILE.jsonl] [--jobs N]`
// (docs/formats.md, "luxgrid sweep"): the cartesian product of the given values, one JSON line
// per variant.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace luxgrid::cli {

struct SweepOptions {
  std::string scene_file;
  std::vector<std::string> sets;  ///< "POINTER=V1,V2,..." as given
  std::string output;             ///< empty: stdout
  int jobs = 1;
  std::string device;
  bool quiet = false;
};

void register_sweep_command(CLI::App& app, SweepOptions& options);
/// Returns 0 when the sweep ran (some variants may be bad input), 2 when the sweep itself is.
int run_sweep_command(const SweepOptions& options);

}  // namespace luxgrid::cli
