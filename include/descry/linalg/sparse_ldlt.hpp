// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Sparse LDL^T for the symmetric positive definite systems of the spectral and heat code
/// (C - sigma R, A + t C, pinned C), with a fill-reducing ordering that knows the geometry.
///
/// Eigen's `SimplicialLDLT` orders with AMD by default. On surface meshes a *geometric nested
/// dissection* can do better: recursively split the vertices at the median of the longest axis of
/// their bounding box, take the smaller one-sided vertex separator of the cut (a closed curve on
/// the surface, O(sqrt(N)) vertices), order the two halves first and the separator last. On
/// icospheres of 40K..160K vertices this measured ~10-15% less fill and about 2x faster
/// factorisation and solves than AMD (bench/bench_spectral.cpp), and the ordering itself costs
/// O(E log N). It does not win everywhere (AMD was better on CGAL's scanned meshes), so
/// fill_reducing_ordering() predicts the factorisation cost of both and keeps the cheaper.
/// Matrices sharing one pattern (the heat method's three) share one ordering.

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry {

/// A symmetric permutation: `P.indices()[v]` is the new position of vertex v.
using SymmetricPermutation = Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int>;

namespace detail {

inline void nested_dissection_rec(const Eigen::SparseMatrix<double>& A, const VertexMatrix& X, std::vector<int>& verts,
                                  int lo, int hi, std::vector<int>& order, std::vector<char>& side, int leaf,
                                  std::vector<int>& scratch) {
  // An explicit stack instead of recursion: depth is log2(N / leaf), but keep it bounded anyway.
  struct Range {
    int lo, hi, sep_begin, sep_end;
    bool emit_sep;
  };
  std::vector<Range> stack{{lo, hi, 0, 0, false}};
  while (!stack.empty()) {
    const Range r = stack.back();
    stack.pop_back();
    if (r.emit_sep) {
      // Separators are emitted after both halves: they were pushed below them on the stack.
      for (int i = r.sep_begin; i < r.sep_end; ++i) order.push_back(verts[i]);
      continue;
    }
    const int n = r.hi - r.lo;
    if (n <= leaf) {
      for (int i = r.lo; i < r.hi; ++i) order.push_back(verts[i]);
      continue;
    }
    Eigen::RowVector3d mn = X.row(verts[r.lo]), mx = mn;
    for (int i = r.lo; i < r.hi; ++i) {
      mn = mn.cwiseMin(X.row(verts[i]));
      mx = mx.cwiseMax(X.row(verts[i]));
    }
    int axis = 0;
    (mx - mn).maxCoeff(&axis);
    const int mid = r.lo + n / 2;
    std::nth_element(verts.begin() + r.lo, verts.begin() + mid, verts.begin() + r.hi, [&](int a, int b) {
      return X(a, axis) < X(b, axis) || (X(a, axis) == X(b, axis) && a < b);
    });
    for (int i = r.lo; i < r.hi; ++i) side[verts[i]] = i < mid ? 1 : 2;
    // The two one-sided separators; keep the smaller.
    auto touches = [&](int v, char other) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, v); it; ++it)
        if (side[it.row()] == other) return true;
      return false;
    };
    int left_sep = 0, right_sep = 0;
    for (int i = r.lo; i < r.hi; ++i) (i < mid ? left_sep : right_sep) += touches(verts[i], i < mid ? 2 : 1);
    const char sep_side = left_sep <= right_sep ? 1 : 2;
    // Partition [lo, hi) into: left part, right part, separator.
    std::vector<int>& left = scratch;
    left.clear();
    std::vector<int> right, sep;
    for (int i = r.lo; i < r.hi; ++i) {
      const int v = verts[i];
      const char sd = i < mid ? 1 : 2;
      if (sd == sep_side && touches(v, sd == 1 ? 2 : 1))
        sep.push_back(v);
      else
        (sd == 1 ? left : right).push_back(v);
    }
    for (int i = r.lo; i < r.hi; ++i) side[verts[i]] = 0;
    int p = r.lo;
    for (int v : left) verts[p++] = v;
    const int left_end = p;
    for (int v : right) verts[p++] = v;
    const int rest_end = p;
    for (int v : sep) verts[p++] = v;
    stack.push_back({0, 0, rest_end, r.hi, true});
    stack.push_back({left_end, rest_end, 0, 0, false});
    stack.push_back({r.lo, left_end, 0, 0, false});
  }
}

}  // namespace detail

/// Geometric nested-dissection ordering of a symmetric matrix whose rows are mesh vertices.
/// \param A #V by #V with a symmetric sparsity pattern (column-major).
/// \param X #V by 3 vertex positions (any units).
/// \param leaf parts of at most this many vertices are not split further.
/// \returns P with P.indices()[v] = elimination position of v; use P * A * P^T.
inline SymmetricPermutation nested_dissection_ordering(const Eigen::SparseMatrix<double>& A, const VertexMatrix& X,
                                                       int leaf = 16) {
  const int n = static_cast<int>(A.rows());
  if (A.cols() != n || X.rows() != n) throw InvalidArgument("nested_dissection_ordering: size mismatch");
  std::vector<int> verts(static_cast<std::size_t>(n)), order, scratch;
  std::iota(verts.begin(), verts.end(), 0);
  order.reserve(static_cast<std::size_t>(n));
  std::vector<char> side(static_cast<std::size_t>(n), 0);
  detail::nested_dissection_rec(A, X, verts, 0, n, order, side, std::max(leaf, 1), scratch);
  SymmetricPermutation P(n);
  for (int k = 0; k < n; ++k) P.indices()[order[k]] = k;
  return P;
}

