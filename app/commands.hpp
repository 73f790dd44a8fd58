#pragma once
#include <CLI/CLI.hpp>

namespace luxgrid::cli {
/// Adds every subcommand and its options to `app`.
void register_commands(CLI::App& app);
/// Runs the subcommand that was parsed; returns the exit status. Throws luxgrid::Error.
int run_selected(CLI::App& app);
}  // namespace luxgrid::cli
