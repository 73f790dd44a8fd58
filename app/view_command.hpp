#pragma once
// `luxgrid view SCENE [--device SPEC] [--screenshot FILE.png] [--size WxH]` (contract, "Commands").
// The subcommand exists in every build; without the viewer (LUXGRID_BUILD_VIEWER=OFF) it says so.
#include <CLI/CLI.hpp>

#include <string>

namespace luxgrid::cli {

/// `luxgrid view`'s options, filled by CLI11.
struct ViewOptions {
  std::string scene_file;
  std::string device;
  std::string screenshot;
  std::string probes;
  std::string size = "1280x800";
  int benchmark_drag = 0;
  bool inside = false;
  bool isolux = false;
};

/// Adds the `view` subcommand and its options to `app`.
void register_view_command(CLI::App& app, ViewOptions& options);
/// Runs `view`; returns the exit status. Throws luxgrid::Error.
int run_view_command(const ViewOptions& options);

}  // namespace luxgrid::cli
