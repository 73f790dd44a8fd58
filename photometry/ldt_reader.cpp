// EULUMDAT reader. The format notes are in docs/photometry.md.
//
// Fixed lines 1..26, then lamp sets of 6 lines each (their count is line 26), 10 lines of direct
// ratios, then free numeric data: Mc C angles, Ng gamma angles and the stored planes'
// intensities in cd/klm.
#include <cmath>

#include "photometry/model_build.hpp"
#include "photometry/text_scan.hpp"

namespace luxgrid {

namespace {
using detail::TextLine;

class LdtLines {
 public:
  LdtLines(const std::vector<TextLine>& lines, std::string file) : lines_(lines), file_(std::move(file)) {}

  /// Text of 1-based line `n`; fails when the file is shorter.
  std::string_view text(std::size_t n, const char* what) const {
    if (n > lines_.size()) {
      throw_input_error(FileLocation{file_, lines_.empty() ? 1 : lines_.back().number},
                        std::string("the file ends before line ") + std::to_string(n) + " (" + what + ")");
    }
    return lines_[n - 1].text;
  }

  double number(std::size_t n, const char* what) const {
    const std::string_view t = detail::trim(text(n, what));
    std::size_t end = 0;
    while (end < t.size() && static_cast<unsigned char>(t[end]) > 0x20) ++end;
    const std::string_view token = t.substr(0, end);
    double value = 0.0;
    bool finite = true;
    if (!detail::parse_number(token, value, true, finite)) {
      fail(n, std::string("expected a number for ") + what + ", found '" + detail::quote_token(t) + "'");
    }
    if (!finite) fail(n, std::string(what) + " is not a finite number");
    return value;
  }

  long long integer(std::size_t n, const char* what) const {
    const double v = number(n, what);
    if (v != std::floor(v) || std::fabs(v) > 1e15) {
      fail(n, std::string(what) + " must be a whole number, found " + detail::format_number(v));
    }
    return static_cast<long long>(v);
  }

  [[noreturn]] void fail(std::size_t n, const std::string& message) const {
    throw_input_error(FileLocation{file_, static_cast<int>(n)}, message);
  }

  std::size_t size() const { return lines_.size(); }

