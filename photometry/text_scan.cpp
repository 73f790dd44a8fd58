#include "photometry/text_scan.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace luxgrid::detail {

namespace {
constexpr char kCtrlZ = '\x1a';

bool is_blank(char c) {
  return c != kCtrlZ && static_cast<unsigned char>(c) <= 0x20;
}

char lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }
}  // namespace

std::vector<TextLine> split_lines(std::string_view bytes) {
  if (bytes.size() >= 3 && bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
  std::vector<TextLine> lines;
  std::size_t start = 0;
  int number = 1;
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    const char c = bytes[i];
    if (c == '\n' || c == '\r') {
      lines.push_back({bytes.substr(start, i - start), number++});
      if (c == '\r' && i + 1 < bytes.size() && bytes[i + 1] == '\n') ++i;
      start = i + 1;
    }
  }
  if (start < bytes.size()) lines.push_back({bytes.substr(start), number});
  return lines;
}

std::vector<Token> tokenize(const std::vector<TextLine>& lines, std::size_t first_line_index,
                            bool comma_separates) {
  std::vector<Token> tokens;
  for (std::size_t li = first_line_index; li < lines.size(); ++li) {
    const std::string_view text = lines[li].text;
    std::size_t i = 0;
    while (i < text.size()) {
      const char c = text[i];
      if (is_blank(c) || (comma_separates && c == ',')) {
        ++i;
        continue;
      }
      if (c == kCtrlZ) {
        tokens.push_back({text.substr(i, 1), lines[li].number});
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < text.size() && !is_blank(text[j]) && text[j] != kCtrlZ &&
             !(comma_separates && text[j] == ',')) {
        ++j;
      }
      tokens.push_back({text.substr(i, j - i), lines[li].number});
      i = j;
    }
  }
  return tokens;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (is_blank(s.front()) || s.front() == kCtrlZ)) s.remove_prefix(1);
  while (!s.empty() && (is_blank(s.back()) || s.back() == kCtrlZ)) s.remove_suffix(1);
  return s;
}

bool starts_with_nocase(std::string_view s, std::string_view prefix) {
  if (s.size() < prefix.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i) {
    if (lower(s[i]) != lower(prefix[i])) return false;
  }
  return true;
}

bool equals_nocase(std::string_view a, std::string_view b) {
  return a.size() == b.size() && starts_with_nocase(a, b);
}

bool parse_number(std::string_view token, double& value, bool decimal_comma, bool& finite) {
  finite = true;
  if (token.empty() || token.size() > 64) return false;
  char buffer[72];
  std::size_t n = 0;
  std::size_t i = 0;
  if (token[0] == '+') i = 1;
  for (; i < token.size(); ++i) {
    char c = token[i];
    if (decimal_comma && c == ',') c = '.';
    buffer[n++] = c;
  }
  if (n == 0) return false;
  // from_chars also accepts "nan" and "inf"; they are numbers, but not finite ones.
  const auto result = std::from_chars(buffer, buffer + n, value, std::chars_format::general);
  if (result.ec == std::errc::result_out_of_range) {
    finite = false;
    return true;
  }
  if (result.ec != std::errc() || result.ptr != buffer + n) return false;
  finite = std::isfinite(value);
  return true;
}

std::string quote_token(std::string_view token) {
  std::string out;
  const std::size_t limit = 40;
  for (std::size_t i = 0; i < token.size() && i < limit; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", static_cast<unsigned>(c));
      out += hex;
    } else {
      out += static_cast<char>(c);
    }
  }
  if (token.size() > limit) out += "...";
  return out;
}

std::string format_number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

std::string to_valid_utf8(std::string_view bytes) {
  std::string out;
  out.reserve(bytes.size());
  std::size_t i = 0;
  while (i < bytes.size()) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    std::size_t len = 0;
    unsigned min_code = 0;
    if (c < 0x80) {
      out += static_cast<char>(c);
      ++i;
      continue;
    }
    if ((c & 0xE0) == 0xC0) {
      len = 2;
      min_code = 0x80;
    } else if ((c & 0xF0) == 0xE0) {
      len = 3;
      min_code = 0x800;
    } else if ((c & 0xF8) == 0xF0) {
      len = 4;
      min_code = 0x10000;
    }
    bool valid = len > 0 && i + len <= bytes.size();
    unsigned code = 0;
    if (valid) {
      code = c & (0x7F >> len);
      for (std::size_t k = 1; k < len; ++k) {
        const auto cc = static_cast<unsigned char>(bytes[i + k]);
        if ((cc & 0xC0) != 0x80) {
          valid = false;
          break;
        }
        code = (code << 6) | (cc & 0x3F);
      }
      valid = valid && code >= min_code && code <= 0x10FFFF && !(code >= 0xD800 && code <= 0xDFFF);
    }
    if (valid) {
      out.append(bytes.substr(i, len));
      i += len;
    } else {
      // Latin-1: byte 0x80..0xFF is code point U+0080..U+00FF.
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
      ++i;
    }
  }
  return out;
}

int NumberReader::line() const {
  if (pos_ < tokens_.size()) return tokens_[pos_].line;
  return last_line();
}

int NumberReader::last_line() const {
  return tokens_.empty() ? fallback_line_ : tokens_.back().line;
}

void NumberReader::fail(int line, const std::string& message) const {
  throw_input_error(FileLocation{file_, line}, message);
}

double NumberReader::number(const std::string& what) {
  if (pos_ >= tokens_.size()) fail(last_line(), "the data end before " + what);
  const Token& token = tokens_[pos_];
  double value = 0.0;
  bool finite = true;
  if (!parse_number(token.text, value, decimal_comma_, finite)) {
    fail(token.line, "expected a number for " + what + ", found '" + quote_token(token.text) + "'");
  }
  if (!finite) fail(token.line, what + " is not a finite number ('" + quote_token(token.text) + "')");
  ++pos_;
  return value;
}

long long NumberReader::integer(const std::string& what) {
  const int at = line();
  const double value = number(what);
  if (value != std::floor(value) || std::fabs(value) > 4e18) {
    fail(at, what + " must be a whole number, found " + quote_token(tokens_[pos_ - 1].text));
  }
  return static_cast<long long>(value);
}

}  // namespace luxgrid::detail
