// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Alignment of canonical forms before they are compared. An MDS embedding is defined only up to
/// a rigid motion and a reflection (docs/algorithms.md, "MDS canonical forms"), so:
/// - `to_principal_axes(X)` centres X and rotates it onto its principal axes (descending
///   variance), with each axis' sign fixed by the sign of the third moment (deterministic);
/// - `aligned_distance(X, Y, opts, dist)` compares two forms under a policy:
///   `AlignmentMethod::none` (as given), `principal_axes` (both to principal axes, then the
///   minimum over the 8 sign flips diag(+-1, +-1, +-1), which covers the axis-sign ambiguity
///   and reflections), or `principal_axes_icp` (then rigid ICP from the best flip).
/// If two principal variances are nearly equal the axes in their plane are unstable; then the
/// flips are combined with a coarse search over rotations in that plane (and ICP, if chosen,
/// refines the best start).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/mds/hausdorff.hpp"
#include "descry/mds/kd_tree.hpp"
#include "descry/mds/triangle_bvh.hpp"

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
  /// Two principal variances closer than this relative amount make the axes in their plane
  /// unstable; then the flips are combined with a coarse search over rotations about the third
  /// axis (`coarse_steps` angles over 360 degrees) before ICP. 0 disables the search.
  double degenerate_tolerance = 0.1;
  int coarse_steps = 24;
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
  if (!detail::all_finite(X)) throw InvalidArgument("principal_frame: non-finite coordinate");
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
  double distance = 0;  ///< the policy's distance after alignment (metres)
  int flip = 0;         ///< the sign flip (see sign_flips) of the chosen start, 0 for `none`
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< X' = X_pa R + t (X_pa: X in principal axes)
  Vector3 t = Vector3::Zero();
  int icp_iterations = 0;  ///< ICP iterations run
};

namespace detail {
/// Candidate rotations R (X' = Xa R) of aligned_distance: the 8 flips, times rotations about an
/// axis whose plane has two nearly equal variances in either frame (a coarse rotation search;
/// docs/algorithms.md, "MDS canonical forms").
inline std::vector<Eigen::Matrix3d> alignment_candidates(const PrincipalFrame& fx, const PrincipalFrame& fy,
                                                         const AlignmentOptions& opts) {
  const auto flips = sign_flips();
  std::vector<int> spin_axes;
  if (opts.degenerate_tolerance > 0 && opts.coarse_steps > 1) {
    auto close = [&](int i, int j) {
      for (const PrincipalFrame* f : {&fx, &fy}) {
        const double a = f->variances[i], b = f->variances[j];
        if (std::abs(a - b) <= opts.degenerate_tolerance * std::max(a, b)) return true;
      }
      return false;
    };
    if (close(0, 1)) spin_axes.push_back(2);
    if (close(1, 2)) spin_axes.push_back(0);
  }
  std::vector<Eigen::Matrix3d> cands;
  for (const auto& F : flips) cands.push_back(F);
  for (int axis : spin_axes)
    for (int k = 1; k < opts.coarse_steps; ++k) {
      const Eigen::Matrix3d Rot =
          Eigen::AngleAxisd(2.0 * 3.14159265358979323846 * k / opts.coarse_steps, Vector3::Unit(axis))
              .toRotationMatrix();
      for (const auto& F : flips) cands.push_back(F * Rot);
    }
  return cands;
}

/// Rigid ICP (proper rotations) of the points Xc onto a target: `match(p)` is the target point
/// matched to p (its nearest point, or closest surface point) and its squared distance. Returns
/// R, t with the moved points Xc R + t (row vectors); `iterations` counts the steps run.
template <class Match>
std::pair<Eigen::Matrix3d, Vector3> rigid_icp(const PointMatrix& Xc, const AlignmentOptions& opts,
                                              Match&& match, int& iterations) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Vector3 t = Vector3::Zero();
  double prev = std::numeric_limits<double>::infinity();
  PointMatrix M(Xc.rows(), 3);
  for (int it = 0; it < opts.icp_iterations; ++it) {
    const PointMatrix cur = (Xc * R).rowwise() + t.transpose();
    double err = 0;
    for (Eigen::Index i = 0; i < cur.rows(); ++i) {
      Vector3 m;
      err += match(Vector3(cur.row(i).transpose()), m);
      M.row(i) = m.transpose();
    }
    err /= static_cast<double>(cur.rows());
    iterations = it + 1;
    if (std::isfinite(prev) && prev - err <= opts.icp_tolerance * prev) break;
    prev = err;
    const Vector3 cx = Xc.colwise().mean().transpose(), cm = M.colwise().mean().transpose();
    const Eigen::Matrix3d H = (Xc.rowwise() - cx.transpose()).transpose() * (M.rowwise() - cm.transpose());
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) S(2, 2) = -1;
    R = svd.matrixU() * S * svd.matrixV().transpose();  // row-vector convention: x' = x R
    t = cm - R.transpose() * cx;
  }
  return {R, t};
}
}  // namespace detail

