// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Frame-to-frame dissimilarity matrices (§2.4 of Huang, Tung et al.): for sequences P and Q,
/// S = (s_ij), N_p by N_q, with s_ij = d.dissimilarity(p_i, q_j). A self-similarity matrix
/// (P = Q) computes only i <= j and mirrors it (descriptors are symmetric by the concept).
/// Rows are distributed over std::threads; the descriptor's `dissimilarity` must be thread-safe
/// (it is `const`, as the concept requires).

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <span>
#include <string>

#include "descry/core/error.hpp"
#include "descry/core/parallel_for.hpp"
#include "descry/descriptor/any_descriptor.hpp"

namespace descry {

/// Options of the matrix computations.
struct SimilarityOptions {
  unsigned threads = 0;         ///< worker threads (0: hardware concurrency)
  ProgressCallback progress{};  ///< called with (rows done, rows) from worker threads
};

/// N_p by N_q matrix of `fn(i, j)` (any callable returning a double), in parallel by rows.
/// With `symmetric` (N_p == N_q required) only i <= j is evaluated and mirrored.
/// \throws InvalidArgument if symmetric and not square; NumericalError naming (i, j) if fn
///         returns a negative or non-finite value; whatever fn throws.
template <class Fn>
Eigen::MatrixXd pairwise_matrix(Eigen::Index np, Eigen::Index nq, Fn&& fn, bool symmetric,
                                const SimilarityOptions& opts = {}) {
  if (symmetric && np != nq) throw InvalidArgument("pairwise_matrix: a symmetric matrix must be square");
  Eigen::MatrixXd S(np, nq);
  // Rows of a triangle have uneven cost; dynamic scheduling in parallel_for balances them.
  detail::parallel_for(
      static_cast<std::size_t>(np), opts.threads,
      [&](std::size_t row) {
        const Eigen::Index i = static_cast<Eigen::Index>(row);
        for (Eigen::Index j = symmetric ? i : 0; j < nq; ++j) {
          const double v = static_cast<double>(fn(i, j));
          if (!std::isfinite(v) || v < 0)
            throw NumericalError("dissimilarity of frames (" + std::to_string(i) + ", " + std::to_string(j) +
                                 ") is " + std::to_string(v) + "; expected a finite value >= 0");
          S(i, j) = v;
        }
      },
      opts.progress);
  if (symmetric)
    for (Eigen::Index i = 0; i < np; ++i)
      for (Eigen::Index j = 0; j < i; ++j) S(i, j) = S(j, i);
  return S;
}

/// s_ij = d.dissimilarity(p[i], q[j]).
template <RuntimeDescriptor D>
Eigen::MatrixXd similarity_matrix(const D& d, std::span<const typename D::Value> p,
                                  std::span<const typename D::Value> q, const SimilarityOptions& opts = {}) {
  return pairwise_matrix(
      static_cast<Eigen::Index>(p.size()), static_cast<Eigen::Index>(q.size()),
      [&](Eigen::Index i, Eigen::Index j) {
        return d.dissimilarity(p[static_cast<std::size_t>(i)], q[static_cast<std::size_t>(j)]);
      },
      false, opts);
}

/// Self-similarity of one sequence: symmetric, half the dissimilarity evaluations.
template <RuntimeDescriptor D>
Eigen::MatrixXd self_similarity_matrix(const D& d, std::span<const typename D::Value> p,
                                       const SimilarityOptions& opts = {}) {
  return pairwise_matrix(
      static_cast<Eigen::Index>(p.size()), static_cast<Eigen::Index>(p.size()),
      [&](Eigen::Index i, Eigen::Index j) {
        return d.dissimilarity(p[static_cast<std::size_t>(i)], p[static_cast<std::size_t>(j)]);
      },
      true, opts);
}

}  // namespace descry
