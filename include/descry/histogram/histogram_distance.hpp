// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Distances between histograms as policies, so that the rotation search, k-NN and a user's own
/// metric share one kernel. A `HistogramDistance` is a sum of non-negative per-bin terms followed
/// by a non-decreasing `finish`:
///     D(a, b) = finish(sum_i term(a_i, b_i), mass(a), mass(b)),
/// which is what makes early exit (stop summing once the partial sum exceeds the best so far)
/// exact. A `MergeBoundedDistance` also states how the term sum behaves when m bins are merged
/// into one: merge_factor(m) * term(sum a, sum b) <= sum term(a_i, b_i); marginals then give lower
/// bounds (rotation_distance.hpp).
///
/// Models: L1Distance (default; |.| of eq. 5), L2Distance, ChiSquareDistance,
/// IntersectionDistance. A user adds one by writing a struct with `term`, `finish` and `name`.

#include <cmath>
#include <concepts>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry {

/// See the file comment. `term(a, b) >= 0` with term(a, a) = 0; `finish(s, ma, mb)` non-decreasing
/// in s (ma, mb are the histograms' total masses).
template <class D>
concept HistogramDistance = std::copyable<D> && requires(const D& d, double a, double b) {
  { d.term(a, b) } -> std::convertible_to<double>;
  { d.finish(a, a, b) } -> std::convertible_to<double>;
  { D::name() } -> std::convertible_to<std::string_view>;
};

/// A HistogramDistance whose term sum shrinks by at most merge_factor(m) when m bins are merged.
template <class D>
concept MergeBoundedDistance = HistogramDistance<D> && requires(const D& d, Index m) {
  { d.merge_factor(m) } -> std::convertible_to<double>;
};

/// L1: sum |a - b| (eq. 5). Merging bins never increases it (triangle inequality).
struct L1Distance {
  static constexpr std::string_view name() { return "l1"; }
  double term(double a, double b) const { return std::abs(a - b); }
  double finish(double s, double, double) const { return s; }
  double merge_factor(Index) const { return 1.0; }
};

/// L2: sqrt(sum (a - b)^2). Merging m bins: (sum d)^2 <= m sum d^2 (Cauchy-Schwarz).
struct L2Distance {
  static constexpr std::string_view name() { return "l2"; }
  double term(double a, double b) const { return (a - b) * (a - b); }
  double finish(double s, double, double) const { return std::sqrt(s); }
  double merge_factor(Index m) const { return 1.0 / double(m); }
};

/// Chi-square: 1/2 sum (a - b)^2 / (a + b), empty bin pairs contributing 0. Its term is jointly
/// convex and 1-homogeneous, hence subadditive: merging bins never increases it.
struct ChiSquareDistance {
  static constexpr std::string_view name() { return "chi2"; }
  double term(double a, double b) const {
    const double s = a + b;
    return s > 0.0 ? (a - b) * (a - b) / s : 0.0;
  }
  double finish(double s, double, double) const { return 0.5 * s; }
  double merge_factor(Index) const { return 1.0; }
};

/// Histogram intersection distance (Swain & Ballard): (ma + mb) / 2 - sum min(a, b), which is
/// 1 - sum min(a, b) for unit-mass histograms and stays 0 for identical histograms whose mass is
/// below 1 (overflow). Since min(a, b) = (a + b - |a - b|) / 2 it is evaluated as sum |a - b| / 2:
/// the same number, accumulated monotonically (and so ranking pairs exactly like L1).
struct IntersectionDistance {
  static constexpr std::string_view name() { return "intersection"; }
  double term(double a, double b) const { return 0.5 * std::abs(a - b); }
  double finish(double s, double, double) const { return s; }
  double merge_factor(Index) const { return 1.0; }
};

static_assert(MergeBoundedDistance<L1Distance> && MergeBoundedDistance<L2Distance> &&
              MergeBoundedDistance<ChiSquareDistance> && MergeBoundedDistance<IntersectionDistance>);

namespace detail {

/// The scalar form of term_sum (see there).
template <class D>
inline double term_sum_scalar(const double* a, const double* b, Index n, const D& d) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  Index i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += d.term(a[i], b[i]);
    s1 += d.term(a[i + 1], b[i + 1]);
    s2 += d.term(a[i + 2], b[i + 2]);
    s3 += d.term(a[i + 3], b[i + 3]);
  }
  for (; i < n; ++i) s0 += d.term(a[i], b[i]);
  return (s0 + s1) + (s2 + s3);
}

