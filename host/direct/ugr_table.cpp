// The CIE 190 tabular UGR of one luminaire (ugr.md 4.2 and 5; docs/glare.md, "UGR tables
// (CIE 190)"). For each standard room an array of identical luminaires hangs H above the eye
// of an observer at the middle of one wall; the glare sum of CIE 117 is taken over the array,
// and the background luminance comes from CIE 190's closed form (zonal fluxes, flux-code cones
// and the transfer factors of its Tables 4 and 5) instead of a radiosity solution.
#include <luxgrid/error.hpp>
#include <luxgrid/glare.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "host/direct/luminaire_frame.hpp"
#include "host/direct/opening.hpp"
#include "host/direct/ugr.hpp"

namespace luxgrid {
namespace {

constexpr double k_pi = 3.14159265358979323846;
constexpr double k_deg = k_pi / 180.0;
constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();

// The table does not depend on H (ugr.md 1: L^2 omega and L_b both scale as 1/H^2); 2 m is the
// convention (seated eye at 1.2 m, luminaires at 3.2 m).
constexpr double k_height_m = 2.0;
// The tables are for 1000 lm of lamp flux ("uncorrected").
constexpr double k_reference_flux_lm = 1000.0;
// Azimuths averaged for the zonal fluxes: the full circle (ugr.md pitfall 8: the stored
// half-planes with equal weights would give a slightly different mean).
constexpr int k_azimuth_steps = 360;

constexpr std::size_t k_rooms = 19;
constexpr std::size_t k_sets = 5;

// X (across the line of sight) x Y (along it), in units of H; CIE 190's order (ugr.md 5).
constexpr std::array<std::array<double, 2>, k_rooms> k_room_sizes = {{{2, 2}, {2, 3}, {2, 4}, {2, 6}, {2, 8},
                                                                      {2, 12}, {4, 2}, {4, 3}, {4, 4}, {4, 6},
                                                                      {4, 8}, {4, 12}, {8, 4}, {8, 6}, {8, 8},
                                                                      {8, 12}, {12, 4}, {12, 6}, {12, 8}}};

// Ceiling, walls, reference plane.
constexpr std::array<std::array<double, 3>, k_sets> k_reflectance_sets = {
    {{0.7, 0.5, 0.2}, {0.7, 0.3, 0.2}, {0.5, 0.5, 0.2}, {0.5, 0.3, 0.2}, {0.3, 0.3, 0.2}}};

// CIE 190 Table 4 (ugr.md 4.2): the share of each flux-code cone's flux that falls directly on
// the reference plane, F_GL1..4, by room index k = XY / (H (X + Y)).
struct DirectShare {
  double room_index;
  std::array<double, 4> f_gl;
};
constexpr std::array<DirectShare, 13> k_direct_shares = {{{1.00, {0.690, 0.109, 0.085, -0.016}},
                                                          {1.20, {0.578, 0.200, 0.127, -0.018}},
                                                          {1.33, {0.528, 0.218, 0.170, -0.017}},
                                                          {1.50, {0.485, 0.215, 0.222, -0.012}},
                                                          {1.60, {0.466, 0.207, 0.249, -0.006}},
                                                          {1.71, {0.448, 0.198, 0.272, 0.005}},
                                                          {2.00, {0.338, 0.257, 0.351, -0.018}},
                                                          {2.40, {0.296, 0.203, 0.449, -0.006}},
                                                          {2.67, {0.280, 0.165, 0.499, 0.006}},
                                                          {3.00, {0.264, 0.125, 0.541, 0.027}},
                                                          {3.43, {0.248, 0.058, 0.628, 0.032}},
                                                          {4.00, {0.239, -0.012, 0.690, 0.058}},
                                                          {4.80, {0.232, -0.084, 0.740, 0.098}}}};

// CIE 190 Table 5 (ugr.md 4.2): F_T = (F_T,FW, F_T,WW-1, F_T,CW), the transfer of the flux that
// falls directly on the floor, the walls and the ceiling to the walls (the walls' own direct
// share removed), per room (k_room_sizes order) and reflectance set.
using Transfer = std::array<double, 3>;
constexpr std::array<std::array<Transfer, k_sets>, k_rooms> k_wall_transfer = {{
    {{{.220, .422, .646}, {.188, .217, .553}, {.198, .380, .445}, {.172, .198, .386}, {.157, .181, .227}}},  // 2x2
    {{{.199, .376, .571}, {.173, .196, .497}, {.178, .338, .393}, {.157, .179, .346}, {.141, .162, .203}}},  // 2x3
    {{{.187, .351, .531}, {.164, .184, .465}, {.166, .314, .365}, {.148, .167, .324}, {.132, .151, .190}}},  // 2x4
    {{{.174, .322, .488}, {.154, .171, .432}, {.154, .287, .335}, {.138, .155, .301}, {.123, .139, .176}}},  // 2x6
    {{{.167, .307, .466}, {.149, .164, .415}, {.147, .273, .320}, {.133, .147, .288}, {.118, .132, .169}}},  // 2x8
    {{{.160, .290, .443}, {.143, .156, .397}, {.141, .257, .304}, {.128, .140, .276}, {.113, .124, .161}}},  // 2x12
    {{{.187, .351, .531}, {.164, .184, .465}, {.166, .314, .364}, {.148, .167, .324}, {.132, .151, .190}}},  // 4x2
    {{{.158, .295, .439}, {.142, .159, .393}, {.140, .263, .301}, {.126, .143, .272}, {.112, .128, .159}}},  // 4x3
    {{{.142, .265, .389}, {.129, .144, .351}, {.125, .235, .267}, {.114, .129, .244}, {.100, .115, .142}}},  // 4x4
    {{{.124, .230, .335}, {.114, .127, .307}, {.108, .204, .230}, {.100, .113, .212}, {.087, .101, .124}}},  // 4x6
    {{{.115, .211, .307}, {.106, .117, .283}, {.100, .187, .211}, {.093, .104, .196}, {.081, .092, .114}}},  // 4x8
    {{{.105, .190, .279}, {.098, .106, .259}, {.091, .167, .191}, {.085, .094, .179}, {.074, .083, .104}}},  // 4x12
    {{{.115, .211, .307}, {.106, .117, .283}, {.100, .187, .211}, {.093, .104, .196}, {.081, .092, .114}}},  // 8x4
    {{{.094, .175, .247}, {.088, .098, .231}, {.081, .154, .169}, {.076, .087, .158}, {.066, .077, .092}}},  // 8x6
    {{{.083, .155, .215}, {.078, .088, .203}, {.071, .137, .147}, {.067, .078, .140}, {.058, .069, .081}}},  // 8x8
    {{{.071, .133, .183}, {.067, .076, .174}, {.061, .117, .125}, {.058, .067, .120}, {.049, .059, .069}}},  // 8x12
    {{{.105, .190, .279}, {.098, .106, .259}, {.091, .167, .191}, {.085, .094, .179}, {.074, .083, .104}}},  // 12x4
    {{{.083, .153, .216}, {.078, .086, .204}, {.071, .134, .148}, {.068, .077, .140}, {.058, .067, .081}}},  // 12x6
    {{{.071, .133, .183}, {.067, .076, .174}, {.061, .117, .125}, {.058, .067, .120}, {.049, .059, .069}}},  // 12x8
}};

// Table 4's row for a room: its k values are printed to two decimals (4/3 as 1.33, 12/7 as
// 1.71), and every standard room's k is one of them.
const DirectShare& direct_share(double x, double y) {
  const double k = x * y / (x + y);
  const DirectShare* best = &k_direct_shares[0];
  for (const DirectShare& row : k_direct_shares) {
    if (std::fabs(row.room_index - k) < std::fabs(best->room_index - k)) best = &row;
  }
  return *best;
}

// The downward and upward light output ratios and the cumulative fluxes of the four flux-code
// cones (gamma up to 41.4, 60, 75.5 and 90 degrees: pi/2, pi, 3 pi/2 and 2 pi sr), in lm per
// 1000 lm of lamp flux (ugr.md 4.2, steps 1-3).
struct ConeFluxes {
  double downward_ratio = 0.0;  // R_DLO
  double upward_ratio = 0.0;    // R_ULO
  std::array<double, 4> cone_lm{0, 0, 0, 0};
};

ConeFluxes cone_fluxes(const Photometry& p, double cd_per_reference, double light_output_ratio) {
  // 18 zones of 10 degrees: the azimuth-mean intensity at the zone's middle times the zone's
  // solid angle to first order, 2 pi sin(gamma_m) dgamma; then rescaled to the light output
  // ratio, so that only the shape of this midpoint rule enters (ugr.md pitfall 8).
  std::array<double, 18> zone_lm{};
  double sum_lm = 0.0;
  for (std::size_t z = 0; z < zone_lm.size(); ++z) {
    const double gamma_m = 10.0 * static_cast<double>(z) + 5.0;
    double mean_cd = 0.0;
    for (int k = 0; k < k_azimuth_steps; ++k) mean_cd += p.intensity_cd(360.0 * k / k_azimuth_steps, gamma_m);
    mean_cd *= cd_per_reference / k_azimuth_steps;
    zone_lm[z] = mean_cd * 2.0 * k_pi * std::sin(gamma_m * k_deg) * (10.0 * k_deg);
    sum_lm += zone_lm[z];
  }
  ConeFluxes f;
  if (!(sum_lm > 0.0)) return f;
  const double rescale = light_output_ratio * k_reference_flux_lm / sum_lm;
  for (double& g : zone_lm) g *= rescale;
  auto sum_zones = [&](std::size_t from, std::size_t to) {
    double s = 0.0;
    for (std::size_t z = from; z < to; ++z) s += zone_lm[z];
    return s;
  };
  f.downward_ratio = sum_zones(0, 9) / k_reference_flux_lm;
  f.upward_ratio = sum_zones(9, 18) / k_reference_flux_lm;
  // The cones of 41.4 and 75.5 degrees end inside a zone: CIE 190 takes the solid-angle share
  // of that zone inside the cone, 0.130 of 40-50 and 0.547 of 70-80 degrees.
  f.cone_lm = {sum_zones(0, 4) + 0.130 * zone_lm[4], sum_zones(0, 6), sum_zones(0, 7) + 0.547 * zone_lm[7],
               sum_zones(0, 9)};
  return f;
}

// L_b = E_WID / pi, E_WID the indirect illuminance of the walls between the eye plane and the
// luminaire plane (ugr.md 4.2, steps 4-7). Rooms in units of H; `luminaires` of the array.
double background_luminance(const ConeFluxes& f, std::size_t room, std::size_t set, double luminaires) {
  const auto& size = k_room_sizes[room];
  const DirectShare& share = direct_share(size[0], size[1]);
  double on_floor = 0.0;  // F_DF
  for (std::size_t c = 0; c < 4; ++c) on_floor += f.cone_lm[c] * share.f_gl[c];
  on_floor /= k_reference_flux_lm;
  const double on_walls = f.downward_ratio - on_floor;  // F_DW
  const double on_ceiling = f.upward_ratio;             // F_DC
  const Transfer& t = k_wall_transfer[room][set];
  const double to_walls = on_floor * t[0] + on_walls * t[1] + on_ceiling * t[2];  // F_UWID
  const double wall_area_m2 = 2.0 * k_height_m * (size[0] + size[1]) * k_height_m;
  const double wall_illuminance_lx = k_reference_flux_lm * luminaires / wall_area_m2 * to_walls;
  return wall_illuminance_lx / k_pi;
}

enum class View { crosswise, endwise };

// Sum of L^2 omega / p^2 = I^2 / (A_p r^2 p^2) over the array of one room (ugr.md 1, 2, 5), and
// the largest solid angle counted (for the validity warning of ugr.md 7). The eye is at the
// origin at the middle of the wall, looking along R; every luminaire hangs H above it.
struct GlareSum {
  double sum = 0.0;
  double max_solid_angle_sr = 0.0;
};

GlareSum glare_sum(const Photometry& p, const detail::OpeningModel& opening, double cd_per_reference,
                   std::size_t room, double shr, View view) {
  const double spacing = shr * k_height_m;
  const double width = k_room_sizes[room][0] * k_height_m;
  const double depth = k_room_sizes[room][1] * k_height_m;
  const int across = static_cast<int>(std::lround(width / spacing));
  const int along = static_cast<int>(std::lround(depth / spacing));
  const double h = k_height_m;
  GlareSum g;
  for (int j = 0; j < along; ++j) {
    const double r_along = spacing * (j + 0.5);
    for (int i = 0; i < across; ++i) {
      const double t = -0.5 * width + spacing * (i + 0.5);
      const std::optional<double> position_index = detail::guth_position_index(h / r_along, t / r_along);
      if (!position_index) continue;  // outside the field of Table 4.1 (ugr.md 3.3)
      // The direction from the luminaire to the eye in its photometric frame. Crosswise the
      // C0-C180 plane is parallel to the line of sight: local axes (-v, w, up) with v the line
      // of sight and w = v x up, so C = atan(T/R) up to the sign of T (ugr.md 2). Endwise the
      // C90-C270 plane is: local axes (-w, -v, up), C = 90 - atan(T/R). The array is symmetric
      // in T, so a mirror image of the frame would give the same sum.
      const double dist = std::sqrt(r_along * r_along + t * t + h * h);
      const Vec3 to_eye = view == View::crosswise ? Vec3{r_along / dist, -t / dist, -h / dist}
                                                  : Vec3{t / dist, r_along / dist, -h / dist};
      const auto angles = detail::photometric_angles_deg(to_eye);
      const double intensity_cd = p.intensity_cd(angles[0], angles[1]) * cd_per_reference;
      const double area_m2 = detail::projected_luminous_area(opening, to_eye);
      if (!(intensity_cd > 0.0) || !(area_m2 > 0.0)) continue;
      const double solid_angle_sr = area_m2 / (dist * dist);
      const double luminance = intensity_cd / area_m2;
      g.sum += luminance * luminance * solid_angle_sr / (*position_index * *position_index);
      g.max_solid_angle_sr = std::max(g.max_solid_angle_sr, solid_angle_sr);
    }
  }
  return g;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
  return std::string(buf, r.ptr);
}

// Shortest round-trip form, locale-independent.
std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// NaN (a cell without a value) becomes JSON null.
std::string json_number(double v) { return std::isfinite(v) ? shortest(v) : "null"; }

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      static const char* hex = "0123456789abcdef";
      out += "\\u00";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

template <std::size_t N>
std::string json_rows(const std::vector<std::array<double, N>>& rows) {
  std::string out = "[";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    out += i ? ",[" : "[";
    for (std::size_t k = 0; k < N; ++k) out += (k ? "," : "") + json_number(rows[i][k]);
    out += "]";
  }
  return out + "]";
}

}  // namespace

