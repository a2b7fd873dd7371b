// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Dissimilarity between the endpoint sets of two skeletons, as policies (`EndpointMatcher`),
/// from the local dissimilarity Phi(v_i, v'_j) = ||w_i - w'_j|| of eq. 5 (Mohamed & Ben Hamza):
///
/// - `AllPairsSum`: eq. 6 as printed, D(G, G') = sum_i sum_j ||w_i - w'_j|| over all endpoint
///   pairs. Symmetric, but D(G, G) is not 0 (it is the spread of G's own endpoints) and it grows
///   with the endpoint counts; `mean = true` divides by n1 n2.
/// - `AssignmentMatching` (default of SrgDescriptor): the correspondence of Algorithm 1 step 9
///   made explicit, an optimal one-to-one pairing of endpoints (Hungarian method, srg/hungarian.hpp)
///   minimising sum ||w_i - w'_j||; when the counts differ, the smaller set is padded with dummy
///   endpoints at w = 0, so an unmatched endpoint costs ||w_i|| (`dummy_cost = true`, the
///   default; descry's choice, the paper names no cost). With `dummy_cost = false` unmatched
///   endpoints cost nothing: D is the cheapest pairing of min(n1, n2) endpoints, so a skeleton
///   is at distance 0 from any skeleton containing it. D(G, G) = 0, symmetric.
///
/// Both take per-feature weights (a, dv, dc), default 1 each: Phi = ||diag(weights) (w_i - w'_j)||
/// (descry's addition; the paper weighs the three features equally). The readings and the
/// evidence for the default are in docs/algorithms.md, "Spectral Reeb graph readings". A policy may have a
/// member `tag()` naming its settings (SrgDescriptor::parameters).
///
/// A user's own policy is any type with `M::name()` and `m(a, b) -> EndpointMatch`:
/// \code
///   struct SortedByArea { static std::string name() { return "sorted-area"; }
///     descry::EndpointMatch operator()(const descry::EndpointFeatures& a,
///                                      const descry::EndpointFeatures& b) const; };
/// \endcode

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <concepts>
#include <string>
#include <utility>
#include <vector>

#include "descry/core/format.hpp"
#include "descry/reeb/reeb_matcher.hpp"
#include "descry/srg/endpoint_features.hpp"
#include "descry/srg/hungarian.hpp"

namespace descry {

/// Result of an endpoint matcher.
struct EndpointMatch {
  /// The dissimilarity D, >= 0 (dimensionless, like the features).
  Scalar distance = 0;
  /// Matched endpoint pairs (i in the first set, j in the second), as row indices of
  /// EndpointFeatures::w; -1 on one side marks a dummy (unmatched endpoint). Empty for
  /// policies without a correspondence (AllPairsSum).
  std::vector<std::pair<Index, Index>> pairs;
};

/// What an endpoint dissimilarity policy provides (see the file comment).
template <class M>
concept EndpointMatcher = requires(const M& m, const EndpointFeatures& a) {
  { M::name() } -> std::convertible_to<std::string>;
  { m(a, a) } -> std::same_as<EndpointMatch>;
};

namespace detail {
/// Feature weights (a, dv, dc) of the endpoint matchers: the defaults leave every value as it is.
using EndpointWeights = std::array<Scalar, 3>;
inline bool default_endpoint_weights(const EndpointWeights& w) { return w[0] == 1 && w[1] == 1 && w[2] == 1; }
/// The features with column k scaled by w[k] (a copy; the features themselves when w is 1, 1, 1).
inline Eigen::Matrix<Scalar, Eigen::Dynamic, 3> weighted_endpoint_features(const EndpointFeatures& f,
                                                                           const EndpointWeights& w) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3> x = f.w;
  if (!default_endpoint_weights(w))
    for (int k = 0; k < 3; ++k) x.col(k) *= w[static_cast<std::size_t>(k)];
  return x;
}
/// ";w=a,dv,dc" for non-default weights, else empty (tags of the default stay as they were).
inline std::string endpoint_weights_tag(const EndpointWeights& w) {
  if (default_endpoint_weights(w)) return {};
  std::string s = ";w=";
  for (int k = 0; k < 3; ++k) {
    if (k) s += ',';
    s += format_number(w[static_cast<std::size_t>(k)]);
  }
  return s;
}
}  // namespace detail

