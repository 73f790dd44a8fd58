#pragma once
/// \file model_build.hpp
/// Turning a stored table (as a file lists it) into the full type-C model of photometry.hpp:
/// symmetry expansion to C in [0, 360], the missing hemisphere as 0 cd, and the conversion of
/// photometric types A and B. See docs/photometry.md for the rules and the reasons.

#include <string>
#include <vector>

#include "luxgrid/error.hpp"
#include "luxgrid/photometry.hpp"
#include "photometry/text_scan.hpp"

namespace luxgrid::detail {

enum class Symmetry { rotational, quadrant, c0_c180, c90_c270, none };

const char* symmetry_name(Symmetry s);

/// Largest count of angles on one axis, and of values in one table, that a reader accepts.
constexpr long long kMaxAnglesPerAxis = 100000;
constexpr long long kMaxTableValues = 20000000;

/// Classifies type-C horizontal angles (ascending, in [0, 360]) by the LM-63 rules. On failure
/// returns false and sets `why`.
bool infer_c_symmetry(const std::vector<double>& c_deg, Symmetry& symmetry, std::string& why);

/// Fills p.c_deg, p.gamma_deg and p.candela from stored planes: `values[ic * g.size() + ig]`
/// for the stored C angles `c` (matching `symmetry`) and stored gamma angles `g` (ascending in
/// [0, 180], at least two).
void expand_type_c(Photometry& p, const std::vector<double>& c, const std::vector<double>& g,
                   const std::vector<double>& values, Symmetry symmetry);

/// Fills p.c_deg, p.gamma_deg and p.candela by resampling a type A or B table
/// (`values[ih * v.size() + iv]`, H = latitude, V = longitude) onto a fine type-C grid.
/// Returns the symmetry reported for the file ("c0-c180" for a laterally symmetric table).
Symmetry convert_type_ab(Photometry& p, char type, const std::vector<double>& h,
                         const std::vector<double>& v, const std::vector<double>& values);

/// Sets negative values to 0 and adds one warning saying how many there were.
void clamp_negative_candela(std::vector<double>& values, std::vector<std::string>& warnings);

/// Checks that angles are strictly ascending; `where(i)` gives the line of angle i.
template <typename LineOf>
void require_ascending(const std::vector<double>& angles, const std::string& what,
                       const std::string& file, LineOf where) {
  for (std::size_t i = 1; i < angles.size(); ++i) {
    if (!(angles[i] > angles[i - 1])) {
      throw_input_error(FileLocation{file, where(i)},
                        what + " are not strictly ascending (" + format_number(angles[i - 1]) +
                            " is followed by " + format_number(angles[i]) + ")");
    }
  }
}

/// Warnings that compare declared and integrated flux (adds to p.warnings).
void check_declared_flux(Photometry& p, double integrated_lm);

}  // namespace luxgrid::detail
