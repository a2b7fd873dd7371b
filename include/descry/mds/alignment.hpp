// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Alignment of canonical forms before they are compared. An MDS embedding is defined only up to
/// a rigid motion and a reflection (ALGORITHMS.md §5), so:
/// - `to_principal_axes(X)` centres X and rotates it onto its principal axes (descending
///   variance), with each axis' sign fixed by the sign of the third moment (deterministic);
/// - `aligned_distance(X, Y, opts, dist)` compares two forms under a policy:
///   `AlignmentMethod::none` (as given), `principal_axes` (both to principal axes, then the
///   minimum over the 8 sign flips diag(+-1, +-1, +-1), which covers the axis-sign ambiguity
///   and reflections), or `principal_axes_icp` (then rigid ICP from the best flip).
/// If two principal variances are nearly equal the axes are unstable; the 8 flips do not cover
/// that and ICP is the remedy (hence the option).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "descry/core/error.hpp"
#include "descry/mds/hausdorff.hpp"
#include "descry/mds/kd_tree.hpp"

namespace descry {

enum class AlignmentMethod {
  none,                ///< compare as given
  principal_axes,      ///< centre, principal axes, best of 8 sign flips (default)
  principal_axes_icp,  ///< as principal_axes, then rigid ICP refinement from the best flip
};

/// Options of aligned_distance().
struct AlignmentOptions {
  AlignmentMethod method = AlignmentMethod::principal_axes;
  /// ICP: iteration bound and stop when the mean squared residual improves by less than this
  /// relative amount.
  int icp_iterations = 30;
  double icp_tolerance = 1e-6;
};

/// Centroid, principal axes (columns, descending variance, right-handed not enforced: signs are
/// fixed by third moments) and the variances along them.
struct PrincipalFrame {
  Vector3 centroid = Vector3::Zero();
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
  Vector3 variances = Vector3::Zero();
};

/// \throws InvalidArgument for an empty or non-finite point set.
inline PrincipalFrame principal_frame(const PointMatrix& X) {
  if (X.rows() == 0) throw InvalidArgument("principal_frame: empty point set");
  if (!X.allFinite()) throw InvalidArgument("principal_frame: non-finite coordinate");
  PrincipalFrame f;
  f.centroid = X.colwise().mean().transpose();
  const PointMatrix C = X.rowwise() - f.centroid.transpose();
  const Eigen::Matrix3d cov = (C.transpose() * C) / static_cast<double>(X.rows());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  for (int k = 0; k < 3; ++k) {
    f.axes.col(k) = es.eigenvectors().col(2 - k);
    f.variances[k] = std::max(0.0, es.eigenvalues()[2 - k]);
  }
  // Third moment along each axis decides its sign (skew to +); a symmetric set keeps the solver's.
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd p = C * f.axes.col(k);
    if (p.array().cube().sum() < 0) f.axes.col(k) = -f.axes.col(k);
  }
  return f;
}

/// X centred and expressed in its principal frame (column k = coordinate along axis k).
inline PointMatrix to_principal_axes(const PointMatrix& X) {
  const PrincipalFrame f = principal_frame(X);
  return (X.rowwise() - f.centroid.transpose()) * f.axes;
}

/// The 8 diagonal sign matrices diag(+-1, +-1, +-1); index bit k set flips axis k.
inline std::array<Eigen::Matrix3d, 8> sign_flips() {
  std::array<Eigen::Matrix3d, 8> F;
  for (int i = 0; i < 8; ++i)
    F[i] = Vector3((i & 1) ? -1 : 1, (i & 2) ? -1 : 1, (i & 4) ? -1 : 1).asDiagonal();
  return F;
}

/// Result of aligned_distance().
struct AlignedDistance {
  double distance = 0;     ///< the policy's distance after alignment (metres)
  int flip = 0;            ///< the chosen sign flip (see sign_flips), 0 for `none`
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< X' = X_pa R + t (X_pa: X in principal axes)
  Vector3 t = Vector3::Zero();
  int icp_iterations = 0;  ///< ICP iterations run
};

/// Distance between two canonical forms after alignment.
/// \tparam Dist a policy with `operator()(QX, tree_of_X, QY, tree_of_Y)` (HausdorffDistance,
///         ChamferDistance): the distance of QX to tree Y and of QY to tree X.
/// \throws InvalidArgument for empty or non-finite point sets.
template <class Dist = HausdorffDistance>
AlignedDistance aligned_distance(const PointMatrix& X, const PointMatrix& Y, const AlignmentOptions& opts = {},
                                 const Dist& dist = {}) {
  detail::check_point_sets(X, Y, "aligned_distance");
  AlignedDistance out;
  if (opts.method == AlignmentMethod::none) {
    out.distance = dist(X, KdTree3(X), Y, KdTree3(Y));
    return out;
  }
  const PointMatrix Xa = to_principal_axes(X), Ya = to_principal_axes(Y);
  const KdTree3 tx(Xa), ty(Ya);
  const auto flips = sign_flips();
  // d(Xa F, Ya) = d(Xa, Ya F) for a sign matrix F, so the two trees serve all 8 flips.
  double best = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 8; ++i) {
    const PointMatrix XF = Xa * flips[i], YF = Ya * flips[i];
    const double d = dist(XF, tx, YF, ty);
    if (d < best) {
      best = d;
      out.flip = i;
    }
  }
  out.distance = best;
  out.R = flips[out.flip];
  if (opts.method != AlignmentMethod::principal_axes_icp) return out;

  // Rigid ICP (proper rotations) from the best flip: match each point of X' to its nearest in Y,
  // solve the orthogonal Procrustes problem (Kabsch), repeat.
  PointMatrix Xc = Xa * out.R;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Vector3 t = Vector3::Zero();
  double prev = std::numeric_limits<double>::infinity();
  PointMatrix M(X.rows(), 3);
  for (int it = 0; it < opts.icp_iterations; ++it) {
    const PointMatrix cur = (Xc * R).rowwise() + t.transpose();
    double err = 0;
    for (Eigen::Index i = 0; i < cur.rows(); ++i) {
      const KdTree3::Hit h = ty.nearest(cur.row(i).transpose());
      M.row(i) = Ya.row(h.index);
      err += h.dist2;
    }
    err /= static_cast<double>(cur.rows());
    out.icp_iterations = it + 1;
    if (prev - err <= opts.icp_tolerance * prev) break;
    prev = err;
    const Vector3 cx = Xc.colwise().mean().transpose(), cm = M.colwise().mean().transpose();
    const Eigen::Matrix3d H = (Xc.rowwise() - cx.transpose()).transpose() * (M.rowwise() - cm.transpose());
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) S(2, 2) = -1;
    R = svd.matrixU() * S * svd.matrixV().transpose();  // row-vector convention: x' = x R
    t = cm - R.transpose() * cx;
  }
  const PointMatrix final_x = (Xc * R).rowwise() + t.transpose();
  const double d = dist(final_x, KdTree3(final_x), Ya, ty);
  if (d < out.distance) {  // ICP minimises a mean; keep it only when the policy agrees
    out.distance = d;
    out.R = out.R * R;
    out.t = t;
  }
  return out;
}

}  // namespace descry