/// Eq. 6: the sum of ||w_i - w'_j|| over all endpoint pairs.
struct AllPairsSum {
  /// Divide by n1 n2 (mean instead of sum). Off reproduces eq. 6.
  bool mean = false;
  /// Weights of the features a, dv, dc (>= 0; 1, 1, 1 is eq. 5).
  detail::EndpointWeights weights = {1, 1, 1};
  static std::string name() { return "all-pairs"; }
  std::string tag() const {
    return (mean ? std::string("all-pairs-mean") : std::string("all-pairs")) +
           detail::endpoint_weights_tag(weights);
  }
  /// D (the ReebMatcher interface).
  double dissimilarity(const EndpointFeatures& a, const EndpointFeatures& b) const {
    return (*this)(a, b).distance;
  }
  EndpointMatch operator()(const EndpointFeatures& a, const EndpointFeatures& b) const {
    EndpointMatch m;
    const auto A = detail::weighted_endpoint_features(a, weights),
               B = detail::weighted_endpoint_features(b, weights);
    for (Index i = 0; i < a.size(); ++i)
      for (Index j = 0; j < b.size(); ++j) m.distance += (A.row(i) - B.row(j)).norm();
    if (mean && a.size() > 0 && b.size() > 0) m.distance /= static_cast<Scalar>(a.size()) * b.size();
    return m;
  }
};

/// Optimal one-to-one endpoint assignment with dummy padding: an unmatched endpoint costs ||w||
/// (`dummy_cost`, default) or nothing. Cost O(n^3), n = max(n1, n2).
struct AssignmentMatching {
  bool dummy_cost = true;
  /// Weights of the features a, dv, dc (>= 0; 1, 1, 1 is eq. 5), also in the dummy cost.
  detail::EndpointWeights weights = {1, 1, 1};
  static std::string name() { return "assignment"; }
  std::string tag() const {
    return (dummy_cost ? std::string("assignment") : std::string("assignment-nodummy")) +
           detail::endpoint_weights_tag(weights);
  }
  /// D (the ReebMatcher interface).
  double dissimilarity(const EndpointFeatures& a, const EndpointFeatures& b) const {
    return (*this)(a, b).distance;
  }
  EndpointMatch operator()(const EndpointFeatures& a, const EndpointFeatures& b) const {
    const Index n = std::max(a.size(), b.size());
    const auto A = detail::weighted_endpoint_features(a, weights),
               B = detail::weighted_endpoint_features(b, weights);
    Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(n, n);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j) {
        if (i < a.size() && j < b.size())
          cost(i, j) = (A.row(i) - B.row(j)).norm();
        else if (i < a.size() && dummy_cost)
          cost(i, j) = A.row(i).norm();
        else if (j < b.size() && dummy_cost)
          cost(i, j) = B.row(j).norm();
      }
    const Assignment as = solve_assignment(cost);
    EndpointMatch m;
    for (Index i = 0; i < n; ++i) {
      const Index j = as.row_to_col[static_cast<std::size_t>(i)];
      const bool ri = i < a.size(), rj = j < b.size();
      if (!ri && !rj) continue;  // dummy paired with dummy
      m.distance += cost(i, j);
      m.pairs.emplace_back(ri ? i : -1, rj ? j : -1);
    }
    return m;
  }
};

static_assert(EndpointMatcher<AllPairsSum> && ReebMatcher<AllPairsSum, EndpointFeatures>);
static_assert(EndpointMatcher<AssignmentMatching> && ReebMatcher<AssignmentMatching, EndpointFeatures>);

}  // namespace descry
