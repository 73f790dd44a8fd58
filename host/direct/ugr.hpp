#pragma once
// The pieces of CIE 117's unified glare rating that the formula method (observers in a scene,
// host/engine) and the tabular method (CIE 190 tables, `luxgrid photometry --ugr-table`) share:
// the Guth position index, the formula, and the luminous area projected toward the eye.
// ../shared/spec/ugr.md is the method; docs/glare.md records luxgrid's choices.
#include <optional>

#include "host/direct/opening.hpp"

namespace luxgrid::detail {

/// The Guth position index p of CIE 117 Table 4.1, interpolated bilinearly in (H/R, T/R)
/// (ugr.md 3.2). Uses |T/R|. Empty when the source is outside the table (H/R < 0, H/R > 1.9,
/// |T/R| > 3, or not finite) or when a cell that carries a non-zero weight is void: such a
/// source is excluded from the sum, never clamped or extrapolated.
std::optional<double> guth_position_index(double h_over_r, double t_over_r);

/// UGR = 8 log10((0.25 / Lb) * sum), where sum = sum_i L_i^2 omega_i / p_i^2 (cd^2/m^4 sr) and
/// Lb the background luminance (cd/m^2). Requires sum > 0 and Lb > 0 (the caller reports the
/// cases where it has neither); no clamp.
double ugr_from_sum(double sum_l2_omega_over_p2, double background_cd_m2);

/// The luminous area of the opening projected onto a plane normal to the unit direction d
/// (luminaire frame, pointing from the luminaire toward the eye), m^2: a flat part (rectangle or
/// disk, which emits both ways) counts A |n . d|, a part with an outward normal A max(0, n . d).
/// 0 for a point opening.
double projected_luminous_area(const OpeningModel& model, const Vec3& d);

/// Solid-angle validity range of the UGR formula (CIE 117 via ugr.md 7): outside it a term is
/// still counted, with a warning.
inline constexpr double k_ugr_min_solid_angle_sr = 0.0003;
inline constexpr double k_ugr_max_solid_angle_sr = 0.1;

}  // namespace luxgrid::detail
