#pragma once
#include <CLI/CLI.hpp>

#include <string>

namespace luxgrid::cli {

/// `luxgrid bench`'s options, filled by CLI11.
struct BenchOptions {
  std::string scene = "bench/office8.json";
  int repeat = 50;
  int warmup = 5;
  bool json = false;
  std::string device;
  std::string indirect;
  bool direct_only = false;
  std::string baseline;
};

void register_bench_command(CLI::App& app, BenchOptions& options);
int run_bench_command(const BenchOptions& options);

}  // namespace luxgrid::cli
