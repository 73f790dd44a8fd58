#pragma once
#include <CLI/CLI.hpp>

#include <luxgrid/engine.hpp>

#include <string>

namespace luxgrid::cli {

/// `--exchange auto|dense|hierarchical` (compute and bench): one option, one parse.
inline void add_exchange_option(CLI::App* command, std::string& value) {
  command->add_option("--exchange", value, "Radiosity exchange: auto (dense up to 8192 patches), dense or hierarchical")
      ->check(CLI::IsMember({"auto", "dense", "hierarchical"}));
}
inline RadiosityExchange exchange_from(const std::string& value) {
  if (value == "dense") return RadiosityExchange::dense;
  if (value == "hierarchical") return RadiosityExchange::hierarchical;
  return RadiosityExchange::automatic;
}

/// `luxgrid bench`'s options, filled by CLI11.
struct BenchOptions {
  std::string scene = "bench/office8.json";
  int repeat = 50;
  int warmup = 5;
  bool json = false;
  std::string device;
  std::string indirect;
  std::string exchange;
  bool direct_only = false;
  std::string baseline;
};

void register_bench_command(CLI::App& app, BenchOptions& options);
int run_bench_command(const BenchOptions& options);

}  // namespace luxgrid::cli