/// Distance between two canonical forms after alignment.
/// \tparam Dist a policy with `operator()(QX, tree_of_X, QY, tree_of_Y)` (HausdorffDistance,
///         ChamferDistance): the distance of QX to tree Y and of QY to tree X.
/// \throws InvalidArgument for empty or non-finite point sets.
template <class Dist = HausdorffDistance>
AlignedDistance aligned_distance(const PointMatrix& X, const PointMatrix& Y,
                                 const AlignmentOptions& opts = {}, const Dist& dist = {}) {
  detail::check_point_sets(X, Y, "aligned_distance");
  AlignedDistance out;
  if (opts.method == AlignmentMethod::none) {
    out.distance = dist(X, KdTree3(X), Y, KdTree3(Y));
    return out;
  }
  const PrincipalFrame fx = principal_frame(X), fy = principal_frame(Y);
  const PointMatrix Xa = (X.rowwise() - fx.centroid.transpose()) * fx.axes;
  const PointMatrix Ya = (Y.rowwise() - fy.centroid.transpose()) * fy.axes;
  const KdTree3 tx(Xa), ty(Ya);
  const std::vector<Eigen::Matrix3d> cands = detail::alignment_candidates(fx, fy, opts);
  // d(Xa R, Ya) = d(Xa, Ya R^T) for orthogonal R, so the two trees serve every candidate.
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const PointMatrix XR = Xa * cands[i], YR = Ya * cands[i].transpose();
    const double d = dist(XR, tx, YR, ty);
    if (d < best) {
      best = d;
      out.flip = static_cast<int>(i % 8);
      out.R = cands[i];
    }
  }
  out.distance = best;
  if (opts.method != AlignmentMethod::principal_axes_icp) return out;

  // Rigid ICP (proper rotations) from the best flip: match each point of X' to its nearest in Y,
  // solve the orthogonal Procrustes problem (Kabsch), repeat.
  const PointMatrix Xc = Xa * out.R;
  const auto [R, t] = detail::rigid_icp(
      Xc, opts,
      [&](const Vector3& p, Vector3& m) {
        const KdTree3::Hit h = ty.nearest(p);
        m = Ya.row(h.index).transpose();
        return h.dist2;
      },
      out.icp_iterations);
  const PointMatrix final_x = (Xc * R).rowwise() + t.transpose();
  const double d = dist(final_x, KdTree3(final_x), Ya, ty);
  if (d < out.distance) {  // ICP minimises a mean; keep it only when the policy agrees
    out.distance = d;
    out.R = out.R * R;
    out.t = t;
  }
  return out;
}

/// A canonical surface: embedded vertices, the triangles over them and the query samples (rows of
/// `vertices`), with a BVH of the triangles built once (shared by copies, never changed). The
/// value of BasicMds: two surfaces are compared from each one's samples to the other's triangles.
class CanonicalSurface {
 public:
  CanonicalSurface() = default;
  /// \param vertices m x 3 (metres); \param triangles corner indices into `vertices` (may be
  /// empty: then the surface is the vertex set); \param samples the query points, rows of
  /// `vertices` (at least one).
  /// \throws InvalidArgument for no vertex or sample, a non-finite coordinate, or an index out of range.
  CanonicalSurface(PointMatrix vertices, FaceMatrix triangles, std::vector<Index> samples)
      : V_(std::move(vertices)), F_(std::move(triangles)), samples_(std::move(samples)) {
    if (V_.rows() == 0 || samples_.empty()) throw InvalidArgument("CanonicalSurface: no vertex or no sample");
    Q_.resize(static_cast<Eigen::Index>(samples_.size()), 3);
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      if (samples_[i] < 0 || samples_[i] >= V_.rows())
        throw InvalidArgument("CanonicalSurface: sample " + std::to_string(samples_[i]) + " outside [0, " +
                              std::to_string(V_.rows()) + ")");
      Q_.row(static_cast<Eigen::Index>(i)) = V_.row(samples_[i]);
    }
    bvh_ = std::make_shared<const TriangleBvh>(V_, F_);
    frame_ = principal_frame(V_);
  }

  const PointMatrix& vertices() const { return V_; }
  const FaceMatrix& triangles() const { return F_; }
  const std::vector<Index>& samples() const { return samples_; }
  /// The samples' coordinates (rows of vertices() at samples()).
  const PointMatrix& sample_points() const { return Q_; }
  /// The BVH of the triangles. \pre not default-constructed.
  const TriangleBvh& surface() const { return *bvh_; }
  /// principal_frame(vertices()), computed once at construction (the alignment's frame).
  const PrincipalFrame& frame() const { return frame_; }
  bool empty() const { return !bvh_; }

  /// Same vertices, triangles and samples (the BVH follows from them).
  friend bool operator==(const CanonicalSurface& a, const CanonicalSurface& b) {
    return a.V_.rows() == b.V_.rows() && a.F_.rows() == b.F_.rows() && a.samples_ == b.samples_ &&
           a.V_ == b.V_ && a.F_ == b.F_;
  }

 private:
  PointMatrix V_;
  FaceMatrix F_;
  std::vector<Index> samples_;
  PointMatrix Q_;
  std::shared_ptr<const TriangleBvh> bvh_;
  PrincipalFrame frame_;
};