UgrTable ugr_table(const Photometry& p, double shr) {
  if (shr != 0.25 && shr != 1.0) {
    throw InputError("UGR table: the spacing-to-height ratio must be 0.25 or 1, got " + shortest(shr));
  }
  const detail::OpeningModel opening = detail::opening_model(luminous_opening_shape(p));
  const double nadir_area_m2 = detail::projected_luminous_area(opening, {0, 0, -1});
  const double largest_area_m2 =
      std::max({nadir_area_m2, detail::projected_luminous_area(opening, {1, 0, 0}),
                detail::projected_luminous_area(opening, {0, 1, 0})});
  if (!(largest_area_m2 > 0.0)) {
    throw InputError(p.file + ": no luminous area (the file gives the luminaire as a point): a UGR table needs the "
                              "size of the luminous opening");
  }
  const FluxSummary flux = integrate_flux(p);
  if (!(flux.total_lm > 0.0)) throw InputError(p.file + ": the luminaire emits no light: no UGR table");

  UgrTable t;
  t.shr = shr;
  const bool relative = p.rated_lumens && *p.rated_lumens > 0.0;
  t.lamp_flux_lm = relative ? *p.rated_lumens : flux.total_lm;
  t.correction = 8.0 * std::log10(t.lamp_flux_lm / k_reference_flux_lm);
  const double cd_per_reference = k_reference_flux_lm / t.lamp_flux_lm;
  const double light_output_ratio = flux.total_lm / t.lamp_flux_lm;  // LORL
  if (relative) {
    t.notes.push_back("intensities per 1000 lm of lamp flux: the candela scaled by 1000 / " + fixed(t.lamp_flux_lm, 0) +
                      " lm (the rated lamp flux); light output ratio " + fixed(light_output_ratio, 3));
  } else {
    t.notes.push_back("absolute photometry (no lamp flux in the file): the lamp flux is taken as the integrated "
                      "luminaire flux, " + fixed(t.lamp_flux_lm, 0) + " lm (light output ratio 1)");
  }
  t.notes.push_back("SHR " + fixed(shr, 2) + ", H = 2 m, observer at the middle of a wall looking horizontally; "
                    "position index interpolated in CIE 117 Table 4.1; no cut-off above gamma 85 deg");
  // CIE 147's normal range of projected source areas (ugr.md 7): outside it UGR rates small
  // sources too severely and large ones too leniently.
  if (nadir_area_m2 < 0.005 || nadir_area_m2 > 1.5) {
    t.notes.push_back("luminous area " + fixed(nadir_area_m2, 4) +
                      " m^2 seen from below lies outside CIE 147's range 0.005-1.5 m^2: UGR is not reliable");
  }
  if (flux.upward_lm > flux.downward_lm) {
    t.notes.push_back("mainly upward light: UGR tables are not meant for indirect luminaires");
  }

  const ConeFluxes cones = cone_fluxes(p, cd_per_reference, light_output_ratio);
  double max_solid_angle_sr = 0.0;
  int empty_cells = 0;
  for (std::size_t room = 0; room < k_rooms; ++room) {
    t.rooms.push_back(k_room_sizes[room]);
    const double luminaires = k_room_sizes[room][0] * k_room_sizes[room][1] / (shr * shr);
    std::array<double, k_sets> background{};
    for (std::size_t s = 0; s < k_sets; ++s) background[s] = background_luminance(cones, room, s, luminaires);
    for (const View view : {View::crosswise, View::endwise}) {
      const GlareSum g = glare_sum(p, opening, cd_per_reference, room, shr, view);
      max_solid_angle_sr = std::max(max_solid_angle_sr, g.max_solid_angle_sr);
      std::array<double, k_sets> row{};
      for (std::size_t s = 0; s < k_sets; ++s) {
        const bool defined = g.sum > 0.0 && background[s] > 0.0;
        row[s] = defined ? detail::ugr_from_sum(g.sum, background[s]) : k_nan;
        if (!defined) ++empty_cells;
      }
      (view == View::crosswise ? t.crosswise : t.endwise).push_back(row);
    }
  }
  for (const auto& r : k_reflectance_sets) t.reflectances.push_back(r);
  if (empty_cells > 0) {
    t.notes.push_back(std::to_string(empty_cells) +
                      " cells have no value: no luminaire in the field of view, or no background luminance");
  }
  if (max_solid_angle_sr > detail::k_ugr_max_solid_angle_sr) {
    t.notes.push_back("the nearest luminaires subtend up to " + fixed(max_solid_angle_sr, 3) +
                      " sr, above the 0.1 sr for which UGR was derived");
  }
  return t;
}

