#pragma once
/// \file photometry.hpp
/// The one in-memory model of a luminous intensity distribution (LID). Every reader
/// (IES LM-63, EULUMDAT, in-memory tables) produces it; kernels, solver and viewer use only it.

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace luxgrid {

/// Luminous opening as the file gives it, converted to metres; signs are kept (IES uses
/// negative values for round and LM-63-2019 shape codes).
struct LuminousOpening {
  double width = 0.0;
  double length = 0.0;
  double height = 0.0;  ///< IES: the height; EULUMDAT: the height of the luminous side facing C0
  /// EULUMDAT: the heights of the luminous sides facing C90, C180 and C270 (fields 19-21), in
  /// metres; unset for IES, whose one height holds for every side.
  std::optional<std::array<double, 3>> other_side_heights;
};

/// Flux integrated from the candela table over the sphere (exact integral of the bilinear
/// interpolation in (C, gamma) with the sin(gamma) weight).
struct FluxSummary {
  double total_lm = 0.0;
  double downward_lm = 0.0;  ///< gamma in [0, 90]
  double upward_lm = 0.0;    ///< gamma in [90, 180]
};

/// A type-C luminous intensity distribution in absolute candela, plus what the file said.
struct Photometry {
  // ---- What the file holds (reported by `luxgrid photometry`) ----
  std::string file;                 ///< path as given to the reader
  std::string format;               ///< "IES LM-63-1986", "-1991", "-1995", "-2002", "-2019" or "EULUMDAT"
  char photometric_type = 'C';      ///< 'A', 'B' or 'C' as in the file (A/B are converted to C)
  int n_c = 0;                      ///< horizontal angles / C planes as stored (before expansion)
  int n_gamma = 0;                  ///< vertical angles as stored
  std::string symmetry;             ///< "rotational", "quadrant", "c0-c180", "c90-c270", "none"
  std::array<double, 2> c_range_deg{0.0, 0.0};      ///< first..last stored horizontal angle
  std::array<double, 2> gamma_range_deg{0.0, 0.0};  ///< first..last stored vertical angle
  int lamps = 1;                                    ///< number of lamps (absolute value)
  std::optional<double> lumens_per_lamp;            ///< empty for absolute photometry
  std::optional<double> rated_lumens;               ///< lamps * lumens_per_lamp; empty when absolute
  double multiplier = 1.0;          ///< IES candela multiplier / EULUMDAT conversion factor
  double ballast_factor = 1.0;      ///< IES ballast factor (times ballast-lamp photometric factor)
  std::string tilt = "NONE";        ///< "NONE", "INCLUDE" or the TILT= file name
  LuminousOpening luminous_opening_m;
  std::vector<std::pair<std::string, std::string>> keywords;  ///< e.g. {"MANUFAC", "ERCO"}, in file order
  std::vector<std::string> warnings;                          ///< non-fatal problems, one sentence each

  // ---- The distribution, type C, after symmetry expansion and all factors ----
  /// Strictly ascending, c_deg.front() == 0 and c_deg.back() == 360 (a copy of C = 0), so
  /// interpolation never needs to wrap. A rotationally symmetric LID has c_deg = {0, 360}.
  std::vector<double> c_deg;
  /// Strictly ascending, gamma_deg.front() == 0 and gamma_deg.back() == 180. A range the file
  /// does not cover is present as a row of 0 cd at 0 or 180 (see measured_gamma_deg).
  std::vector<double> gamma_deg;
  /// Absolute candela, candela[ic * gamma_deg.size() + ig].
  std::vector<double> candela;
  /// The gamma range the file measures, as two nodes of gamma_deg. Outside it the intensity is
  /// 0 with no ramp: a table that stops at 90 has no light above 90. [0, 180] for a table that
  /// covers the sphere, and for types A and B, whose resampled grid holds its own zeros.
  std::array<double, 2> measured_gamma_deg{0.0, 180.0};

  /// Bilinear I(C, gamma) on the (possibly irregular) grid, exact at the grid nodes, and 0 for
  /// gamma outside measured_gamma_deg (the ends themselves are measured).
  /// C is taken modulo 360; gamma is clamped to [0, 180].
  double intensity_cd(double c_deg_value, double gamma_deg_value) const;
  /// Largest candela value of the table.
  double max_cd() const;
};

/// A luminous opening in the luminaire's frame, read as Radiance's ies2rad reads it (contract,
/// "Luminaires of real size"): `shape` is "point", "rectangle", "box", "disk" or "cylinder";
/// `length` along the luminaire's x (C0), `width` along its y (C90), both the diameter for round
/// shapes, `height` along z; metres.
struct OpeningShape {
  std::string shape = "point";
  double length = 0.0;
  double width = 0.0;
  double height = 0.0;  ///< the tallest luminous side
  /// A box's luminous sides facing C0 (+x), C90 (+y), C180 (-x) and C270 (-y): their heights,
  /// from the bottom face up. All equal to `height` except for EULUMDAT files that give them
  /// apart.
  std::array<double, 4> side_heights{0.0, 0.0, 0.0, 0.0};
};

/// The file's luminous opening as a shape. IES: length along C0, width along C90, height,
/// negative values for round shapes. EULUMDAT: the luminous area's length or diameter along
/// C90, its width b1 along C0 (0: circular) and its height at C0 (the two formats differ by 90
/// degrees).
OpeningShape luminous_opening_shape(const Photometry& p);

/// Reads an IES (.ies) or EULUMDAT (.ldt) file, chosen by extension (case-insensitive), else by
/// content. Throws InputError "file:line: what is wrong" on malformed input.
Photometry read_photometry_file(const std::string& path);

/// Parses IES LM-63 text. `file_name` is used in messages; `TILT=<file>` is resolved relative to
/// `base_dir`.
Photometry parse_ies(std::string_view bytes, const std::string& file_name, const std::string& base_dir);

/// Parses EULUMDAT text. `file_name` is used in messages.
Photometry parse_ldt(std::string_view bytes, const std::string& file_name);

/// Builds a model from an in-memory type-C table (c_deg ascending in [0,360], gamma_deg ascending
/// in [0,180], candela[ic * n_gamma + ig] absolute cd). The symmetry is inferred the same way as
/// for IES horizontal angles (a single C = 0 plane is rotational, 0..90 quadrant, 0..180
/// c0-c180, 90..270 c90-c270, otherwise a full table). Throws InputError on invalid tables.
Photometry photometry_from_table(std::vector<double> c_deg, std::vector<double> gamma_deg,
                                 std::vector<double> candela, std::string name = "table");

/// Exact integral of the bilinear interpolation, with the sin(gamma) weight, over
/// measured_gamma_deg only (the model is 0 outside it).
FluxSummary integrate_flux(const Photometry& p);

/// Multiplies every candela value by `factor` (> 0).
void scale_candela(Photometry& p, double factor);

/// The contract's `luxgrid photometry FILE --json` object, as one line of JSON text.
std::string photometry_to_json(const Photometry& p);

/// A human-readable multi-line summary (what `luxgrid photometry FILE` prints).
std::string photometry_to_text(const Photometry& p);

}  // namespace luxgrid
