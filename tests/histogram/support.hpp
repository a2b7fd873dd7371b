// SPDX-License-Identifier: MPL-2.0
#pragma once
// Shapes shared by the histogram tests.

#include <cmath>
#include <descry/mesh/eigen_mesh.hpp>
#include <numbers>

#include "support/meshes.hpp"

namespace descry::test {

inline EigenMesh rotated(EigenMesh m, const Eigen::Matrix3d& R) {
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) m.V.row(v) = (R * Vector3(m.V.row(v))).transpose();
  return m;
}

inline Eigen::Matrix3d rot_z(double deg) {
  return Eigen::AngleAxisd(deg * std::numbers::pi / 180.0, Vector3::UnitZ()).toRotationMatrix();
}

/// A human-sized asymmetric figure (metres, +Z up): a body, a head, one arm along +x, a leg pair,
/// a sphere "bag" in front (+y). Several disjoint closed components, no symmetry about Z.
inline EigenMesh figure() {
  EigenMesh m = translated(box(0.4, 0.25, 0.7), {-0.2, -0.125, 0.8});             // torso
  m = disjoint_union(m, translated(icosphere(2, 0.12), {0.0, 0.0, 1.65}));        // head
  m = disjoint_union(m, translated(box(0.6, 0.1, 0.1), {0.25, -0.05, 1.35}));     // right arm, horizontal
  m = disjoint_union(m, translated(box(0.12, 0.12, 0.75), {-0.18, -0.06, 0.0}));  // left leg
  m = disjoint_union(m, translated(box(0.12, 0.12, 0.6), {0.06, 0.05, 0.1}));     // right leg, forward
  m = disjoint_union(m, translated(icosphere(2, 0.15), {-0.35, 0.3, 1.0}));       // bag
  return m;
}

}  // namespace descry::test