/// Distance between two canonical surfaces after alignment: each surface's samples against the
/// other's triangles (point to triangle), so two different samplings of one surface are 0 apart.
/// The frames are the principal frames of the vertices; the candidates (flips, coarse rotations)
/// and ICP as aligned_distance, ICP matching samples to their closest surface points. Unlike
/// aligned_distance, the result's R, t map X's own coordinates onto Y's: x' = x R + t.
/// \tparam Dist a SurfaceDistance (HausdorffDistance, ChamferDistance).
/// \throws InvalidArgument for an empty (default-constructed) surface.
template <class Dist = HausdorffDistance>
AlignedDistance aligned_surface_distance(const CanonicalSurface& X, const CanonicalSurface& Y,
                                         const AlignmentOptions& opts = {}, const Dist& dist = {}) {
  if (X.empty() || Y.empty()) throw InvalidArgument("aligned_surface_distance: empty canonical surface");
  AlignedDistance out;
  const PointMatrix &QX = X.sample_points(), &QY = Y.sample_points();
  if (opts.method == AlignmentMethod::none) {
    out.distance = dist(QX, Y.surface(), QY, X.surface());
    return out;
  }
  const PrincipalFrame &fx = X.frame(), &fy = Y.frame();
  // Candidate R maps X's principal frame onto Y's: x -> (x - cx) Ax R Ay^T + cy in Y's own
  // coordinates, and y -> (y - cy) Ay R^T Ax^T + cx back; both BVHs serve every candidate.
  auto to_y = [&](const PointMatrix& P, const Eigen::Matrix3d& M) -> PointMatrix {
    return ((P.rowwise() - fx.centroid.transpose()) * M).rowwise() + fy.centroid.transpose();
  };
  auto to_x = [&](const PointMatrix& P, const Eigen::Matrix3d& M) -> PointMatrix {
    return ((P.rowwise() - fy.centroid.transpose()) * M.transpose()).rowwise() + fx.centroid.transpose();
  };
  const std::vector<Eigen::Matrix3d> cands = detail::alignment_candidates(fx, fy, opts);
  // Equal frames and no flip: the map is the identity, applied exactly (so d(a, a) == 0).
  const bool same_frame = fx.centroid == fy.centroid && fx.axes == fy.axes;
  double best = std::numeric_limits<double>::infinity();
  Eigen::Matrix3d best_m = Eigen::Matrix3d::Identity();
  // A policy with `bounded` gives up on a candidate once it is known to be no better than the
  // best so far (the first minimum wins, so `>= best` loses): same minimum, flip and R.
  auto measure = [&](const PointMatrix& PX, const PointMatrix& PY) {
    if constexpr (requires { dist.bounded(PX, Y.surface(), PY, X.surface(), best); })
      return dist.bounded(PX, Y.surface(), PY, X.surface(), best);
    else
      return dist(PX, Y.surface(), PY, X.surface());
  };
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const bool identity = same_frame && cands[i] == Eigen::Matrix3d::Identity();
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
    if (!identity) M = fx.axes * cands[i] * fy.axes.transpose();
    const double d = identity ? measure(QX, QY) : measure(to_y(QX, M), to_x(QY, M));
    if (d < best) {
      best = d;
      best_m = M;
      out.flip = static_cast<int>(i % 8);
    }
  }
  out.distance = best;
  out.R = best_m;
  out.t = (fy.centroid.transpose() - fx.centroid.transpose() * best_m).transpose();
  if (opts.method != AlignmentMethod::principal_axes_icp) return out;

  // ICP in Y's coordinates: X's samples onto their closest points of Y's surface.
  const PointMatrix Xc = to_y(QX, best_m);
  const auto [R, t] = detail::rigid_icp(
      Xc, opts,
      [&](const Vector3& p, Vector3& m) {
        const TriangleBvh::Hit h = Y.surface().closest(p);
        m = h.point;
        return h.dist2;
      },
      out.icp_iterations);
  const PointMatrix moved_x = (Xc * R).rowwise() + t.transpose();
  // Y's samples through the inverse motion: y -> (y - t) R^T, then back to X's coordinates.
  const PointMatrix moved_y = to_x((QY.rowwise() - t.transpose()) * R.transpose(), best_m);
  const double d = measure(moved_x, moved_y);  // best == out.distance
  if (d < out.distance) {                      // ICP minimises a mean; keep it only when the policy agrees
    out.distance = d;
    out.R = best_m * R;
    out.t = (out.t.transpose() * R + t.transpose()).transpose();
  }
  return out;
}

}  // namespace descry
