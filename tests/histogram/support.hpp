// SPDX-License-Identifier: MPL-2.0
#pragma once
// Shapes shared by the histogram tests.

#include <cmath>
#include <descry/mesh/eigen_mesh.hpp>
#include <numbers>

#include "support/meshes.hpp"

namespace descry::test {

inline EigenMesh translated(EigenMesh m, const Vector3& t) {
  m.V.rowwise() += t.transpose();
  return m;
}

inline EigenMesh merged(const EigenMesh& a, const EigenMesh& b) {
  EigenMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<Index>(a.V.rows())).matrix();
  return m;
}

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
  EigenMesh m = translated(box(0.4, 0.25, 0.7), {-0.2, -0.125, 0.8});     // torso
  m = merged(m, translated(icosphere(2, 0.12), {0.0, 0.0, 1.65}));        // head
  m = merged(m, translated(box(0.6, 0.1, 0.1), {0.25, -0.05, 1.35}));     // right arm, horizontal
  m = merged(m, translated(box(0.12, 0.12, 0.75), {-0.18, -0.06, 0.0}));  // left leg
  m = merged(m, translated(box(0.12, 0.12, 0.6), {0.06, 0.05, 0.1}));     // right leg, forward
  m = merged(m, translated(icosphere(2, 0.15), {-0.35, 0.3, 1.0}));       // bag
  return m;
}

}  // namespace descry::test
