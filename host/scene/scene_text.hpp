#pragma once
// How scene messages write numbers, counts and JSON pointers. Internal to host/scene.cpp.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace luxgrid::scene_text {

/// Shortest text that reads back as the same double, with ".0" on whole numbers and a plain
/// exponent ("3.0", "0.0001", "1e-5"), so messages quote the value the user wrote.
inline std::string number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  const auto e = s.find('e');
  if (e == std::string::npos) {
    if (s.find('.') == std::string::npos) s += ".0";
    return s;
  }
  // "1e-05" -> "1e-5", "2e+20" -> "2e20"
  const std::string mantissa = s.substr(0, e), exponent = s.substr(e + 1);
  bool negative = false;
  std::size_t i = 0;
  if (i < exponent.size() && (exponent[i] == '+' || exponent[i] == '-')) negative = exponent[i++] == '-';
  while (i + 1 < exponent.size() && exponent[i] == '0') ++i;
  return mantissa + "e" + (negative ? "-" : "") + exponent.substr(i);
}

/// A large count as "2.9e9" (two significant digits); counts below a million in full.
inline std::string count(long double n) {
  if (std::isinf(n)) return "inf";
  if (n < 1e6L) return std::to_string(static_cast<long long>(n));
  int exponent = static_cast<int>(std::floor(std::log10(n)));
  long double mantissa = std::round(n / std::pow(10.0L, exponent) * 10.0L) / 10.0L;
  if (mantissa >= 10.0L) {
    mantissa /= 10.0L;
    ++exponent;
  }
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.1Lfe%d", mantissa, exponent);
  return buf;
}

/// One reference token of a JSON pointer (RFC 6901: "~" -> "~0", "/" -> "~1").
inline std::string pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~') out += "~0";
    else if (c == '/') out += "~1";
    else out += c;
  }
  return out;
}

/// Keeps a message on one printable line: control bytes (and, with `ascii_only`, every byte
/// >= 0x80) become "\xNN". Scene strings are valid UTF-8 (the JSON parser checks), parser
/// diagnostics quoting raw input may not be.
inline std::string one_line(const std::string& text, bool ascii_only = false) {
  std::string out;
  out.reserve(text.size());
  for (unsigned char c : text) {
    if (c < 0x20 || c == 0x7f || (ascii_only && c >= 0x80)) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

}  // namespace luxgrid::scene_text
