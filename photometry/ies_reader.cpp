// IES LM-63 reader (1986, 1991, 1995, 2002, 2019). The format notes are in docs/photometry.md.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "photometry/model_build.hpp"
#include "photometry/text_scan.hpp"

namespace luxgrid {

namespace {
using detail::NumberReader;
using detail::TextLine;

struct IesVersion {
  std::string format;
  bool is_2019 = false;
};

/// Reads the version line; false when the first line is not one (then the file is LM-63-1986).
bool read_version_line(std::string_view first, IesVersion& version, std::vector<std::string>& warnings) {
  if (!detail::starts_with_nocase(first, "IES")) return false;
  if (detail::starts_with_nocase(first, "TILT")) return false;
  const std::size_t lm = [&] {
    for (std::size_t i = 0; i + 6 <= first.size(); ++i) {
      if (detail::starts_with_nocase(first.substr(i), "LM-63-")) return i;
    }
    return std::string_view::npos;
  }();
  if (lm == std::string_view::npos) {
    // "IESNA91", "IESNA94" and other short forms: the 1991 layout.
    if (!detail::starts_with_nocase(first, "IESNA")) return false;
    version.format = "IES LM-63-1991";
    return true;
  }
  const std::string_view year = first.substr(lm + 6, 4);
  if (year == "1991") {
    version.format = "IES LM-63-1991";
  } else if (year == "1995") {
    version.format = "IES LM-63-1995";
  } else if (year == "2002") {
    version.format = "IES LM-63-2002";
  } else if (year == "2019") {
    version.format = "IES LM-63-2019";
    version.is_2019 = true;
  } else {
    version.format = "IES LM-63-2002";
    warnings.push_back("unknown version line '" + detail::quote_token(first) +
                       "'; read as LM-63-2002");
  }
  return true;
}

/// True when `t` is the TILT line; sets `value` to what follows '='.
bool tilt_line(std::string_view t, std::string_view& value) {
  if (!detail::starts_with_nocase(t, "TILT")) return false;
  std::string_view rest = t.substr(4);
  while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
  if (rest.empty() || rest.front() != '=') return false;
  value = detail::trim(rest.substr(1));
  return true;
}

/// Reads a tilt block (lamp-to-luminaire geometry, count, angles, factors) and returns the
/// factor at the as-measured tilt angle 0, interpolated linearly in the table.
double read_tilt_factor(NumberReader& rd, std::vector<std::string>& warnings) {
  const int geometry_line = rd.line();
  const long long geometry = rd.integer("the lamp-to-luminaire geometry");
  if (geometry < 1 || geometry > 3) {
    warnings.push_back("lamp-to-luminaire geometry " + std::to_string(geometry) +
                       " on line " + std::to_string(geometry_line) + " is not 1, 2 or 3");
  }
  const int count_line = rd.line();
  const long long count = rd.integer("the number of tilt angles");
  if (count < 1 || count > 10000) {
    rd.fail(count_line, "the number of tilt angles must be 1..10000, found " + std::to_string(count));
  }
  if (static_cast<long long>(rd.remaining()) < 2 * count) {
    rd.fail(rd.last_line(), "expected " + std::to_string(2 * count) + " tilt angles and factors, found " +
                                std::to_string(rd.remaining()));
  }
  std::vector<double> angles;
  std::vector<int> lines;
  for (long long i = 0; i < count; ++i) {
    lines.push_back(rd.line());
    angles.push_back(rd.number("a tilt angle"));
  }
  detail::require_ascending(angles, "tilt angles", rd.file(), [&](std::size_t i) { return lines[i]; });
  std::vector<double> factors;
  for (long long i = 0; i < count; ++i) {
    const int at = rd.line();
    const double f = rd.number("a tilt factor");
    if (f < 0.0) rd.fail(at, "tilt factor " + detail::format_number(f) + " is negative");
    factors.push_back(f);
  }
  if (0.0 <= angles.front()) return factors.front();
  if (0.0 >= angles.back()) return factors.back();
  for (std::size_t i = 1; i < angles.size(); ++i) {
    if (angles[i] >= 0.0) {
      const double t = (0.0 - angles[i - 1]) / (angles[i] - angles[i - 1]);
      return factors[i - 1] + t * (factors[i] - factors[i - 1]);
    }
  }
  return factors.back();
}

std::string read_whole_file(const std::filesystem::path& path, bool& ok) {
  std::ifstream in(path, std::ios::binary);
  ok = static_cast<bool>(in);
  if (!ok) return {};
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}
}  // namespace

Photometry parse_ies(std::string_view bytes, const std::string& file_name, const std::string& base_dir) {
  if (bytes.size() > detail::kMaxPhotometryFileBytes) {
    throw_input_error(FileLocation{file_name, 0}, "file is larger than 64 MiB; not a photometric file");
  }
  const std::vector<TextLine> lines = detail::split_lines(bytes);
  Photometry p;
  p.file = file_name;

  IesVersion version{"IES LM-63-1986", false};
  std::size_t li = 0;
  if (!lines.empty() && read_version_line(detail::trim(lines[0].text), version, p.warnings)) li = 1;
  p.format = version.format;

  // Header: keyword lines "[KEY] value" ([MORE] continues the previous one) and, in 1986 files
  // or from sloppy writers, free text; all up to the TILT= line.
  std::string_view tilt_value;
  int tilt_line_number = 0;
  for (; li < lines.size(); ++li) {
    const std::string_view t = detail::trim(lines[li].text);
    if (tilt_line(t, tilt_value)) {
      tilt_line_number = lines[li].number;
      break;
    }
    if (!t.empty() && t.front() == '[') {
      const std::size_t close = t.find(']');
      if (close != std::string_view::npos) {
        const std::string key(t.substr(1, close - 1));
        const std::string value(detail::trim(t.substr(close + 1)));
        if (key == "MORE" && !p.keywords.empty()) {
          p.keywords.back().second += (p.keywords.back().second.empty() ? "" : " ") + value;
        } else {
          p.keywords.emplace_back(key, value);
        }
      }
    }
  }
  if (tilt_line_number == 0) {
    throw_input_error(FileLocation{file_name, lines.empty() ? 1 : lines.back().number},
                      "no TILT= line; an IES LM-63 file has one before its numeric data");
  }

  const std::vector<detail::Token> tokens = detail::tokenize(lines, li + 1, true);
  NumberReader rd(tokens, file_name, tilt_line_number, false);

  double tilt_factor = 1.0;
  if (detail::equals_nocase(tilt_value, "NONE") || tilt_value.empty()) {
    p.tilt = "NONE";
    if (tilt_value.empty()) p.warnings.push_back("empty TILT= line read as TILT=NONE");
  } else if (detail::equals_nocase(tilt_value, "INCLUDE")) {
    p.tilt = "INCLUDE";
    tilt_factor = read_tilt_factor(rd, p.warnings);
  } else {
    p.tilt = std::string(tilt_value);
    std::filesystem::path tilt_path(p.tilt);
    if (tilt_path.is_relative() && !base_dir.empty()) tilt_path = std::filesystem::path(base_dir) / tilt_path;
    bool ok = false;
    std::error_code ec;
    const bool regular = std::filesystem::is_regular_file(tilt_path, ec);
    if (regular && std::filesystem::file_size(tilt_path, ec) > detail::kMaxPhotometryFileBytes) {
      throw_input_error(FileLocation{file_name, tilt_line_number}, "TILT file is larger than 64 MiB");
    }
    const std::string tilt_bytes = regular ? read_whole_file(tilt_path, ok) : "";
    if (!ok) {
      throw_input_error(FileLocation{file_name, tilt_line_number},
                        "TILT file '" + detail::to_valid_utf8(p.tilt) + "' not found (looked for " +
                            detail::to_valid_utf8(tilt_path.string()) + ")");
    }
    const std::vector<TextLine> tilt_lines = detail::split_lines(tilt_bytes);
    const std::vector<detail::Token> tilt_tokens = detail::tokenize(tilt_lines, 0, true);
    NumberReader tilt_rd(tilt_tokens, tilt_path.string(), 1, false);
    tilt_factor = read_tilt_factor(tilt_rd, p.warnings);
  }

  // The 13 luminaire parameters: 10 on the first line, 3 on the second (in practice split anyhow).
  if (rd.remaining() < 13) {
    rd.fail(rd.last_line(), "expected 13 luminaire parameters after the TILT data (lamps, lumens, "
                            "multiplier, angle counts, type, units, opening, ballast factors, watts), found " +
                                std::to_string(rd.remaining()));
  }
  const long long n_lamps = rd.integer("the number of lamps");
  const int lumens_line = rd.line();
  const double lumens = rd.number("the lumens per lamp");
  const int multiplier_line = rd.line();
  const double multiplier = rd.number("the candela multiplier");
  const int n_v_line = rd.line();
  const long long n_v = rd.integer("the number of vertical angles");
  const int n_h_line = rd.line();
  const long long n_h = rd.integer("the number of horizontal angles");
  const int type_line = rd.line();
  const long long type = rd.integer("the photometric type");
  const int units_line = rd.line();
  const long long units = rd.integer("the units type");
  const double width = rd.number("the luminous width");
  const double length = rd.number("the luminous length");
  const double height = rd.number("the luminous height");
  const int ballast_line = rd.line();
  const double ballast = rd.number("the ballast factor");
  const int second_line = rd.line();
  const double second = rd.number(version.is_2019 ? "the file generation type"
                                                  : "the ballast-lamp photometric factor");
  rd.number("the input watts");

  if (n_v < 2 || n_v > detail::kMaxAnglesPerAxis) {
    rd.fail(n_v_line, "the number of vertical angles must be 2.." + std::to_string(detail::kMaxAnglesPerAxis) +
                          ", found " + std::to_string(n_v));
  }
  if (n_h < 1 || n_h > detail::kMaxAnglesPerAxis) {
    rd.fail(n_h_line, "the number of horizontal angles must be 1.." + std::to_string(detail::kMaxAnglesPerAxis) +
                          ", found " + std::to_string(n_h));
  }
  if (n_v * n_h > detail::kMaxTableValues) {
    rd.fail(n_v_line, std::to_string(n_v) + " x " + std::to_string(n_h) +
                          " candela values are more than the " + std::to_string(detail::kMaxTableValues) +
                          " accepted");
  }
  if (type < 1 || type > 3) {
    rd.fail(type_line, "the photometric type must be 1 (C), 2 (B) or 3 (A), found " + std::to_string(type));
  }
  if (units != 1 && units != 2) {
    rd.fail(units_line, "the units type must be 1 (feet) or 2 (meters), found " + std::to_string(units));
  }
  if (!(multiplier > 0.0)) {
    rd.fail(multiplier_line, "the candela multiplier must be positive, found " + detail::format_number(multiplier));
  }
  if (!(ballast > 0.0)) {
    rd.fail(ballast_line, "the ballast factor must be positive, found " + detail::format_number(ballast));
  }
  double ballast_lamp_factor = 1.0;
  if (!version.is_2019) {
    if (!(second > 0.0)) {
      rd.fail(second_line, "the ballast-lamp photometric factor must be positive, found " +
                               detail::format_number(second));
    }
    ballast_lamp_factor = second;
  }

  // Validate the declared counts against the data actually present before allocating.
  const long long n_values = n_v * n_h;
  const long long available = static_cast<long long>(rd.remaining());
  if (available < n_v + n_h + n_values) {
    std::string what;
    if (available < n_v) {
      what = "expected " + std::to_string(n_v) + " vertical angles, found " + std::to_string(available);
    } else if (available < n_v + n_h) {
      what = "expected " + std::to_string(n_h) + " horizontal angles, found " + std::to_string(available - n_v);
    } else {
      what = "expected " + std::to_string(n_values) + " candela values (" + std::to_string(n_h) + " x " +
             std::to_string(n_v) + "), found " + std::to_string(available - n_v - n_h);
    }
    rd.fail(rd.last_line(), what + "; the data end here");
  }

  const char photometric_type = type == 1 ? 'C' : (type == 2 ? 'B' : 'A');
  std::vector<double> v_angles;
  std::vector<double> h_angles;
  std::vector<int> v_lines;
  std::vector<int> h_lines;
  v_angles.reserve(static_cast<std::size_t>(n_v));
  h_angles.reserve(static_cast<std::size_t>(n_h));
  for (long long i = 0; i < n_v; ++i) {
    v_lines.push_back(rd.line());
    v_angles.push_back(rd.number("a vertical angle"));
  }
  for (long long i = 0; i < n_h; ++i) {
    h_lines.push_back(rd.line());
    h_angles.push_back(rd.number("a horizontal angle"));
  }
  detail::require_ascending(v_angles, "vertical angles", file_name, [&](std::size_t i) { return v_lines[i]; });
  detail::require_ascending(h_angles, "horizontal angles", file_name, [&](std::size_t i) { return h_lines[i]; });

  const double tol = 1e-6;
  detail::Symmetry symmetry = detail::Symmetry::none;
  if (photometric_type == 'C') {
    if (v_angles.front() < -tol || v_angles.back() > 180.0 + tol) {
      rd.fail(v_angles.front() < -tol ? v_lines.front() : v_lines.back(),
              "vertical angles must lie in 0..180 for photometric type C (found " +
                  detail::format_number(v_angles.front()) + ".." + detail::format_number(v_angles.back()) + ")");
    }
    v_angles.front() = std::max(v_angles.front(), 0.0);
    v_angles.back() = std::min(v_angles.back(), 180.0);
    std::string why;
    if (!detail::infer_c_symmetry(h_angles, symmetry, why)) rd.fail(h_lines.front(), why);
  } else {
    if (h_angles.front() < -90.0 - tol || h_angles.back() > 90.0 + tol) {
      rd.fail(h_lines.front(), std::string("horizontal angles (the latitude) must lie in -90..90 for photometric type ") +
                                   photometric_type);
    }
    if (v_angles.front() < -180.0 - tol || v_angles.back() > 180.0 + tol) {
      rd.fail(v_lines.front(), std::string("vertical angles must lie in -180..180 for photometric type ") +
                                   photometric_type);
    }
    if (n_h == 1) {
      rd.fail(h_lines.front(), std::string("photometric type ") + photometric_type +
                                   " needs at least two horizontal angles");
    }
  }

  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(n_values));
  for (long long i = 0; i < n_values; ++i) values.push_back(rd.number("a candela value"));
  detail::clamp_negative_candela(values, p.warnings);

