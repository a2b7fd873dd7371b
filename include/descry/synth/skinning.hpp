// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Linear-blend skinning of a rest-pose mesh. Weights come from the implicit body itself rather
/// than from bare bone distances: each vertex is weighted towards the primitives whose surface
/// it lies on, w_i = exp(-(d_i - d_min) / sigma) with d_i the primitive's signed distance, and a
/// primitive hands its weight to the joints that carry it (interpolated along a cone's axis, so
/// a skirt hem follows the thighs and long hair the upper back). Limbs that are close but
/// separate (inner thighs, arm and torso) therefore do not drag each other; blending happens
/// where primitives fuse (elbows, knees, shoulders). A few passes of averaging over the mesh
/// smooth the weights; at most four joints per vertex are kept.
///
/// Every posed frame has the rest mesh's vertices and faces, so correspondence is exact.

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "descry/mesh/adjacency.hpp"
#include "descry/mesh/eigen_mesh.hpp"
#include "descry/synth/implicit.hpp"
#include "descry/synth/skeleton.hpp"

namespace descry::synth {

struct SkinningOptions {
  double sigma = 0.012;      ///< falloff of the primitive weights, metres
  int smoothing_passes = 3;  ///< neighbour-averaging passes over the mesh
};

/// Up to 4 (joint, weight) pairs per vertex; unused slots have joint -1, weight 0.
struct SkinWeights {
  Eigen::Matrix<Index, Eigen::Dynamic, 4> joints;
  Eigen::Matrix<double, Eigen::Dynamic, 4> weights;
};

/// Skinning weights of `rest_mesh`, which must be the polygonisation of `rest_solid` (the
/// implicit body posed in the rest pose, with attachments).
inline SkinWeights compute_skin_weights(const EigenMesh& rest_mesh, const ImplicitSurface& rest_solid,
                                        const SkinningOptions& opt = {}) {
  if (!(opt.sigma > 0)) throw InvalidArgument("compute_skin_weights: sigma must be positive");
  const Index nv = num_vertices(rest_mesh);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(nv, joint_count);
  std::vector<double> d(rest_solid.primitives.size());
  for (Index v = 0; v < nv; ++v) {
    const Vector3 x = rest_mesh.V.row(v).transpose();
    double dmin = infinity;
    for (std::size_t i = 0; i < d.size(); ++i) {
      d[i] = primitive_distance(rest_solid.primitives[i], x);
      dmin = std::min(dmin, d[i]);
    }
    for (std::size_t i = 0; i < d.size(); ++i) {
      const double e = (d[i] - dmin) / opt.sigma;
      if (e > 8) continue;
      const double w = std::exp(-e);
      const Primitive& p = rest_solid.primitives[i];
      double s = 0;  // position along a cone axis
      if (p.kind != PrimitiveKind::ellipsoid) {
        const Vector3 ab = p.b - p.a;
        const double l2 = ab.squaredNorm();
        s = l2 > 0 ? std::clamp((x - p.a).dot(ab) / l2, 0.0, 1.0) : 0.0;
      }
      for (int k = 0; k < 3; ++k) {
        if (p.at_a.joint[k] >= 0) W(v, p.at_a.joint[k]) += w * (1 - s) * p.at_a.weight[k];
        if (p.at_b.joint[k] >= 0) W(v, p.at_b.joint[k]) += w * s * p.at_b.weight[k];
      }
    }
    const double sum = W.row(v).sum();
    if (sum > 0) W.row(v) /= sum;
  }
  if (opt.smoothing_passes > 0 && num_faces(rest_mesh) > 0) {
    const MeshAdjacency A = build_adjacency(rest_mesh);
    for (int pass = 0; pass < opt.smoothing_passes; ++pass) {
      Eigen::MatrixXd Wn = W;
      for (Index v = 0; v < nv; ++v) {
        const auto nb = A.neighbors(v);
        if (nb.empty()) continue;
        Eigen::RowVectorXd m = Eigen::RowVectorXd::Zero(joint_count);
        for (Index w : nb) m += W.row(w);
        Wn.row(v) = 0.5 * W.row(v) + 0.5 * m / static_cast<double>(nb.size());
      }
      W = Wn;
    }
  }
  SkinWeights sw;
  sw.joints.setConstant(nv, 4, -1);
  sw.weights.setZero(nv, 4);
  for (Index v = 0; v < nv; ++v) {
    std::array<std::pair<double, int>, joint_count> order;
    for (int j = 0; j < joint_count; ++j) order[j] = {W(v, j), j};
    std::partial_sort(order.begin(), order.begin() + 4, order.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    double sum = 0;
    for (int k = 0; k < 4; ++k)
      if (order[k].first > 1e-4) sum += order[k].first;
    if (!(sum > 0)) {  // cannot happen for a mesh of the solid; keep it rigid with the root
      sw.joints(v, 0) = pelvis;
      sw.weights(v, 0) = 1;
      continue;
    }
    for (int k = 0; k < 4; ++k)
      if (order[k].first > 1e-4) {
        sw.joints(v, k) = order[k].second;
        sw.weights(v, k) = order[k].first / sum;
      }
  }
  return sw;
}

/// Linear-blend skinning: x' = sum_j w_j M_j x, with M_j mapping rest-pose points carried by
/// joint j to the target pose (M_j = B_j(pose) * B_j(rest)^-1 of bone_transforms).
inline VertexMatrix skin(const VertexMatrix& rest, const SkinWeights& w, const JointFrames& M) {
  VertexMatrix out(rest.rows(), 3);
  for (Eigen::Index v = 0; v < rest.rows(); ++v) {
    const Vector3 x = rest.row(v).transpose();
    Vector3 y = Vector3::Zero();
    for (int k = 0; k < 4; ++k) {
      const Index j = w.joints(v, k);
      if (j >= 0) y += w.weights(v, k) * (M[j] * x);
    }
    out.row(v) = y.transpose();
  }
  return out;
}

/// The transforms that carry the rest pose to `pose`.
inline JointFrames rest_to_pose(const Skeleton& s, const Pose& rest, const Pose& pose) {
  const JointFrames B0 = bone_transforms(s, rest), B1 = bone_transforms(s, pose);
  JointFrames M;
  for (int j = 0; j < joint_count; ++j) M[j] = B1[j] * B0[j].inverse();
  return M;
}

}  // namespace descry::synth
