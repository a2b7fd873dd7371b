// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Internal helpers of the mesh readers: loading a whole file into memory with clear errors,
/// a line cursor that knows its line number, number parsing that rejects garbage, and the
/// plausibility check that keeps an announced element count from driving an allocation.
/// Not part of the public API.

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry::detail {

/// Largest file the readers accept (a guard against reading a device or a runaway file).
inline constexpr std::uintmax_t max_file_bytes = std::uintmax_t{1} << 34;  // 16 GiB

/// Reads the whole file. \throws IoError for a missing file, a directory, an unreadable file or
/// an empty one.
inline std::string load_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) throw IoError(name, "", "file does not exist");
  if (std::filesystem::is_directory(st)) throw IoError(name, "", "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(name, "", std::string("cannot open file: ") + std::strerror(errno));
  std::string bytes;
  if (std::filesystem::is_regular_file(st)) {
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) {
      if (size > max_file_bytes) throw IoError(name, "", "file is larger than 16 GiB");
      bytes.resize(static_cast<std::size_t>(size));
      in.read(bytes.data(), static_cast<std::streamsize>(size));
      if (static_cast<std::uintmax_t>(in.gcount()) != size)
        throw IoError(name, "", "could not read the whole file");
    }
  } else {
    bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  if (bytes.empty()) throw IoError(name, "", "file is empty");
  return bytes;
}

/// Reads a whole stream into memory. \throws IoError if the stream is empty or fails.
inline std::string load_stream(std::istream& in, const std::string& name) {
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string bytes = std::move(ss).str();
  if (bytes.empty()) throw IoError(name, "", "stream is empty");
  return bytes;
}

/// Lower-cased copy of an ASCII string.
inline std::string to_lower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

/// Splits on whitespace into views of `s` (which must outlive them).
inline void split(std::string_view s, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && is_space(s[i])) ++i;
    const std::size_t b = i;
    while (i < s.size() && !is_space(s[i])) ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
}

/// A printable, shortened form of a token for error messages (binary garbage stays readable).
inline std::string quote(std::string_view tok) {
  std::string out = "'";
  const std::size_t n = std::min<std::size_t>(tok.size(), 32);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(tok[i]);
    if (c >= 32 && c < 127) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (tok.size() > n) out += "...";
  return out + "'";
}

/// True if a decimal number that std::from_chars found out of range is too small (underflow)
/// rather than too large: the sign of its decimal exponent decides (the position of the first
/// non-zero digit relative to the point, plus the written exponent). `tok` is a complete
/// decimal literal (from_chars accepted all of it), with an optional leading '-'.
inline bool decimal_underflows(std::string_view tok) {
  if (!tok.empty() && tok.front() == '-') tok.remove_prefix(1);
  const std::size_t e = tok.find_first_of("eE");
  const std::string_view mant = tok.substr(0, e);
  const std::size_t point = std::min(mant.find('.'), mant.size());
  const std::size_t first = mant.find_first_not_of("0.");
  if (first == std::string_view::npos) return true;  // all zeros (from_chars does not flag these)
  // Decimal exponent of the leading digit, as a 64-bit value; the written exponent is clamped
  // (any exponent beyond +-10^15 decides the sign alone).
  std::int64_t exp10 = first < point ? static_cast<std::int64_t>(point - first) - 1
                                     : -static_cast<std::int64_t>(first - point);
  if (e != std::string_view::npos) {
    std::string_view ex = tok.substr(e + 1);
    bool negative = false;
    if (!ex.empty() && (ex.front() == '-' || ex.front() == '+')) {
      negative = ex.front() == '-';
      ex.remove_prefix(1);
    }
    std::int64_t x = 0;
    for (const char c : ex) x = std::min<std::int64_t>(x * 10 + (c - '0'), std::int64_t{1} << 50);
    exp10 += negative ? -x : x;
  }
  return exp10 < 0;
}

