// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Classical (Torgerson) multidimensional scaling of a distance matrix into R^3: the canonical
/// form of Elad & Kimmel (eq. 7 of Huang et al.); docs/algorithms.md, "MDS canonical forms".
///
/// With S = D o D (squared distances), J = I - 11^T / n and B = -1/2 J S J, the embedding is
/// X = V_3 Lambda_3^(1/2) from the three largest eigenpairs of B. B is positive semidefinite
/// exactly when D is Euclidean; geodesic distances on a curved surface are not, so B has negative
/// eigenvalues, reported here as a measure of non-Euclideanness.
///
/// Quality measures reported (both dimensionless):
/// - `strain` = ||B - X X^T||_F / ||B||_F, the residual classical MDS minimises; computed
///   exactly from the top eigenvalues as sqrt(1 - sum_k lambda_k^2 / ||B||_F^2);
/// - `stress` = Kruskal's stress-1, sqrt(sum_ij (D_ij - |x_i - x_j|)^2 / sum_ij D_ij^2), the
///   relative error of the embedded distances.
///
/// Eigen-solver: all eigenvalues by a dense symmetric solver (Eigen) up to
/// `ClassicalMdsOptions::dense_limit` points (so the whole spectrum is known); above, the top 3
/// and the most negative eigenpairs by Spectra's Lanczos solver on the dense B. Eigenvector
/// signs are fixed deterministically (largest-magnitude entry positive).

#include <Spectra/MatOp/DenseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/geodesic/distance_matrix.hpp"
#include "descry/mds/kd_tree.hpp"

namespace descry {

/// Options of classical_mds().
struct ClassicalMdsOptions {
  /// Up to this many points, every eigenvalue of B is computed (dense, O(n^3)); above, only the
  /// top 3 and the `negative_count` most negative ones (Lanczos, O(n^2) per iteration).
  Index dense_limit = 600;
  /// How many of the most negative eigenvalues to report (0: none).
  Index negative_count = 3;
  /// Refuse (ResourceError) when the working matrix B (n^2 doubles) exceeds this. Default 4 GiB.
  std::size_t max_bytes = std::size_t{4} << 30;
};

/// Result of classical_mds() (and of landmark MDS, see landmark_mds.hpp).
struct MdsResult {
  /// n by 3 coordinates in metres; a dimension whose eigenvalue is <= 0 is all zeros.
  PointMatrix points;
  /// The 3 largest eigenvalues of B, descending (m^2).
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  /// The most negative eigenvalues of B, ascending (m^2); only those < 0.
  Eigen::VectorXd negative_eigenvalues;
  /// Every eigenvalue, descending, when the dense solver was used; else empty.
  Eigen::VectorXd all_eigenvalues;
  /// trace(B) = sum of all eigenvalues = mean squared distance to the centroid times n (m^2).
  double trace = 0;
  /// ||B||_F (m^2).
  double frobenius = 0;
  /// ||B - X X^T||_F / ||B||_F in [0, 1].
  double strain = 0;
  /// Kruskal stress-1 of the embedded distances against D, over all pairs (landmark pairs for
  /// landmark MDS).
  double stress = 0;
  /// |most negative eigenvalue| / largest eigenvalue: 0 for Euclidean distances.
  double non_euclidean = 0;
  /// With the full spectrum: sum of |negative eigenvalues| / sum of |eigenvalues|; else -1.
  double negative_mass = -1;
};

/// Bytes classical_mds() allocates for n points (the double-centred matrix B).
constexpr std::size_t classical_mds_bytes(std::size_t n) { return distance_matrix_bytes(n, n); }

namespace detail {

// B = -1/2 J S J with S the symmetrised squared distances.
template <class Derived>
Eigen::MatrixXd double_centre(const Eigen::MatrixBase<Derived>& D) {
  const Eigen::Index n = D.rows();
  Eigen::MatrixXd B(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) B(i, j) = 0.5 * (D(i, j) * D(i, j) + D(j, i) * D(j, i));
  const Eigen::VectorXd r = B.rowwise().mean();
  const double g = r.mean();
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) B(i, j) = -0.5 * (B(i, j) - r[i] - r[j] + g);
  return B;
}

inline void fix_sign(Eigen::Ref<Eigen::VectorXd> v) {
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  if (v[k] < 0) v = -v;
}

// Top-3 eigenpairs (descending) and negative eigenvalues of a symmetric B into `res`; returns V.
inline Eigen::Matrix<double, Eigen::Dynamic, 3> top_eigenpairs(const Eigen::MatrixXd& B,
                                                               const ClassicalMdsOptions& o, MdsResult& res) {
  const Eigen::Index n = B.rows();
  Eigen::Matrix<double, Eigen::Dynamic, 3> V = Eigen::Matrix<double, Eigen::Dynamic, 3>::Zero(n, 3);
  res.eigenvalues.setZero();
  if (n <= std::max<Index>(o.dense_limit, 8)) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B);
    if (es.info() != Eigen::Success) throw NumericalError("classical_mds: dense eigensolver failed");
    const Eigen::VectorXd& ev = es.eigenvalues();  // ascending
    res.all_eigenvalues = ev.reverse();
    for (Eigen::Index k = 0; k < std::min<Eigen::Index>(3, n); ++k) {
      res.eigenvalues[k] = ev[n - 1 - k];
      V.col(k) = es.eigenvectors().col(n - 1 - k);
    }
    Eigen::Index neg = 0;
    while (neg < n && neg < o.negative_count && ev[neg] < 0) ++neg;
    res.negative_eigenvalues = ev.head(neg);
    double pos = 0, all = 0;
    for (Eigen::Index k = 0; k < n; ++k) {
      all += std::abs(ev[k]);
      if (ev[k] < 0) pos += -ev[k];
    }
    res.negative_mass = all > 0 ? pos / all : 0.0;
  } else {
    Spectra::DenseSymMatProd<double> op(B);
    const Eigen::Index ncv = std::min<Eigen::Index>(n, 24);
    Spectra::SymEigsSolver<Spectra::DenseSymMatProd<double>> eig(op, 3, ncv);
    eig.init();
    eig.compute(Spectra::SortRule::LargestAlge, 1000, 1e-10);
    if (eig.info() != Spectra::CompInfo::Successful)
      throw ConvergenceError("classical_mds: Lanczos solver did not converge for the top eigenpairs");
    res.eigenvalues = eig.eigenvalues();  // descending
    V = eig.eigenvectors();
    if (o.negative_count > 0) {
      const Eigen::Index k = std::min<Eigen::Index>(o.negative_count, n - 2);
      Spectra::SymEigsSolver<Spectra::DenseSymMatProd<double>> neg(op, k,
                                                                   std::min<Eigen::Index>(n, 2 * k + 20));
      neg.init();
      neg.compute(Spectra::SortRule::SmallestAlge, 1000, 1e-10);
      if (neg.info() != Spectra::CompInfo::Successful)
        throw ConvergenceError("classical_mds: Lanczos solver did not converge for the negative eigenvalues");
      Eigen::VectorXd ev = neg.eigenvalues();  // Spectra returns these descending too
      std::sort(ev.data(), ev.data() + ev.size());
      Eigen::Index cnt = 0;
      while (cnt < ev.size() && ev[cnt] < 0) ++cnt;
      res.negative_eigenvalues = ev.head(cnt);
    }
    res.negative_mass = -1;
  }
  for (int k = 0; k < 3; ++k) fix_sign(V.col(k));
  return V;
}