std::string ugr_table_to_text(const UgrTable& t) {
  auto trimmed = [](std::string s) { return s.erase(s.find_last_not_of(' ') + 1); };
  // Columns of 6 characters after a label column of 18, a gap of 2 between the two blocks.
  auto cell = [](const std::string& s) { return std::string(s.size() < 6 ? 6 - s.size() : 0, ' ') + s; };
  auto label = [](const std::string& s) { return s + std::string(s.size() < 18 ? 18 - s.size() : 0, ' '); };
  std::ostringstream out;
  out << "UGR table (CIE 190 tabular method), SHR " << fixed(t.shr, 2)
      << ", uncorrected (1000 lm lamp flux)\n";
  out << label("reflectances %") << "  viewed crosswise                viewed endwise\n";
  const char* surfaces[3] = {"  ceiling", "  walls", "  floor"};
  for (std::size_t r = 0; r < 3; ++r) {
    std::string line = label(surfaces[r]);
    for (int block = 0; block < 2; ++block) {
      for (const auto& set : t.reflectances) line += cell(fixed(100.0 * set[r], 0));
      line += "  ";
    }
    out << trimmed(line) << "\n";
  }
  out << label("room size X x Y") << "  (across the lamp axis)         (along the lamp axis)\n";
  for (std::size_t i = 0; i < t.rooms.size(); ++i) {
    // A blank line where X changes, as data sheets group the rooms.
    if (i > 0 && t.rooms[i][0] != t.rooms[i - 1][0]) out << "\n";
    std::string line = label(cell(fixed(t.rooms[i][0], 0) + "H") + cell(fixed(t.rooms[i][1], 0) + "H"));
    for (const auto* block : {&t.crosswise, &t.endwise}) {
      for (double v : (*block)[i]) line += cell(std::isfinite(v) ? fixed(v, 1) : "-");
      line += "  ";
    }
    out << trimmed(line) << "\n";
  }
  std::string correction = label("correction");
  const std::string summand = (t.correction >= 0.0 ? "+" : "") + fixed(t.correction, 1);
  for (int block = 0; block < 2; ++block) {
    for (std::size_t k = 0; k < k_sets; ++k) correction += cell(summand);
    correction += "  ";
  }
  out << "\n" << trimmed(correction) << "\n";
  out << "  (the summand 8 log10(" << fixed(t.lamp_flux_lm, 0)
      << " lm / 1000 lm), to add for the lamp flux)\n";
  for (const std::string& n : t.notes) out << "note: " << n << "\n";
  return out.str();
}

std::string ugr_table_to_json(const UgrTable& t) {
  std::string out = "{\"shr\":" + json_number(t.shr);
  out += ",\"rooms\":" + json_rows(t.rooms);
  out += ",\"reflectances\":" + json_rows(t.reflectances);
  out += ",\"crosswise\":" + json_rows(t.crosswise);
  out += ",\"endwise\":" + json_rows(t.endwise);
  out += ",\"correction\":" + json_number(t.correction);
  out += ",\"lamp_flux_lm\":" + json_number(t.lamp_flux_lm);
  out += ",\"notes\":[";
  for (std::size_t i = 0; i < t.notes.size(); ++i) out += (i ? "," : "") + json_string(t.notes[i]);
  return out + "]}";
}

}  // namespace luxgrid
