#pragma once
#include <CLI/CLI.hpp>

#include <string>

#include "app/bench_command.hpp"
#include "app/sweep_command.hpp"
#include "app/view_command.hpp"

namespace luxgrid::cli {

struct PhotometryOptions {
  std::string file;
  bool json = false;
  bool ugr_table = false;
  /// Kept as text and checked by the command, so that a bad value is one "luxgrid: error:" line.
  std::string shr;
};

struct ComputeOptions {
  std::string scene_file;
  std::string outdir;
  std::string device;
  bool direct_only = false;
  std::string indirect;
  std::string exchange;
  bool quiet = false;
  bool check = false;  ///< exit 3 when a compliance item fails
};

/// The parser and every subcommand's options: one object owned by main(), no globals.
struct CommandLine {
  explicit CommandLine(const std::string& description) : app(description) {}
  CLI::App app;
  PhotometryOptions photometry;
  ComputeOptions compute;
  BenchOptions bench;
  SweepOptions sweep;
  ViewOptions view;
};

/// Adds every subcommand and its options to `cl.app`.
void register_commands(CommandLine& cl);
/// Runs the subcommand that was parsed; returns the exit status. Throws luxgrid::Error.
int run_selected(CommandLine& cl);

}  // namespace luxgrid::cli