/// Parses a whole token as a floating-point number (leading '+' allowed). Returns nullopt for
/// anything else; NaN/Inf spellings parse and must be rejected by the caller with its context.
/// A magnitude beyond the largest double gives +-infinity (so the caller reports it as not
/// finite); one below the smallest subnormal (1e-400) is a valid number whose nearest double is
/// zero, and gives +-0.0, what a correctly rounded conversion returns.
inline std::optional<double> parse_double(std::string_view tok) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return std::nullopt;
  double v = 0;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (r.ptr != tok.data() + tok.size()) return std::nullopt;
  if (r.ec == std::errc::result_out_of_range) {
    const bool negative = tok.front() == '-';
    if (decimal_underflows(tok)) return negative ? -0.0 : 0.0;
    return negative ? -std::numeric_limits<double>::infinity() : std::numeric_limits<double>::infinity();
  }
  if (r.ec != std::errc()) return std::nullopt;
  return v;
}

/// What is wrong with a coordinate token that parsed to a non-finite value, for messages:
/// "a non-finite coordinate 'nan'" or "a coordinate '1e400' beyond the range of a double (+-1.8e308)".
inline std::string nonfinite_coordinate(std::string_view tok) {
  const std::string low = [&] {
    std::string l(tok);
    for (char& c : l)
      if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return l;
  }();
  if (low.find("inf") != std::string::npos || low.find("nan") != std::string::npos)
    return "a non-finite coordinate " + quote(tok);
  return "a coordinate " + quote(tok) + " beyond the range of a double (+-1.8e308)";
}

/// Parses a whole token as a signed 64-bit integer (leading '+' allowed).
inline std::optional<std::int64_t> parse_int(std::string_view tok) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return std::nullopt;
  std::int64_t v = 0;
  const auto r = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (r.ec != std::errc() || r.ptr != tok.data() + tok.size()) return std::nullopt;
  return v;
}

/// Cursor over text lines with 1-based line numbers; `#` starts a comment to the end of line.
class LineCursor {
 public:
  explicit LineCursor(std::string_view text, std::size_t start = 0, Index first_line = 1)
      : text_(text), pos_(start), next_line_(first_line) {}

  /// Next line with content (comment stripped, trimmed); false at end of input.
  bool next(std::string_view& line) {
    while (pos_ < text_.size()) {
      std::size_t e = text_.find('\n', pos_);
      if (e == std::string_view::npos) e = text_.size();
      std::string_view l = text_.substr(pos_, e - pos_);
      pos_ = e + 1;
      line_ = next_line_++;
      if (const auto h = l.find('#'); h != std::string_view::npos) l = l.substr(0, h);
      l = trim(l);
      if (!l.empty()) {
        line = l;
        return true;
      }
    }
    line_ = next_line_;
    return false;
  }
  /// Line number of the line last returned (or one past the end after `next` failed).
  std::int64_t line() const { return line_; }
  std::string where() const { return "line " + std::to_string(line_); }
  std::size_t remaining_bytes() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::int64_t next_line_;
  std::int64_t line_ = 0;
};

/// Throws unless `count` elements of at least `min_bytes` each fit in the `available` bytes that
/// follow, and in an Index. Called before any allocation sized by a count read from a file, so
/// what a reader allocates is bounded by a small multiple of the file size.
inline void check_count(const std::string& file, const std::string& where, const char* what,
                        std::int64_t count, std::uint64_t min_bytes, std::uint64_t available) {
  if (count < 0)
    throw IoError(file, where, std::string("negative ") + what + " count " + std::to_string(count));
  if (count > std::numeric_limits<Index>::max())
    throw IoError(file, where,
                  std::string("header announces ") + std::to_string(count) + " " + what +
                      ", more than descry's index type supports");
  // +1: the last element of a text file may lack its trailing newline.
  if (static_cast<std::uint64_t>(count) > (available + 1) / std::max<std::uint64_t>(min_bytes, 1))
    throw IoError(file, where,
                  std::string("header announces ") + std::to_string(count) + " " + what + " but only " +
                      std::to_string(available) + " bytes follow (file truncated or count wrong)");
}

/// The triangles a polygon reader collected (corner indices, three per triangle) as a #F x 3
/// face matrix. \throws IoError (file `file`) when there are more than an Index can count.
inline FaceMatrix triangle_faces(const std::vector<Index>& tris, const std::string& file) {
  const std::size_t nt = tris.size() / 3;
  if (nt > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
    throw IoError(file, "", "too many triangles after triangulation");
  FaceMatrix F(static_cast<Index>(nt), 3);
  for (std::size_t t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) F(static_cast<Index>(t), k) = tris[3 * t + static_cast<std::size_t>(k)];
  return F;
}

}  // namespace descry::detail
