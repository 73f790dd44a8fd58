#pragma once
#include <CLI/CLI.hpp>

namespace luxgrid::cli {
void register_bench_command(CLI::App& app);
int run_bench_command();
}  // namespace luxgrid::cli
