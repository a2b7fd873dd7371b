// SPDX-License-Identifier: MPL-2.0
#pragma once
// Shared helpers of the descry subcommands. Everything a subcommand takes from or gives to the
// user goes through here:
//   * numbers: every numeric flag is registered with `add_number` (a CLI11 validator) and every
//     numeric list or text-typed number is parsed with `parse_number` / `parse_list`, one parser
//     with one set of messages ("--cell: '0' is out of range (must be > 0)"), refusing NaN, inf,
//     hexadecimal, empty and non-integral values and anything outside the option's range;
//   * memory: `budget()` is the request budget (--max-memory, else DESCRY_MAX_MEMORY, else 2 GiB)
//     every size derived from arguments is checked against before it is allocated;
//   * output: `print_json` and `check_finite` refuse any NaN or inf result (NumericalError naming
//     its JSON key) before anything is printed, and `write_output` writes a file through
//     descry::AtomicFile (a temporary renamed on success);
//   * progress: `ProgressBar` (stderr, only on a terminal) and `ProgressTicker` for work whose
//     steps cannot be counted from outside.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <descry/core/atomic_file.hpp>
#include <descry/core/error.hpp>
#include <descry/core/format.hpp>
#include <descry/core/resource_budget.hpp>
#include <descry/core/types.hpp>
#include <descry/core/version.hpp>
#include <filesystem>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

namespace descry::cli {

using json = nlohmann::json;

// ---------------------------------------------------------------------------------------------
// Results: nothing non-finite is ever printed.

namespace detail {
inline void find_non_finite(const json& j, const std::string& path, std::string& first) {
  if (!first.empty()) return;
  if (j.is_number_float()) {
    if (!std::isfinite(j.get<double>())) first = path.empty() ? "(value)" : path;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end() && first.empty(); ++it)
      find_non_finite(it.value(), path.empty() ? it.key() : path + "." + it.key(), first);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size() && first.empty(); ++i)
      find_non_finite(j[i], path + "[" + std::to_string(i) + "]", first);
  }
}
}  // namespace detail

/// \throws NumericalError naming the first key of `j` whose number is NaN or infinite (nlohmann
/// would print it as null, a stream as nan or inf). Call before printing any result, in text or
/// JSON, so that exit status 0 always comes with finite numbers.
inline void check_finite(const json& j) {
  std::string first;
  detail::find_non_finite(j, "", first);
  if (!first.empty())
    throw NumericalError(
        "the result '" + first +
        "' is not a finite number (the input is too extreme for double precision, or degenerate)");
}

/// A single result value checked as `check_finite` does; returns it.
inline double finite(double v, const std::string& what) {
  if (!std::isfinite(v))
    throw NumericalError(
        "the result '" + what +
        "' is not a finite number (the input is too extreme for double precision, or degenerate)");
  return v;
}

/// Prints `j` on stdout, pretty enough to read, compact enough to parse line by line.
/// \throws NumericalError (nothing printed) if any number of `j` is NaN or infinite.
inline void print_json(const json& j) {
  check_finite(j);
  std::cout << j.dump(2) << "\n";
}

// ---------------------------------------------------------------------------------------------
// Numbers: one parser, one set of messages, for every numeric flag and list.

/// The allowed values of a number: [lo, hi] with open ends where marked; `integer` is set by the
/// integer overloads. Build with the helpers below: positive(), non_negative(), at_least(1), ...
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  /// Refines the upper end: `at_least(1).at_most(4096)`.
  Range at_most(double v) const {
    Range r = *this;
    r.hi = v;
    r.hi_open = false;
    return r;
  }
  Range below(double v) const {
    Range r = *this;
    r.hi = v;
    r.hi_open = true;
    return r;
  }
};
inline Range any_number() { return {}; }
inline Range at_least(double v) { return {v, std::numeric_limits<double>::infinity(), false, false}; }
inline Range above(double v) { return {v, std::numeric_limits<double>::infinity(), true, false}; }
inline Range positive() { return above(0); }
inline Range non_negative() { return at_least(0); }
inline Range between(double lo, double hi) { return {lo, hi, false, false}; }

