// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Temporal filters of a frame-to-frame dissimilarity matrix S (N_p by N_q), eq. 11 of Huang,
/// Tung et al. (3DPVT 2010):
///
///     s^t_ij = 1/(2 N_t + 1) * sum_{k=-N_t..N_t} s_(i+k)(j+k)
///
/// i.e. an average along the diagonals of S, so that two frames are similar only when the
/// motions around them are similar too.
///
/// **Boundary.** Near the edges of S some terms (i+k, j+k) fall outside the matrix. descry uses a
/// *truncated, renormalised* window: the sum runs over the k with 0 <= i+k < N_p and
/// 0 <= j+k < N_q only, divided by the total weight of those k (for the box filter, their count).
/// Every entry is thus a proper weighted mean of existing entries (a constant matrix stays
/// constant), and no padding value is invented. The corner entries average fewer frames and are
/// noisier; evaluation code can exclude them (see roc.hpp's PairSelection).
///
/// Filters are policies modelling `TemporalFilter` (`f.apply(S) -> Eigen::MatrixXd`):
/// - `BoxFilter{N_t}`: eq. 11, in O(N_p N_q) whatever N_t (prefix sums along each diagonal);
/// - `WeightedFilter{w}`: any weights w_k, k = -K..K (a user filter), O(N_p N_q K);
/// - `GaussianFilter{sigma}`: WeightedFilter with w_k = exp(-k^2 / (2 sigma^2)), K = ceil(3 sigma);
/// - `IdentityFilter`: N_t = 0, the frame-to-frame matrix itself.
/// A user type with an `apply` member of the same signature works everywhere a filter is taken.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <string>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/format.hpp"
#include "descry/core/types.hpp"

namespace descry {

/// A policy turning a frame-to-frame dissimilarity matrix into a temporal one of the same size.
template <class F>
concept TemporalFilter = requires(const F& f, const Eigen::MatrixXd& S) {
  { f.apply(S) } -> std::convertible_to<Eigen::MatrixXd>;
};

namespace detail {
inline void check_filter_input(const Eigen::MatrixXd& S, const char* who) {
  if (!S.allFinite())
    throw InvalidArgument(std::string(who) + ": the dissimilarity matrix has non-finite entries");
}
}  // namespace detail

/// N_t = 0: returns S unchanged.
struct IdentityFilter {
  Eigen::MatrixXd apply(const Eigen::MatrixXd& S) const { return S; }
};

/// The box filter of eq. 11, window 2 N_t + 1, truncated and renormalised at the borders.
struct BoxFilter {
  /// N_t >= 0, in frames.
  int half_width = 0;

  /// \param S N_p by N_q finite dissimilarities (any sizes, including non-square and empty).
  /// \returns the filtered N_p by N_q matrix; O(N_p N_q) time whatever N_t.
  /// \throws InvalidArgument for N_t < 0 or a non-finite entry.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& S) const {
    if (half_width < 0) throw InvalidArgument("BoxFilter: half_width (N_t) must be >= 0");
    detail::check_filter_input(S, "BoxFilter");
    const Eigen::Index np = S.rows(), nq = S.cols();
    Eigen::MatrixXd out(np, nq);
    if (half_width == 0 || np == 0 || nq == 0) return S;
    const Eigen::Index K = half_width;
    std::vector<double> prefix(static_cast<std::size_t>(std::min(np, nq)) + 1);
    // Diagonal d = j - i; its t-th element is (i0 + t, j0 + t).
    for (Eigen::Index d = -(np - 1); d <= nq - 1; ++d) {
      const Eigen::Index i0 = d < 0 ? -d : 0, j0 = d < 0 ? 0 : d;
      const Eigen::Index len = std::min(np - i0, nq - j0);
      prefix[0] = 0.0;
      for (Eigen::Index t = 0; t < len; ++t) prefix[t + 1] = prefix[t] + S(i0 + t, j0 + t);
      for (Eigen::Index t = 0; t < len; ++t) {
        const Eigen::Index lo = std::max<Eigen::Index>(0, t - K), hi = std::min(len - 1, t + K);
        out(i0 + t, j0 + t) = (prefix[hi + 1] - prefix[lo]) / static_cast<double>(hi - lo + 1);
      }
    }
    return out;
  }
};

/// A user filter: weights w_k for k = -K..K (`weights.size() == 2K + 1`, centre at index K),
/// non-negative with a positive centre weight; truncated and renormalised at the borders.
struct WeightedFilter {
  std::vector<double> weights{1.0};

