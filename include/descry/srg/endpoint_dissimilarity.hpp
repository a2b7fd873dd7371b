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
/// The readings and the evidence for the default are in docs/algorithms.md, "Spectral Reeb graph
/// readings". A policy may have a member `tag()` naming its settings (SrgDescriptor::parameters).
///
/// A user's own policy is any type with `M::name()` and `m(a, b) -> EndpointMatch`:
/// \code
///   struct SortedByArea { static std::string name() { return "sorted-area"; }
///     descry::EndpointMatch operator()(const descry::EndpointFeatures& a,
///                                      const descry::EndpointFeatures& b) const; };
/// \endcode

#include <Eigen/Core>
#include <algorithm>
#include <concepts>
#include <string>
#include <utility>
#include <vector>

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

/// Eq. 6: the sum of ||w_i - w'_j|| over all endpoint pairs.
struct AllPairsSum {
  /// Divide by n1 n2 (mean instead of sum). Off reproduces eq. 6.
  bool mean = false;
  static std::string name() { return "all-pairs"; }
  std::string tag() const { return mean ? "all-pairs-mean" : "all-pairs"; }
  /// D (the ReebMatcher interface).
  double dissimilarity(const EndpointFeatures& a, const EndpointFeatures& b) const {
    return (*this)(a, b).distance;
  }
  EndpointMatch operator()(const EndpointFeatures& a, const EndpointFeatures& b) const {
    EndpointMatch m;
    for (Index i = 0; i < a.size(); ++i)
      for (Index j = 0; j < b.size(); ++j) m.distance += (a.w.row(i) - b.w.row(j)).norm();
    if (mean && a.size() > 0 && b.size() > 0) m.distance /= static_cast<Scalar>(a.size()) * b.size();
    return m;
  }
};

/// Optimal one-to-one endpoint assignment with dummy padding: an unmatched endpoint costs ||w||
/// (`dummy_cost`, default) or nothing. Cost O(n^3), n = max(n1, n2).
struct AssignmentMatching {
  bool dummy_cost = true;
  static std::string name() { return "assignment"; }
  std::string tag() const { return dummy_cost ? "assignment" : "assignment-nodummy"; }
  /// D (the ReebMatcher interface).
  double dissimilarity(const EndpointFeatures& a, const EndpointFeatures& b) const {
    return (*this)(a, b).distance;
  }
  EndpointMatch operator()(const EndpointFeatures& a, const EndpointFeatures& b) const {
    const Index n = std::max(a.size(), b.size());
    Eigen::MatrixXd cost = Eigen::MatrixXd::Zero(n, n);
    for (Index i = 0; i < n; ++i)
      for (Index j = 0; j < n; ++j) {
        if (i < a.size() && j < b.size())
          cost(i, j) = (a.w.row(i) - b.w.row(j)).norm();
        else if (i < a.size() && dummy_cost)
          cost(i, j) = a.w.row(i).norm();
        else if (j < b.size() && dummy_cost)
          cost(i, j) = b.w.row(j).norm();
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