  if (rd.remaining() > 0) {
    const detail::Token& extra = rd.peek();
    const std::string first = extra.text == "\x1a" ? std::string("a Ctrl-Z (DOS end-of-file) byte")
                                                   : "'" + detail::quote_token(extra.text) + "'";
    p.warnings.push_back("ignored " + std::to_string(rd.remaining()) +
                         " trailing token(s) after the candela data (first: " + first + " on line " +
                         std::to_string(extra.line) + ")");
  }

  const double factor = multiplier * ballast * ballast_lamp_factor * tilt_factor;
  for (double& v : values) v *= factor;

  p.photometric_type = photometric_type;
  p.n_c = static_cast<int>(n_h);
  p.n_gamma = static_cast<int>(n_v);
  p.c_range_deg = {h_angles.front(), h_angles.back()};
  p.gamma_range_deg = {v_angles.front(), v_angles.back()};
  p.multiplier = multiplier;
  p.ballast_factor = ballast * ballast_lamp_factor;
  p.lamps = static_cast<int>(std::min<long long>(std::llabs(n_lamps), 1000000000));
  if (lumens == -1.0 || lumens <= 0.0 || p.lamps == 0) {
    if (lumens != -1.0) {
      p.warnings.push_back(lumens <= 0.0
                               ? "lumens per lamp " + detail::format_number(lumens) + " on line " +
                                     std::to_string(lumens_line) + " read as absolute photometry (-1)"
                               : "number of lamps is 0; read as absolute photometry");
    }
    p.lumens_per_lamp.reset();
    p.rated_lumens.reset();
  } else {
    p.lumens_per_lamp = lumens;
    p.rated_lumens = lumens * p.lamps;
  }
  const double to_metres = units == 1 ? 0.3048 : 1.0;
  p.luminous_opening_m = {width * to_metres, length * to_metres, height * to_metres, std::nullopt};

  if (photometric_type == 'C') {
    p.symmetry = detail::symmetry_name(symmetry);
    detail::expand_type_c(p, h_angles, v_angles, values, symmetry);
  } else {
    p.symmetry = detail::symmetry_name(detail::convert_type_ab(p, photometric_type, h_angles, v_angles, values));
  }

  const double integrated = integrate_flux(p).total_lm;
  detail::check_declared_flux(p, integrated);
  if (!p.rated_lumens) {
    for (const auto& [key, value] : p.keywords) {
      if (key != "_ABSOLUTELUMENS") continue;
      double declared = 0.0;
      bool finite = true;
      if (detail::parse_number(detail::trim(value), declared, false, finite) && finite && declared > 0.0 &&
          std::fabs(integrated - declared) > 0.03 * declared) {
        p.warnings.push_back("[_ABSOLUTELUMENS] " + detail::format_number(declared) +
                             " lm disagrees with the " + detail::format_number(std::round(integrated)) +
                             " lm the candela data integrate to");
      }
    }
  }
  return p;
}

}  // namespace luxgrid