#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
#define DESCRY_TERM_SUM_AVX2 1
/// term_sum of k |a - b| (k = 1: L1, k = 1/2: intersection) with the 4 accumulators as the lanes
/// of one AVX2 register: lane by lane the same operations as term_sum_scalar, hence the same bits.
[[gnu::target("avx2")]] inline double abs_diff_term_sum_avx2(const double* a, const double* b, Index n,
                                                             double k) {
  typedef double v4d __attribute__((vector_size(32)));
  typedef long long v4l __attribute__((vector_size(32)));
  const long long m = 0x7fffffffffffffffLL;
  const v4l mask = {m, m, m, m};
  const v4d kk = {k, k, k, k};
  v4d acc = {0, 0, 0, 0};
  Index i = 0;
  for (; i + 4 <= n; i += 4) {
    v4d x, y;
    __builtin_memcpy(&x, a + i, sizeof x);
    __builtin_memcpy(&y, b + i, sizeof y);
    const v4d t = reinterpret_cast<v4d>(reinterpret_cast<v4l>(x - y) & mask);
    acc += k == 1.0 ? t : kk * t;
  }
  double s0 = acc[0];
  for (; i < n; ++i) s0 += k == 1.0 ? std::abs(a[i] - b[i]) : k * std::abs(a[i] - b[i]);
  return (s0 + acc[1]) + (acc[2] + acc[3]);
}
/// Whether this CPU runs AVX2 code (cached: it cannot change while running).
inline bool cpu_has_avx2() {
  static const bool yes = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") != 0;
  }();
  return yes;
}
#endif

/// sum_i term(a_i, b_i) in a fixed order (4 interleaved accumulators, then ((s0+s1)+(s2+s3))),
/// so that every caller summing the same pairs gets the same bits (L1 and intersection use one
/// AVX2 register as the 4 accumulators where the CPU has it: the same operations lane by lane).
template <class D>
inline double term_sum(const double* a, const double* b, Index n, const D& d) {
#ifdef DESCRY_TERM_SUM_AVX2
  if constexpr (std::is_same_v<D, L1Distance>) {
    if (cpu_has_avx2()) return abs_diff_term_sum_avx2(a, b, n, 1.0);
  } else if constexpr (std::is_same_v<D, IntersectionDistance>) {
    if (cpu_has_avx2()) return abs_diff_term_sum_avx2(a, b, n, 0.5);
  }
#endif
  return term_sum_scalar(a, b, n, d);
}

inline double mass_of(std::span<const double> a) {
  double m = 0;
  for (double x : a) m += x;
  return m;
}

}  // namespace detail

/// D(a, b) for two histograms of the same layout.
/// \throws InvalidArgument if the sizes differ.
template <HistogramDistance D = L1Distance>
double histogram_distance(std::span<const double> a, std::span<const double> b, const D& d = {}) {
  if (a.size() != b.size())
    throw InvalidArgument("histogram_distance: histograms of " + std::to_string(a.size()) + " and " +
                          std::to_string(b.size()) + " bins");
  return d.finish(detail::term_sum(a.data(), b.data(), static_cast<Index>(a.size()), d), detail::mass_of(a),
                  detail::mass_of(b));
}

/// Run-time choice of the stock distances (CLI --metric, descriptor options).
enum class HistogramMetric { l1, l2, chi2, intersection };

inline std::string to_string(HistogramMetric m) {
  switch (m) {
    case HistogramMetric::l1:
      return "l1";
    case HistogramMetric::l2:
      return "l2";
    case HistogramMetric::chi2:
      return "chi2";
    case HistogramMetric::intersection:
      return "intersection";
  }
  return "?";
}

/// "l1" | "l2" | "chi2" | "intersection". \throws InvalidArgument naming the valid choices.
inline HistogramMetric parse_histogram_metric(std::string_view s) {
  if (s == "l1") return HistogramMetric::l1;
  if (s == "l2") return HistogramMetric::l2;
  if (s == "chi2") return HistogramMetric::chi2;
  if (s == "intersection") return HistogramMetric::intersection;
  throw InvalidArgument("unknown histogram metric '" + std::string(s) +
                        "' (choose l1, l2, chi2 or intersection)");
}

/// Calls f(policy) with the policy object of metric m; returns what f returns.
template <class F>
decltype(auto) visit_metric(HistogramMetric m, F&& f) {
  switch (m) {
    case HistogramMetric::l2:
      return f(L2Distance{});
    case HistogramMetric::chi2:
      return f(ChiSquareDistance{});
    case HistogramMetric::intersection:
      return f(IntersectionDistance{});
    case HistogramMetric::l1:
      break;
  }
  return f(L1Distance{});
}

}  // namespace descry