namespace detail {
/// "200", "1e-09", "2147483647": integers exactly, the rest as %g.
inline std::string show(double v) {
  if (std::abs(v) < 1e15 && v == std::floor(v)) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", v);
    return buf;
  }
  return format_number(v);
}
inline std::string describe(const Range& r) {
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  if (lo && hi)
    return std::string("in ") + (r.lo_open ? "(" : "[") + show(r.lo) + ", " + show(r.hi) +
           (r.hi_open ? ")" : "]");
  if (lo) return std::string(r.lo_open ? "> " : ">= ") + show(r.lo);
  if (hi) return std::string(r.hi_open ? "< " : "<= ") + show(r.hi);
  return "finite";
}
inline bool inside(double v, const Range& r) {
  if (r.lo_open ? !(v > r.lo) : !(v >= r.lo)) return false;
  if (r.hi_open ? !(v < r.hi) : !(v <= r.hi)) return false;
  return true;
}
/// Why `text` is not a value of T in `r` ("" if it is); the value goes to `out`.
template <class T>
std::string number_problem(const std::string& text, Range r, T& out) {
  static_assert(std::is_arithmetic_v<T>);
  const std::string quoted = "'" + text + "'";
  if (text.empty()) return "'' is not a number (empty)";
  std::string lower;
  for (char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const std::string bare = (lower[0] == '+' || lower[0] == '-') ? lower.substr(1) : lower;
  if (bare == "nan" || bare == "inf" || bare == "infinity" || bare.rfind("nan(", 0) == 0)
    return quoted + " is not a finite number";
  for (char c : lower)
    if (!(std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == '+' || c == '-'))
      return quoted + " is not a number";
  const Range user = r;  // as the option states it, for messages
  // Out of the option's range, or of the type's (an int flag given 2147483648).
  auto out_of_range = [&](double v) {
    if (!inside(v, user)) return quoted + " is out of range (must be " + describe(user) + ")";
    return quoted + " is out of range (must be " + describe(r) + ")";
  };
  if constexpr (std::is_integral_v<T>) {
    const double lo_t = static_cast<double>(std::numeric_limits<T>::min());
    const double hi_t = static_cast<double>(std::numeric_limits<T>::max());
    if (r.lo < lo_t) r.lo = lo_t, r.lo_open = false;
    if (r.hi > hi_t) r.hi = hi_t, r.hi_open = false;
    const bool plain = lower.find_first_of(".e") == std::string::npos;
    if (plain) {
      // Exact: no detour through double for 19-digit integers.
      errno = 0;
      char* end = nullptr;
      if constexpr (std::is_signed_v<T>) {
        const long long v = std::strtoll(text.c_str(), &end, 10);
        if (end != text.c_str() + text.size()) return quoted + " is not an integer";
        if (errno == ERANGE || !inside(static_cast<double>(v), r) ||
            v < static_cast<long long>(std::numeric_limits<T>::min()) ||
            v > static_cast<long long>(std::numeric_limits<T>::max()))
          return out_of_range(static_cast<double>(v));
        out = static_cast<T>(v);
      } else {
        if (text[0] == '-') {
          if (text.find_first_not_of("-0") == std::string::npos) {
            out = 0;
            return inside(0, r) ? "" : out_of_range(0);
          }
          return out_of_range(-1);
        }
        const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
        if (end != text.c_str() + text.size()) return quoted + " is not an integer";
        if (errno == ERANGE || v > static_cast<unsigned long long>(std::numeric_limits<T>::max()) ||
            !inside(static_cast<double>(v), r))
          return out_of_range(static_cast<double>(v));
        out = static_cast<T>(v);
      }
      return "";
    }
  }
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size() || end == text.c_str()) return quoted + " is not a number";
  if (!std::isfinite(v)) return quoted + " is out of range (beyond the largest double)";
  if constexpr (std::is_integral_v<T>) {
    if (v != std::floor(v)) return quoted + " is not an integer";
  }
  if (!inside(v, r)) return out_of_range(v);
  out = static_cast<T>(v);
  return "";
}
}  // namespace detail

