#pragma once
/// \file io.hpp
/// Writing a result set to disk: part of the `luxgrid::io` library (CMake target
/// `luxgrid::io`), which adds OpenImageIO for the EXR and PNG files. The compute core
/// (`luxgrid::luxgrid`) never needs it; results_summary_json() in results.hpp is in the core.

#include <luxgrid/results.hpp>

#include <string>

namespace luxgrid {

/// Writes the contract's result files into `outdir` (summary.json, `<face>.csv`, sensors.csv,
/// `<face>.exr`, `<face>.png`). Every file is first written into a temporary sibling folder.
/// When `outdir` is new or holds only an earlier result set, the folder is swapped in with one
/// rename. When it holds other files (think `-o .`), every new file is first staged next to its
/// final name and only then are they all renamed over the old ones; a failure before that
/// point leaves the old set untouched, and a failure during the renames puts the old files
/// back. Throws RuntimeError when the folder cannot be written.
void write_results(const Results& results, const std::string& outdir);

}  // namespace luxgrid