  /// \throws InvalidArgument for an even or empty weight list, a negative or non-finite weight,
  ///         a zero centre weight, or a non-finite entry of S.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& S) const {
    if (weights.empty() || weights.size() % 2 == 0)
      throw InvalidArgument("WeightedFilter: need an odd number 2K+1 of weights");
    for (double w : weights)
      if (!std::isfinite(w) || w < 0)
        throw InvalidArgument("WeightedFilter: weights must be finite and >= 0");
    const Eigen::Index K = static_cast<Eigen::Index>(weights.size() / 2);
    if (!(weights[static_cast<std::size_t>(K)] > 0))
      throw InvalidArgument("WeightedFilter: the centre weight must be > 0");
    detail::check_filter_input(S, "WeightedFilter");
    const Eigen::Index np = S.rows(), nq = S.cols();
    Eigen::MatrixXd out(np, nq);
    for (Eigen::Index i = 0; i < np; ++i)
      for (Eigen::Index j = 0; j < nq; ++j) {
        // Valid k: 0 <= i+k < np and 0 <= j+k < nq.
        const Eigen::Index klo = std::max({-K, -i, -j}), khi = std::min({K, np - 1 - i, nq - 1 - j});
        double sum = 0, wsum = 0;
        for (Eigen::Index k = klo; k <= khi; ++k) {
          const double w = weights[static_cast<std::size_t>(k + K)];
          sum += w * S(i + k, j + k);
          wsum += w;
        }
        out(i, j) = sum / wsum;  // wsum >= centre weight > 0 since k = 0 is always valid
      }
    return out;
  }
};

/// Gaussian weights along the diagonal: w_k = exp(-k^2 / (2 sigma^2)) for |k| <= K.
struct GaussianFilter {
  /// Standard deviation in frames, > 0 and finite.
  double sigma = 1.0;
  /// K; a negative value means ceil(3 sigma).
  int half_width = -1;
  /// Largest K `weights()` builds (2 K + 1 doubles): far beyond any sequence's length.
  static constexpr double max_half_width = 1 << 26;

  /// The 2K+1 weights (unnormalised; the filter renormalises).
  /// \throws InvalidArgument for sigma <= 0 or non-finite; ResourceError if K > max_half_width.
  std::vector<double> weights() const { return weights_up_to(max_half_width); }

  /// Filters S; weights beyond the longest diagonal of S are never used, so K is capped there
  /// (the result equals the uncapped filter's). O(N_p N_q min(K, max(N_p, N_q))).
  /// \throws InvalidArgument for a bad sigma or a non-finite entry of S.
  Eigen::MatrixXd apply(const Eigen::MatrixXd& S) const {
    const double longest = static_cast<double>(std::max<Eigen::Index>({S.rows(), S.cols(), 1}) - 1);
    return WeightedFilter{weights_up_to(longest)}.apply(S);
  }

 private:
  std::vector<double> weights_up_to(double cap) const {
    if (!std::isfinite(sigma) || !(sigma > 0))  // isfinite first: no ordered compare of a NaN
      throw InvalidArgument("GaussianFilter: sigma must be a finite number > 0 (frames)");
    const double k_wanted = half_width >= 0 ? static_cast<double>(half_width) : std::ceil(3.0 * sigma);
    if (cap >= max_half_width && k_wanted > max_half_width)
      throw ResourceError("GaussianFilter: sigma " + format_number(sigma) + " needs a half-width of " +
                          format_number(k_wanted) + " frames (at most " + format_number(max_half_width) +
                          ")");
    const int K = static_cast<int>(std::min(k_wanted, cap));
    std::vector<double> w(static_cast<std::size_t>(2 * K + 1));
    for (int k = -K; k <= K; ++k)
      w[static_cast<std::size_t>(k + K)] = std::exp(-0.5 * k * k / (sigma * sigma));
    return w;
  }
};

static_assert(TemporalFilter<IdentityFilter>);
static_assert(TemporalFilter<BoxFilter>);
static_assert(TemporalFilter<WeightedFilter>);
static_assert(TemporalFilter<GaussianFilter>);

/// One-shot: `temporal_filter(S, BoxFilter{5})`.
template <TemporalFilter F>
Eigen::MatrixXd temporal_filter(const Eigen::MatrixXd& S, const F& filter) {
  return filter.apply(S);
}

}  // namespace descry