/// `text` as a T in `r`. \throws InvalidArgument "FLAG: 'TEXT' is out of range (must be ...)",
/// "... is not a finite number", "... is not an integer", "... is not a number".
template <class T>
T parse_number(const std::string& text, const std::string& flag, Range r = {}) {
  T v{};
  const std::string problem = detail::number_problem<T>(text, r, v);
  if (!problem.empty()) throw InvalidArgument(flag + ": " + problem);
  return v;
}

/// Parses "1,2,3" into numbers in `r`, refusing empty entries ("0,", ",1", "0,,1"); `count` > 0
/// requires exactly that many. \throws InvalidArgument naming the flag and the bad entry.
template <class T>
std::vector<T> parse_list(const std::string& s, const std::string& flag, Range r = {},
                          std::size_t count = 0) {
  if (s.empty()) throw InvalidArgument(flag + ": empty list");
  std::vector<T> out;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = s.find(',', begin);
    const std::string tok = s.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (tok.empty()) throw InvalidArgument(flag + ": '" + s + "' has an empty entry");
    T v{};
    const std::string problem = detail::number_problem<T>(tok, r, v);
    if (!problem.empty())
      throw InvalidArgument(flag + ": " + problem +
                            (comma == std::string::npos && begin == 0 ? "" : " (in '" + s + "')"));
    out.push_back(v);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  if (count && out.size() != count)
    throw InvalidArgument(flag + ": '" + s + "' has " + std::to_string(out.size()) + " entr" +
                          (out.size() == 1 ? "y" : "ies") + ", expected " + std::to_string(count));
  return out;
}

/// Splits "a,b,c" into names, refusing an empty list or empty entries. \throws InvalidArgument.
inline std::vector<std::string> parse_names(const std::string& s, const std::string& flag) {
  if (s.empty()) throw InvalidArgument(flag + ": empty list");
  std::vector<std::string> out;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t comma = s.find(',', begin);
    out.push_back(s.substr(begin, comma == std::string::npos ? std::string::npos : comma - begin));
    if (out.back().empty()) throw InvalidArgument(flag + ": '" + s + "' has an empty entry");
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return out;
}

/// The CLI11 validator of a T in `r` (messages as parse_number's; integers written as "1e3" are
/// rewritten "1000" for CLI11's own conversion).
template <class T>
CLI::Validator number_validator(Range r) {
  CLI::Validator v(
      [r](std::string& text) {
        T value{};
        std::string problem = detail::number_problem<T>(text, r, value);
        if (problem.empty() && std::is_integral_v<T>) text = std::to_string(value);
        return problem;
      },
      detail::describe(r));
  return v;
}

/// Registers a numeric option whose every value is checked by `number_validator<T>(r)`: the one
/// way subcommands add numeric flags.
template <class T>
CLI::Option* add_number(CLI::App* sub, const std::string& name, T& var, Range r, const std::string& help) {
  static_assert(std::is_arithmetic_v<T>);
  return sub->add_option(name, var, help)->transform(number_validator<T>(r));
}

/// "--flag VALUE" for messages, as the user typed it.
inline std::string typed(const std::string& flag, const std::string& value) { return flag + " " + value; }

// ---------------------------------------------------------------------------------------------
// Memory: the budget every size derived from arguments is checked against before allocating.

