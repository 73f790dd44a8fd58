#pragma once
// `luxgrid view SCENE [--device SPEC] [--screenshot FILE.png] [--size WxH]` (contract, "Commands").
// The subcommand exists in every build; without the viewer (LUXGRID_BUILD_VIEWER=OFF) it says so.
#include <CLI/CLI.hpp>

namespace luxgrid::cli {
/// Adds the `view` subcommand and its options to `app`.
void register_view_command(CLI::App& app);
/// Runs `view`; returns the exit status. Throws luxgrid::Error.
int run_view_command();
}  // namespace luxgrid::cli
