// SPDX-License-Identifier: MPL-2.0
#pragma once
// Shared by the voxel tests: the brute-force generalised winding number oracle and a label diff.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <descry/mesh/eigen_mesh.hpp>
#include <descry/voxel/voxel_grid.hpp>
#include <numbers>
#include <vector>

namespace descry::test {

/// Labels |w_S| > 1/2 of every voxel centre of `g` (dense, index (k * ny + j) * nx + i), w_S the
/// generalised winding number of every triangle of `m`: O(N^3 F), Van Oosterom-Strackee per
/// triangle, written out independently of the library on plain arrays (an Eigen expression per
/// triangle is slow in the sanitiser build).
inline std::vector<std::uint8_t> brute_force_winding_labels(const EigenMesh& m, const VoxelGrid& g) {
  std::vector<double> T;
  for (Index f = 0; f < num_faces(m); ++f)
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) T.push_back(m.V(m.F(f, c), a));
  std::vector<std::uint8_t> d(static_cast<std::size_t>(g.num_cells()), 0);
  const double* t = T.data();
  const std::size_t nf = T.size() / 9;
  for (Index k = 0; k < g.dims[2]; ++k)
    for (Index j = 0; j < g.dims[1]; ++j)
      for (Index i = 0; i < g.dims[0]; ++i) {
        const Vector3 p = g.centre(i, j, k);
        const double px = p.x(), py = p.y(), pz = p.z();
        double w = 0;
        for (std::size_t f = 0; f < nf; ++f) {
          const double* q = t + 9 * f;
          const double ax = q[0] - px, ay = q[1] - py, az = q[2] - pz;
          const double bx = q[3] - px, by = q[4] - py, bz = q[5] - pz;
          const double cx = q[6] - px, cy = q[7] - py, cz = q[8] - pz;
          const double la = std::sqrt(ax * ax + ay * ay + az * az),
                       lb = std::sqrt(bx * bx + by * by + bz * bz),
                       lc = std::sqrt(cx * cx + cy * cy + cz * cz);
          const double num = ax * (by * cz - bz * cy) + ay * (bz * cx - bx * cz) + az * (bx * cy - by * cx);
          const double den = la * lb * lc + (ax * bx + ay * by + az * bz) * lc +
                             (ax * cx + ay * cy + az * cz) * lb + (bx * cx + by * cy + bz * cz) * la;
          w += 2.0 * std::atan2(num, den);
        }
        d[(static_cast<std::size_t>(k) * g.dims[1] + j) * g.dims[0] + i] =
            std::abs(w / (4 * std::numbers::pi)) > 0.5;
      }
  return d;
}

/// Number of positions where two label arrays of equal size differ.
inline std::size_t mismatches(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}

}  // namespace descry::test
