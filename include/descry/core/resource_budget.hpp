// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// A memory budget checked *before* allocating: a request derived from user input (a bin count,
/// a frame count, an image size, a number of points) is turned into bytes with overflow-safe
/// arithmetic and refused with one `ResourceError` naming the request, its size and the budget,
/// instead of growing to gigabytes and ending in a bare `std::bad_alloc`.
///
/// The budget is a value passed to whoever allocates (no global state). The command line builds
/// it from `--max-memory` or the environment variable `DESCRY_MAX_MEMORY` (bytes, with an
/// optional K, M, G or T suffix, powers of 1024); the default is 2 GiB per request.

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <limits>
#include <string>
#include <string_view>

#include "descry/core/error.hpp"

namespace descry {

/// Bytes one request may take, and the checks against it.
struct ResourceBudget {
  /// 2 GiB: far above any descriptor of a 3D-video frame, far below a runaway request.
  static constexpr std::uint64_t default_bytes = std::uint64_t{2} << 30;
  /// Saturating value of `product` and `bytes_of`: larger than any real budget.
  static constexpr std::uint64_t saturated = std::numeric_limits<std::uint64_t>::max();

  std::uint64_t bytes = default_bytes;

  /// `DESCRY_MAX_MEMORY` if set, else the default. \throws InvalidArgument for a malformed value.
  static ResourceBudget from_environment() {
    const char* env = std::getenv("DESCRY_MAX_MEMORY");
    if (!env || !*env) return {};
    return {parse_bytes(env, "DESCRY_MAX_MEMORY")};
  }

  /// "2G", "512M", "1048576", "1.5G" (powers of 1024) to bytes; `what` names the source (a flag
  /// or variable) in the message. \throws InvalidArgument for anything else, zero or negative.
  static std::uint64_t parse_bytes(std::string_view text, std::string_view what) {
    std::string s(text);
    double scale = 1;
    if (!s.empty()) {
      switch (std::toupper(static_cast<unsigned char>(s.back()))) {
        case 'K':
          scale = 1024.0;
          break;
        case 'M':
          scale = 1024.0 * 1024;
          break;
        case 'G':
          scale = 1024.0 * 1024 * 1024;
          break;
        case 'T':
          scale = 1024.0 * 1024 * 1024 * 1024;
          break;
        default:
          break;
      }
      if (scale != 1) s.pop_back();
    }
    char* end = nullptr;
    const double v = s.empty() ? 0.0 : std::strtod(s.c_str(), &end);
    if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v) || v * scale < 1 || v * scale > 1.8e19)
      throw InvalidArgument(std::string(what) + ": '" + std::string(text) +
                            "' is not a memory size (bytes, optionally with K, M, G or T, e.g. 2G)");
    return static_cast<std::uint64_t>(v * scale);
  }

  /// a * b * ..., saturating at `saturated` instead of overflowing.
  static std::uint64_t product(std::initializer_list<std::uint64_t> factors) {
    std::uint64_t p = 1;
    for (const std::uint64_t f : factors) {
      if (f == 0) return 0;
      if (p > saturated / f) return saturated;
      p *= f;
    }
    return p;
  }

  /// Bytes of `count` elements of `element_bytes` each (saturating).
  static std::uint64_t bytes_of(std::uint64_t count, std::uint64_t element_bytes) {
    return product({count, element_bytes});
  }

  /// \throws ResourceError "WHAT needs N bytes (DETAIL), above the budget of B bytes ..." when
  /// `request_bytes` exceeds the budget. `what` names the request in the user's terms, for
  /// example "--bins 400,400,400".
  void require(std::uint64_t request_bytes, std::string_view what) const {
    if (request_bytes <= bytes) return;
    throw ResourceError(std::string(what) + " needs " + human(request_bytes) +
                        ", above the memory budget of " + human(bytes) +
                        " (raise it with --max-memory or DESCRY_MAX_MEMORY)");
  }
  /// `require(bytes_of(count, element_bytes), what)`.
  void require(std::uint64_t count, std::uint64_t element_bytes, std::string_view what) const {
    require(bytes_of(count, element_bytes), what);
  }

  /// "1.5 GiB", "12 MiB", "800 B"; "more than 16 EiB" when saturated.
  static std::string human(std::uint64_t b) {
    if (b == saturated) return "more than 16 EiB";
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    double v = static_cast<double>(b);
    int u = 0;
    while (v >= 1024 && u < 6) {
      v /= 1024;
      ++u;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", v, units[u]);
    return buf;
  }
};

}  // namespace descry