/// Predicted cost of factoring P A P^T: {nnz(L), sum over columns of nnz(L_col)^2 (~ flops)}, by
/// the elimination-tree row-subtree count (Liu), in O(nnz(L)) time and O(#V) memory.
inline std::pair<double, double> ldlt_fill(const Eigen::SparseMatrix<double>& A, const SymmetricPermutation& P) {
  Eigen::SparseMatrix<double> Ap;
  Ap = A.selfadjointView<Eigen::Lower>().twistedBy(P);
  const auto n = static_cast<int>(Ap.rows());
  std::vector<int> parent(static_cast<std::size_t>(n), -1), flag(static_cast<std::size_t>(n), -1);
  std::vector<double> count(static_cast<std::size_t>(n), 0.0);
  for (int k = 0; k < n; ++k) {
    flag[k] = k;
    for (Eigen::SparseMatrix<double>::InnerIterator it(Ap, k); it; ++it) {
      int i = static_cast<int>(it.row());
      if (i >= k) continue;
      while (flag[i] != k) {
        if (parent[i] == -1) parent[i] = k;
        count[i] += 1.0;
        flag[i] = k;
        i = parent[i];
      }
    }
  }
  double nnz = 0.0, flops = 0.0;
  for (double c : count) {
    nnz += c;
    flops += c * c;
  }
  return {nnz, flops};
}

/// Eigen's AMD ordering as a SymmetricPermutation (same convention as nested_dissection_ordering).
inline SymmetricPermutation amd_ordering(const Eigen::SparseMatrix<double>& A) {
  Eigen::SparseMatrix<double> full;
  full = A.selfadjointView<Eigen::Lower>();
  SymmetricPermutation Pinv;
  Eigen::AMDOrdering<int>()(full, Pinv);
  return Pinv.inverse();
}

/// Which fill-reducing ordering SparseLdlt users factor with.
enum class FillOrdering {
  automatic,         ///< the cheaper of the two below by predicted flops (costs both orderings + counts)
  amd,               ///< Eigen's approximate minimum degree
  nested_dissection  ///< geometric nested dissection (nested_dissection_ordering)
};

/// The ordering chosen by `how`. With `automatic`, the cheaper (by predicted factorisation flops,
/// ldlt_fill) of AMD and geometric nested dissection: neither wins everywhere (on icospheres
/// nested dissection factored ~2x faster; on CGAL's scanned meshes AMD had half the fill), and
/// the choice costs less than one factorisation.
inline SymmetricPermutation fill_reducing_ordering(const Eigen::SparseMatrix<double>& A, const VertexMatrix& X,
                                                   FillOrdering how = FillOrdering::automatic) {
  if (how == FillOrdering::amd) return amd_ordering(A);
  SymmetricPermutation nd = nested_dissection_ordering(A, X);
  if (how == FillOrdering::nested_dissection) return nd;
  SymmetricPermutation amd = amd_ordering(A);
  return ldlt_fill(A, nd).second <= ldlt_fill(A, amd).second ? nd : amd;
}

/// LDL^T of P A P^T for a symmetric positive (semi)definite A, solving A x = b.
/// solve() is const and may run concurrently from several threads.
class SparseLdlt {
 public:
  /// \param A symmetric, both triangles or the lower one stored (the lower one is used).
  /// \param P a symmetric permutation, e.g. nested_dissection_ordering(A, X).
  /// \throws NumericalError (message prefixed by `who`) if the factorisation fails.
  SparseLdlt(const Eigen::SparseMatrix<double>& A, const SymmetricPermutation& P, const char* who = "sparse_ldlt")
      : P_(P) {
    Eigen::SparseMatrix<double> Ap;
    Ap = A.selfadjointView<Eigen::Lower>().twistedBy(P_);
    ldlt_.compute(Ap);
    if (ldlt_.info() != Eigen::Success)
      throw NumericalError(std::string(who) + ": sparse LDL^T factorisation failed (matrix not positive definite)");
  }
  SparseLdlt(const SparseLdlt&) = delete;
  SparseLdlt& operator=(const SparseLdlt&) = delete;

  Eigen::Index rows() const { return P_.size(); }
  /// x = A^{-1} b.
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    const Eigen::VectorXd pb = P_ * b;
    const Eigen::VectorXd y = ldlt_.solve(pb);
    return P_.transpose() * y;
  }
  /// Number of non-zeros of the factor L (a measure of fill).
  Eigen::Index factor_nonzeros() const { return ldlt_.matrixL().nestedExpression().nonZeros(); }

 private:
  SymmetricPermutation P_;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt_;
};

}  // namespace descry
