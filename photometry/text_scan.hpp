#pragma once
/// \file text_scan.hpp
/// Line splitting, tokenising and number parsing shared by the IES and EULUMDAT readers.
/// Every token keeps the 1-based line it came from, so that each message can say where.

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "luxgrid/error.hpp"

namespace luxgrid::detail {

/// Largest photometric file accepted (a real file is below 1 MB; this bounds the token vector).
constexpr std::size_t kMaxPhotometryFileBytes = std::size_t{64} << 20;

struct TextLine {
  std::string_view text;  ///< without the line terminator
  int number = 0;         ///< 1-based
};

/// Splits on LF, CRLF or a lone CR; drops a leading UTF-8 byte-order mark.
std::vector<TextLine> split_lines(std::string_view bytes);

struct Token {
  std::string_view text;
  int line = 0;
};

/// Tokens of lines[first_line_index..]: separated by blanks (any byte <= 0x20 except 0x1A) and,
/// when `comma_separates`, by commas. A Ctrl-Z byte (0x1A, the DOS end-of-file mark) is a token
/// of its own, so that a reader can report it as trailing data.
std::vector<Token> tokenize(const std::vector<TextLine>& lines, std::size_t first_line_index,
                            bool comma_separates);

/// Trims blanks (and Ctrl-Z) at both ends.
std::string_view trim(std::string_view s);

/// True when `s` starts with `prefix`, ignoring ASCII case.
bool starts_with_nocase(std::string_view s, std::string_view prefix);
bool equals_nocase(std::string_view a, std::string_view b);

/// Parses a whole token as a finite decimal number ("+1.5", ".95", "1e3"); when
/// `decimal_comma`, a single ',' counts as the decimal point (EULUMDAT files from Europe).
/// Returns false when the token is not a number; `finite` is set false for NaN/inf.
bool parse_number(std::string_view token, double& value, bool decimal_comma, bool& finite);

/// A token for a message: at most 40 bytes, control bytes shown as \xNN.
std::string quote_token(std::string_view token);

/// A number for a message: up to 10 significant digits, no trailing zeros ("92.5", "2e+09").
std::string format_number(double value);

/// Makes a byte string valid UTF-8: valid sequences are kept, every other byte is read as
/// Latin-1 (so CP1252/Latin-1 text shows as intended and Shift-JIS at least stays printable).
std::string to_valid_utf8(std::string_view bytes);

/// Reads number tokens in order; every failure names the token's line.
class NumberReader {
 public:
  NumberReader(const std::vector<Token>& tokens, std::string file_name, int fallback_line,
               bool decimal_comma)
      : tokens_(tokens), file_(std::move(file_name)), fallback_line_(fallback_line),
        decimal_comma_(decimal_comma) {}

  std::size_t remaining() const { return tokens_.size() - pos_; }
  std::size_t position() const { return pos_; }
  /// Line of the next token, or of the last token when none is left.
  int line() const;
  /// Line of the last token of the data (where a truncated file ends).
  int last_line() const;
  /// Reads one number; `what` names it in messages ("the number of lamps").
  double number(const std::string& what);
  /// Reads an integer-valued number.
  long long integer(const std::string& what);
  const Token& peek() const { return tokens_[pos_]; }
  [[noreturn]] void fail(int line, const std::string& message) const;
  const std::string& file() const { return file_; }

 private:
  const std::vector<Token>& tokens_;
  std::string file_;
  int fallback_line_;
  bool decimal_comma_;
  std::size_t pos_ = 0;
};

}  // namespace luxgrid::detail