// Fills trace, frobenius, strain, non_euclidean from B and the top eigenvalues.
inline void spectrum_measures(const Eigen::MatrixXd& B, MdsResult& res) {
  res.trace = B.trace();
  res.frobenius = B.norm();
  double captured = 0;
  for (int k = 0; k < 3; ++k)
    if (res.eigenvalues[k] > 0) captured += res.eigenvalues[k] * res.eigenvalues[k];
  const double f2 = res.frobenius * res.frobenius;
  res.strain = f2 > 0 ? std::sqrt(std::max(0.0, 1.0 - captured / f2)) : 0.0;
  const double lmax = res.eigenvalues[0];
  const double lmin = res.negative_eigenvalues.size() ? res.negative_eigenvalues[0] : 0.0;
  res.non_euclidean = lmax > 0 ? std::abs(std::min(0.0, lmin)) / lmax : 0.0;
}

}  // namespace detail

/// Kruskal stress-1 of points X against the distances D (n by n): over all pairs i < j.
template <class Derived>
double kruskal_stress(const Eigen::MatrixBase<Derived>& D, const PointMatrix& X) {
  double num = 0, den = 0;
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    for (Eigen::Index j = i + 1; j < X.rows(); ++j) {
      const double dij = 0.5 * (D(i, j) + D(j, i));
      const double e = (X.row(i) - X.row(j)).norm() - dij;
      num += e * e;
      den += dij * dij;
    }
  return den > 0 ? std::sqrt(num / den) : 0.0;
}

namespace detail {
// classical_mds, also returning the top eigenvectors of B (landmark MDS needs them).
template <class Derived>
MdsResult classical_mds_impl(const Eigen::MatrixBase<Derived>& D, const ClassicalMdsOptions& opts,
                             Eigen::Matrix<double, Eigen::Dynamic, 3>& V) {
  const Eigen::Index n = D.rows();
  if (n == 0 || D.cols() != n)
    throw InvalidArgument("classical_mds: distance matrix must be square and non-empty (got " +
                          std::to_string(n) + " x " + std::to_string(D.cols()) + ")");
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (!std::isfinite(D(i, j)) || D(i, j) < 0)
        throw InvalidArgument("classical_mds: distance D(" + std::to_string(i) + ", " + std::to_string(j) +
                              ") = " + std::to_string(D(i, j)) +
                              " is not a finite non-negative number (an infinite geodesic distance means the "
                              "points lie on different connected components)");
  if (classical_mds_bytes(static_cast<std::size_t>(n)) > opts.max_bytes)
    throw ResourceError("classical_mds: " + std::to_string(n) + " points need " +
                        std::to_string(classical_mds_bytes(static_cast<std::size_t>(n)) >> 20) +
                        " MiB for B, more than the memory budget (max_bytes); use landmark MDS");
  MdsResult res;
  const Eigen::MatrixXd B = double_centre(D);
  V = top_eigenpairs(B, opts, res);
  res.points = PointMatrix::Zero(n, 3);
  for (int k = 0; k < 3; ++k)
    if (res.eigenvalues[k] > 0) res.points.col(k) = V.col(k) * std::sqrt(res.eigenvalues[k]);
  spectrum_measures(B, res);
  res.stress = kruskal_stress(D, res.points);
  return res;
}
}  // namespace detail

/// Classical MDS of a square distance matrix (metres) into R^3.
/// \param D n by n, finite, non-negative; an asymmetric D (fast marching, heat) is symmetrised.
/// \throws InvalidArgument if D is not square, is empty, or has a non-finite or negative entry
///         (an infinite geodesic distance means a disconnected mesh);
///         ResourceError if B would exceed `opts.max_bytes`; ConvergenceError/NumericalError if
///         the eigensolver fails.
template <class Derived>
MdsResult classical_mds(const Eigen::MatrixBase<Derived>& D, const ClassicalMdsOptions& opts = {}) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> V;
  return detail::classical_mds_impl(D, opts, V);
}

}  // namespace descry