 private:
  const std::vector<TextLine>& lines_;
  std::string file_;
};
}  // namespace

Photometry parse_ldt(std::string_view bytes, const std::string& file_name) {
  if (bytes.size() > detail::kMaxPhotometryFileBytes) {
    throw_input_error(FileLocation{file_name, 0}, "file is larger than 64 MiB; not a photometric file");
  }
  const std::vector<TextLine> all_lines = detail::split_lines(bytes);
  const LdtLines L(all_lines, file_name);
  Photometry p;
  p.file = file_name;
  p.format = "EULUMDAT";
  p.photometric_type = 'C';

  // Ityp (the luminaire's symmetry type) is checked but not needed: Isym says what is stored.
  if (const long long ityp = L.integer(2, "Ityp"); ityp < 0 || ityp > 3)
    L.fail(2, "Ityp must be 0..3, found " + std::to_string(ityp));
  const long long isym = L.integer(3, "Isym");
  if (isym < 0 || isym > 4) L.fail(3, "Isym must be 0..4, found " + std::to_string(isym));
  const long long mc = L.integer(4, "Mc (the number of C planes)");
  if (mc < 1 || mc > detail::kMaxAnglesPerAxis) {
    L.fail(4, "Mc (the number of C planes) must be 1.." + std::to_string(detail::kMaxAnglesPerAxis) +
                  ", found " + std::to_string(mc));
  }
  L.number(5, "Dc");
  const long long ng = L.integer(6, "Ng (the number of gamma angles)");
  if (ng < 2 || ng > detail::kMaxAnglesPerAxis) {
    L.fail(6, "Ng (the number of gamma angles) must be 2.." + std::to_string(detail::kMaxAnglesPerAxis) +
                  ", found " + std::to_string(ng));
  }
  L.number(7, "Dg");
  const double luminous_length_mm = L.number(16, "the length/diameter of the luminous area");
  const double luminous_width_mm = L.number(17, "the width of the luminous area");
  const double luminous_height_mm = L.number(18, "the height of the luminous area at C0");
  const std::array<double, 3> other_heights_mm = {L.number(19, "the height of the luminous area at C90"),
                                                  L.number(20, "the height of the luminous area at C180"),
                                                  L.number(21, "the height of the luminous area at C270")};
  const double lorl_percent = L.number(23, "LORL");
  const double conversion = L.number(24, "the conversion factor");
  const long long n_sets = L.integer(26, "the number of lamp sets");
  if (n_sets < 1 || n_sets > 100) L.fail(26, "the number of lamp sets must be 1..100, found " + std::to_string(n_sets));
  const long long set1_lamps = L.integer(27, "the number of lamps of set 1");
  const double set1_flux = L.number(29, "the luminous flux of set 1");
  if (!(set1_flux > 0.0)) L.fail(29, "the luminous flux of lamp set 1 must be positive, found " + detail::format_number(set1_flux));
  double multiplier = conversion;
  if (conversion < 0.0) L.fail(24, "the conversion factor must not be negative, found " + detail::format_number(conversion));
  if (conversion == 0.0) {
    multiplier = 1.0;
    p.warnings.push_back("conversion factor 0 on line 24 read as 1");
  }
  if (n_sets > 1) p.warnings.push_back("file has " + std::to_string(n_sets) + " lamp sets; using set 1");

  long long stored = mc;
  long long first_plane = 0;
  detail::Symmetry symmetry = detail::Symmetry::none;
  switch (isym) {
    case 1:
      stored = 1;
      symmetry = detail::Symmetry::rotational;
      break;
    case 2:
    case 3:
      if (mc % 2 != 0) L.fail(4, "Isym " + std::to_string(isym) + " needs an even Mc, found " + std::to_string(mc));
      stored = mc / 2 + 1;
      // Isym 3 stores Mc1 = 3 Mc/4 + 1 to Mc2 = Mc1 + Mc/2 (1-based, modulo Mc): the planes from
      // C270 through C0 to C90, i.e. the C0 side of the luminaire, not C90..C270.
      first_plane = isym == 3 ? 3 * mc / 4 : 0;
      if (isym == 3 && mc % 4 != 0) L.fail(4, "Isym 3 needs Mc divisible by 4, found " + std::to_string(mc));
      symmetry = isym == 2 ? detail::Symmetry::c0_c180 : detail::Symmetry::c90_c270;
      break;
    case 4:
      if (mc % 4 != 0) L.fail(4, "Isym 4 needs Mc divisible by 4, found " + std::to_string(mc));
      stored = mc / 4 + 1;
      symmetry = detail::Symmetry::quadrant;
      break;
    default:
      break;
  }
  if (stored > mc || (isym != 3 && first_plane + stored > mc)) {
    L.fail(4, "Mc " + std::to_string(mc) + " is too small for Isym " + std::to_string(isym));
  }
  if (stored * ng > detail::kMaxTableValues) {
    L.fail(6, std::to_string(stored) + " x " + std::to_string(ng) + " intensities are more than the " +
                  std::to_string(detail::kMaxTableValues) + " accepted");
  }

  // The 10 direct ratios are one per line; writers that have none leave the lines empty.
  const std::size_t ratios_first_line = 27 + static_cast<std::size_t>(6 * n_sets);
  for (std::size_t n = ratios_first_line; n < ratios_first_line + 10; ++n) {
    if (!detail::trim(L.text(n, "a direct ratio")).empty()) L.number(n, "a direct ratio");
  }
  const std::size_t data_line_index = ratios_first_line + 9;  // 0-based index of the next line
  const std::vector<detail::Token> tokens = detail::tokenize(all_lines, data_line_index, false);
  detail::NumberReader rd(tokens, file_name, static_cast<int>(data_line_index), true);
  const long long needed = mc + ng + stored * ng;
  const long long available = static_cast<long long>(rd.remaining());
  if (available < needed) {
    std::string what;
    if (available < mc) {
      what = "expected " + std::to_string(mc) + " C angles, found " + std::to_string(available);
    } else if (available < mc + ng) {
      what = "expected " + std::to_string(ng) + " gamma angles, found " + std::to_string(available - mc);
    } else {
      what = "expected " + std::to_string(stored * ng) + " intensities (" + std::to_string(stored) + " C planes x " +
             std::to_string(ng) + "), found " + std::to_string(available - mc - ng);
    }
    rd.fail(rd.last_line(), what + "; the data end here");
  }
  std::vector<double> c_all;
  std::vector<int> c_lines;
  for (long long i = 0; i < mc; ++i) {
    c_lines.push_back(rd.line());
    c_all.push_back(rd.number("a C angle"));
  }
  std::vector<double> g;
  std::vector<int> g_lines;
  for (long long i = 0; i < ng; ++i) {
    g_lines.push_back(rd.line());
    g.push_back(rd.number("a gamma angle"));
  }
  // The stored planes in file order, modulo Mc (only Isym 3 wraps past the end of the list).
  const auto plane_index = [&](std::size_t i) {
    return (static_cast<std::size_t>(first_plane) + i) % static_cast<std::size_t>(mc);
  };
  std::vector<double> c;
  for (long long i = 0; i < stored; ++i) c.push_back(c_all[plane_index(static_cast<std::size_t>(i))]);
  const auto c_line = [&](std::size_t i) { return c_lines[plane_index(i)]; };
  // Isym 3 runs 270 .. 345, 0 .. 90: ascending once the planes before the wrap count from -360.
  std::vector<double> c_unwrapped = c;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (plane_index(i) >= static_cast<std::size_t>(first_plane) && isym == 3) c_unwrapped[i] -= 360.0;
  }
  for (std::size_t i = 1; i < c.size(); ++i) {
    if (!(c_unwrapped[i] > c_unwrapped[i - 1])) {
      rd.fail(c_line(i), "C angles are not strictly ascending (" + detail::format_number(c[i - 1]) +
                             " is followed by " + detail::format_number(c[i]) + ")");
    }
  }
  detail::require_ascending(g, "gamma angles", file_name, [&](std::size_t i) { return g_lines[i]; });
  const double tol = 1e-6;
  if (g.front() < -tol || g.back() > 180.0 + tol) {
    rd.fail(g_lines.front(), "gamma angles must lie in 0..180 (found " + detail::format_number(g.front()) + ".." +
                                 detail::format_number(g.back()) + ")");
  }
  g.front() = std::max(g.front(), 0.0);
  g.back() = std::min(g.back(), 180.0);
  const auto expect_range = [&](double first, double last) {
    if (std::fabs(c.front() - first) > tol || std::fabs(c.back() - last) > tol) {
      rd.fail(c_line(0), "Isym " + std::to_string(isym) + " stores the C planes " + detail::format_number(first) +
                             ".." + detail::format_number(last) + ", but the C angles give " +
                             detail::format_number(c.front()) + ".." + detail::format_number(c.back()));
    }
  };
  if (symmetry == detail::Symmetry::c0_c180) expect_range(0.0, 180.0);
  if (symmetry == detail::Symmetry::c90_c270) expect_range(270.0, 90.0);
  if (symmetry == detail::Symmetry::quadrant) expect_range(0.0, 90.0);
  if (symmetry == detail::Symmetry::none) {
    if (c.front() < -tol || c.back() > 360.0 + tol || c.back() - c.front() > 360.0 + tol) {
      rd.fail(c_line(0), "C angles must lie in 0..360 and span less than a full turn");
    }
  }

  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(stored * ng));
  for (long long i = 0; i < stored * ng; ++i) values.push_back(rd.number("an intensity"));
  detail::clamp_negative_candela(values, p.warnings);
  if (rd.remaining() > 0) {
    const detail::Token& extra = rd.peek();
    p.warnings.push_back("ignored " + std::to_string(rd.remaining()) +
                         " trailing token(s) after the intensities (first: '" + detail::quote_token(extra.text) +
                         "' on line " + std::to_string(extra.line) + ")");
  }
  // cd/klm of the set-1 lamp flux to absolute candela (also for absolute photometry, where the
  // flux field holds the luminaire's own flux).
  const double factor = multiplier * set1_flux / 1000.0;
  for (double& v : values) v *= factor;

  p.n_c = static_cast<int>(stored);
  p.n_gamma = static_cast<int>(ng);
  p.symmetry = detail::symmetry_name(symmetry);
  p.c_range_deg = {c.front(), c.back()};
  p.gamma_range_deg = {g.front(), g.back()};
  p.multiplier = conversion;
  p.lamps = static_cast<int>(std::min<long long>(std::llabs(set1_lamps), 1000000000));
  if (set1_lamps < 0) {
    p.lumens_per_lamp.reset();
    p.rated_lumens.reset();
  } else {
    p.rated_lumens = set1_flux;
    p.lumens_per_lamp = set1_lamps > 0 ? set1_flux / static_cast<double>(set1_lamps) : set1_flux;
  }
  p.luminous_opening_m = {luminous_width_mm / 1000.0, luminous_length_mm / 1000.0, luminous_height_mm / 1000.0,
                          std::array<double, 3>{other_heights_mm[0] / 1000.0, other_heights_mm[1] / 1000.0,
                                                other_heights_mm[2] / 1000.0}};
  if (symmetry == detail::Symmetry::c90_c270) {
    // The expansion takes a c90-c270 table as IES lists it, C90 .. C270. By the symmetry
    // I(180 - C) = I(C), the stored plane C (-90 .. 90) is also the plane 180 - C, so the
    // stored planes in reverse order, placed at 180 - C, are exactly that table (C90 stays at
    // 90, C0 goes to 180, C270 = -90 to 270). The expansion then mirrors them back onto the C0
    // side, where the file measured them.
    std::vector<double> mirrored_c;
    std::vector<double> mirrored_values;
    const std::size_t n_g = g.size();
    for (std::size_t i = c.size(); i-- > 0;) {
      mirrored_c.push_back(180.0 - c_unwrapped[i]);
      mirrored_values.insert(mirrored_values.end(), values.begin() + static_cast<std::ptrdiff_t>(i * n_g),
                             values.begin() + static_cast<std::ptrdiff_t>((i + 1) * n_g));
    }
    detail::expand_type_c(p, mirrored_c, g, mirrored_values, symmetry);
  } else {
    detail::expand_type_c(p, c, g, values, symmetry);
  }

  const double integrated = integrate_flux(p).total_lm;
  detail::check_declared_flux(p, integrated);
  if (p.rated_lumens && lorl_percent > 0.0) {
    const double lor_percent = 100.0 * integrated / *p.rated_lumens;
    if (std::fabs(lor_percent - lorl_percent) > 3.0) {
      p.warnings.push_back("declared LORL " + detail::format_number(lorl_percent) + " % disagrees with the " +
                           detail::format_number(std::round(lor_percent * 10.0) / 10.0) +
                           " % the intensities integrate to");
    }
  }
  return p;
}

}  // namespace luxgrid