/// The state behind budget(): --max-memory (main.cpp) or the environment.
struct BudgetState {
  std::string flag;  // --max-memory as typed, empty if not given
  std::optional<ResourceBudget> resolved;
};
inline BudgetState& budget_state() {
  static BudgetState s;
  return s;
}
/// The request budget: --max-memory, else DESCRY_MAX_MEMORY, else 2 GiB.
/// \throws InvalidArgument for a malformed size.
inline const ResourceBudget& budget() {
  BudgetState& s = budget_state();
  if (!s.resolved)
    s.resolved = s.flag.empty() ? ResourceBudget::from_environment()
                                : ResourceBudget{ResourceBudget::parse_bytes(s.flag, "--max-memory")};
  return *s.resolved;
}
/// Bytes of a rows x cols matrix of doubles (saturating).
inline std::uint64_t matrix_bytes(std::uint64_t rows, std::uint64_t cols) {
  return ResourceBudget::product({rows, cols, sizeof(double)});
}
/// a + b, saturating.
inline std::uint64_t add_bytes(std::uint64_t a, std::uint64_t b) {
  return a > ResourceBudget::saturated - b ? ResourceBudget::saturated : a + b;
}
/// Bytes the JSON of `n` numbers takes while it is built and dumped (a nlohmann value of 16
/// bytes plus about 24 characters of text each).
inline std::uint64_t json_numbers_bytes(std::uint64_t n) { return ResourceBudget::product({n, 16 + 24}); }

// ---------------------------------------------------------------------------------------------
// Files the CLI writes itself: a temporary renamed onto the target on success.

/// Writes a file through descry::AtomicFile: `fill` writes to the stream; the target appears only
/// once everything was written. \throws IoError naming the file (cannot open, write failed).
template <class Fill>
void write_output(const std::string& path, Fill&& fill, std::ios::openmode mode = std::ios::binary) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path, "", "is a folder, not a file");
  AtomicFile f(path, mode);
  fill(f.stream());
  if (!f.stream()) throw IoError(path, "", "write failed");
  f.commit();
}

// ---------------------------------------------------------------------------------------------
// Progress on a terminal.

/// A progress bar on stderr, drawn only when stderr is a terminal and the run has lasted more
/// than half a second (so quick runs and logs stay clean). Thread-safe, throttled to 10 Hz.
class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled)
      : label_(std::move(label)), enabled_(enabled && isatty(STDERR_FILENO)), start_(clock::now()) {}
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(std::size_t done, std::size_t total) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = clock::now();
    if (now - start_ < std::chrono::milliseconds(500) ||
        (done < total && now - last_ < std::chrono::milliseconds(100)))
      return;
    last_ = now;
    const int width = 30, fill = total ? static_cast<int>(width * done / total) : width;
    std::fprintf(stderr, "\r%s [%s%s] %zu/%zu", label_.c_str(),
                 std::string(static_cast<std::size_t>(fill), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - fill), ' ').c_str(), done, total);
    std::fflush(stderr);
    drawn_ = true;
  }
  std::function<void(std::size_t, std::size_t)> callback() {
    return [this](std::size_t d, std::size_t t) { update(d, t); };
  }
  void finish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  using clock = std::chrono::steady_clock;
  std::string label_;
  bool enabled_;
  clock::time_point start_, last_{};
  std::mutex mutex_;
  bool drawn_ = false;
};

/// For work whose steps cannot be counted from outside (one library call): on a terminal, after
/// half a second, "LABEL: 12.5 s" refreshed twice a second on stderr until destroyed.
class ProgressTicker {
 public:
  ProgressTicker(std::string label, bool enabled) : label_(std::move(label)) {
    if (!(enabled && isatty(STDERR_FILENO))) return;
    thread_ = std::thread([this] {
      const auto t0 = std::chrono::steady_clock::now();
      std::unique_lock<std::mutex> lock(mutex_);
      bool drawn = false;
      while (!cv_.wait_for(lock, std::chrono::milliseconds(500), [this] { return stop_; })) {
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "\r%s: %.1f s", label_.c_str(), s);
        std::fflush(stderr);
        drawn = true;
      }
      if (drawn) std::fprintf(stderr, "\n");
    });
  }
  ~ProgressTicker() {
    if (!thread_.joinable()) return;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  ProgressTicker(const ProgressTicker&) = delete;
  ProgressTicker& operator=(const ProgressTicker&) = delete;

 private:
  std::string label_;
  std::thread thread_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
};

/// Vector3-like to a JSON array.
template <class V>
json to_json_vec(const V& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

}  // namespace descry::cli
