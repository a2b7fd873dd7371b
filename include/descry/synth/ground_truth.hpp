// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Ground-truth dissimilarity of frames with known vertex correspondence (Huang et al.;
/// docs/algorithms.md, "Ground truth and temporal windows"): the mean distance between corresponding vertices
/// after removing translation (centroids superposed) and the best rotation about the vertical axis,
///
///   d_ij = (1/N) sum_k | (x_i^k - c_i) - R(w*) (x_j^k - c_j) |,   metres,
///
/// where w* minimises the summed squared distance, in closed form by 2D Procrustes on the
/// horizontal components: w* = atan2(sum q x p, sum q . p) with p, q the centred horizontal
/// coordinates of frames i and j. The binary ROC ground truth is this matrix through the
/// evaluation's own eq. 11 filter, eq. 13 normalisation and eq. 14 threshold (sequence/
/// temporal_filter.hpp BoxFilter, sequence/roc.hpp normalise_dissimilarity and classify_similar):
/// the data generator does not depend on the evaluation.

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/core/up_axis.hpp"

namespace descry::synth {

/// Ground-truth distance between two frames with the same vertices (#V by 3 each), metres.
/// \throws InvalidArgument if the sizes differ or are empty.
inline double ground_truth_distance(const VertexMatrix& A, const VertexMatrix& B,
                                    const Vector3& up = default_up()) {
  if (A.rows() != B.rows() || A.rows() == 0)
    throw InvalidArgument("ground_truth_distance: frames must have the same, non-zero number of vertices");
  const VerticalFrame fr = make_vertical_frame(up);
  const Eigen::RowVector3d ca = A.colwise().mean(), cb = B.colwise().mean();
  double sdot = 0, scross = 0;
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    const Vector3 p = (A.row(k) - ca).transpose(), q = (B.row(k) - cb).transpose();
    const double px = p.dot(fr.e1), py = p.dot(fr.e2), qx = q.dot(fr.e1), qy = q.dot(fr.e2);
    sdot += qx * px + qy * py;
    scross += qx * py - qy * px;
  }
  const double w = std::atan2(scross, sdot), c = std::cos(w), s = std::sin(w);
  double sum = 0;
  for (Eigen::Index k = 0; k < A.rows(); ++k) {
    const Vector3 p = (A.row(k) - ca).transpose(), q = (B.row(k) - cb).transpose();
    const double qx = q.dot(fr.e1), qy = q.dot(fr.e2), qz = q.dot(fr.up);
    const Vector3 rq = (c * qx - s * qy) * fr.e1 + (s * qx + c * qy) * fr.e2 + qz * fr.up;
    sum += (p - rq).norm();
  }
  return sum / static_cast<double>(A.rows());
}

/// Ground-truth matrix between two lists of frames of the same person (same vertices), metres.
inline Eigen::MatrixXd ground_truth_matrix(const std::vector<VertexMatrix>& a,
                                           const std::vector<VertexMatrix>& b,
                                           const Vector3& up = default_up()) {
  Eigen::MatrixXd D(static_cast<Eigen::Index>(a.size()), static_cast<Eigen::Index>(b.size()));
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      D(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = ground_truth_distance(a[i], b[j], up);
  return D;
}

/// Static self-similarity ground truth of one sequence: symmetric, zero diagonal, metres.
inline Eigen::MatrixXd ground_truth_matrix(const std::vector<VertexMatrix>& frames,
                                           const Vector3& up = default_up()) {
  const auto n = static_cast<Eigen::Index>(frames.size());
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j)
      D(i, j) = D(j, i) = ground_truth_distance(frames[i], frames[j], up);
  return D;
}

}  // namespace descry::synth
