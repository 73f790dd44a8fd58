#pragma once
/// \file glare.hpp
/// Discomfort glare of a luminaire: the CIE 190 tabular UGR (the standard table of CIE 117,
/// `luxgrid photometry FILE --ugr-table`). The method and luxgrid's choices are in
/// docs/glare.md, "UGR tables (CIE 190)".

#include <luxgrid/photometry.hpp>

#include <array>
#include <string>
#include <vector>

namespace luxgrid {

/// The standard UGR table of one luminaire: 19 rooms by 5 reflectance sets, viewed crosswise
/// and endwise, uncorrected (for 1000 lm of lamp flux).
struct UgrTable {
  double shr = 1.0;  ///< spacing-to-height ratio of the luminaire array: 0.25 or 1
  /// The rooms, X x Y in units of H (X across the line of sight, Y along it), in the order of
  /// CIE 190: 2x2 ... 2x12, 4x2 ... 4x12, 8x4 ... 8x12, 12x4, 12x6, 12x8.
  std::vector<std::array<double, 2>> rooms;
  /// The 5 reflectance sets (ceiling, walls, reference plane): 0.7/0.5/0.2 ... 0.3/0.3/0.2.
  std::vector<std::array<double, 3>> reflectances;
  /// crosswise[room][set]: viewed across the lamp axis (the C0-C180 plane parallel to the
  /// line of sight); endwise: along it (C90-C270 parallel). Uncorrected UGR; NaN where no
  /// luminaire lies in the field of the position-index table.
  std::vector<std::array<double, 5>> crosswise, endwise;
  /// The correction summand 8 log10(lamp flux / 1000 lm), to add for the real lamp flux.
  double correction = 0.0;
  double lamp_flux_lm = 1000.0;  ///< the lamp flux the correction refers to
  /// Assumptions and warnings, one sentence each (the lamp flux used, the validity range).
  std::vector<std::string> notes;
};

/// The CIE 190 table of `p` for a luminaire array at spacing `shr` times H (0.25 or 1). Throws
/// InputError when `shr` is neither, or when the file gives no luminous area.
UgrTable ugr_table(const Photometry& p, double shr);

/// The data-sheet layout: a header of reflectance sets, the crosswise then the endwise block,
/// one row per room ("2H  2H"), one decimal, and the correction summand row.
std::string ugr_table_to_text(const UgrTable& t);

/// The contract's JSON object {"shr", "rooms", "reflectances", "crosswise", "endwise",
/// "correction", ...} as one line; a NaN cell is null.
std::string ugr_table_to_json(const UgrTable& t);

}  // namespace luxgrid
