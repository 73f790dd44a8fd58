// The `luxgrid` command line: one program with subcommands (contract, "Commands").
// Every error is one line "luxgrid: error: ..." on stderr; exit 0 ok, 1 runtime, 2 bad input.
#include <luxgrid/luxgrid.hpp>

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "app/commands.hpp"

int main(int argc, char** argv) {
  luxgrid::cli::CommandLine cl("luxgrid: direct illuminance on OpenCL and CIE Basic Method interreflections for rectangular rooms");
  CLI::App& app = cl.app;
  app.footer("Formats of scene files, result files and --json output: docs/formats.md");
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help for every subcommand");
  luxgrid::cli::register_commands(cl);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "luxgrid: error: " << e.what() << "\n";
    std::cerr << "(run `luxgrid --help` for usage)\n";
    return 2;
  }
  try {
    return luxgrid::cli::run_selected(cl);
  } catch (const luxgrid::Error& e) {
    std::cerr << "luxgrid: error: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::bad_alloc&) {
    std::cerr << "luxgrid: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "luxgrid: error: internal error: " << e.what() << "\n";
    return 1;
  }
}
