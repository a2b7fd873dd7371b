// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Optimal assignment (minimum-cost bipartite matching) by the Hungarian method, in the
/// shortest-augmenting-path form with dual potentials: O(n^2 m) for an n by m matrix, n <= m.
///
/// Used by the Spectral Reeb Graph to pair skeleton endpoints of two shapes (AssignmentMatching
/// in srg/endpoint_dissimilarity.hpp) and usable on its own:
/// \code
///   Eigen::MatrixXd C(2, 3);
///   C << 4, 1, 3,
///        2, 0, 5;
///   auto a = descry::solve_assignment(C);   // a.row_to_col = {1, 0}, a.cost = 3
/// \endcode

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "descry/core/assert.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry {

/// Result of solve_assignment.
struct Assignment {
  /// For every row i, the column it is assigned to; -1 if the matrix has more rows than columns
  /// and row i is left out.
  std::vector<Index> row_to_col;
  /// For every column j, the row assigned to it, or -1 (more columns than rows).
  std::vector<Index> col_to_row;
  /// Sum of the costs of the assigned (row, column) pairs.
  double cost = 0.0;
};

/// Minimum-cost assignment of min(n, m) rows to distinct columns of an n by m cost matrix.
/// Every row is assigned when n <= m, every column when n >= m. Costs may be negative.
/// \param cost n by m matrix of finite costs (any units); n or m may be 0 (empty assignment).
/// \returns the optimal pairing and its total cost (ties broken deterministically).
/// \throws InvalidArgument if a cost is NaN or infinite.
inline Assignment solve_assignment(const Eigen::Ref<const Eigen::MatrixXd>& cost) {
  for (Eigen::Index i = 0; i < cost.rows(); ++i)
    for (Eigen::Index j = 0; j < cost.cols(); ++j)
      if (!std::isfinite(cost(i, j)))
        throw InvalidArgument("solve_assignment: cost(" + std::to_string(i) + ", " + std::to_string(j) +
                              ") is not finite");
  Assignment out;
  const Index n0 = static_cast<Index>(cost.rows()), m0 = static_cast<Index>(cost.cols());
  out.row_to_col.assign(static_cast<std::size_t>(n0), -1);
  out.col_to_row.assign(static_cast<std::size_t>(m0), -1);
  if (n0 == 0 || m0 == 0) return out;

  // Work on a matrix with at most as many rows as columns.
  const bool transposed = n0 > m0;
  const Index n = transposed ? m0 : n0, m = transposed ? n0 : m0;
  auto c = [&](Index i, Index j) { return transposed ? cost(j, i) : cost(i, j); };

  // 1-based arrays; column 0 is the virtual column the row being inserted starts from.
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> u(static_cast<std::size_t>(n) + 1, 0.0), v(static_cast<std::size_t>(m) + 1, 0.0);
  std::vector<Index> p(static_cast<std::size_t>(m) + 1, 0), way(static_cast<std::size_t>(m) + 1, 0);
  std::vector<double> minv(static_cast<std::size_t>(m) + 1);
  std::vector<char> used(static_cast<std::size_t>(m) + 1);
  for (Index i = 1; i <= n; ++i) {
    p[0] = i;
    Index j0 = 0;
    std::fill(minv.begin(), minv.end(), inf);
    std::fill(used.begin(), used.end(), 0);
    // Dijkstra-like search for the cheapest augmenting path in reduced costs; each pass marks
    // one more column, so the loop ends after at most m passes.
    for (Index pass = 0; pass <= m; ++pass) {
      used[j0] = 1;
      const Index i0 = p[j0];
      double delta = inf;
      Index j1 = -1;
      for (Index j = 1; j <= m; ++j) {
        if (used[j]) continue;
        const double cur = c(i0 - 1, j - 1) - u[i0] - v[j];
        if (cur < minv[j]) {
          minv[j] = cur;
          way[j] = j0;
        }
        if (minv[j] < delta) {
          delta = minv[j];
          j1 = j;
        }
      }
      DESCRY_ASSERT(j1 > 0);
      for (Index j = 0; j <= m; ++j) {
        if (used[j]) {
          u[p[j]] += delta;
          v[j] -= delta;
        } else {
          minv[j] -= delta;
        }
      }
      j0 = j1;
      if (p[j0] == 0) break;
    }
    // Flip the alternating path back to the virtual column.
    while (j0 != 0) {
      const Index j1 = way[j0];
      p[j0] = p[j1];
      j0 = j1;
    }
  }
  for (Index j = 1; j <= m; ++j) {
    if (p[j] == 0) continue;
    const Index row = p[j] - 1, col = j - 1;
    const Index r = transposed ? col : row, k = transposed ? row : col;
    out.row_to_col[static_cast<std::size_t>(r)] = k;
    out.col_to_row[static_cast<std::size_t>(k)] = r;
    out.cost += cost(r, k);
  }
  return out;
}

}  // namespace descry
