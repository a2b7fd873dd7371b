// SPDX-License-Identifier: MPL-2.0
#pragma once
// Matrices shared by the linalg tests.

#include <Eigen/Sparse>
#include <descry/linalg/cotan_laplacian.hpp>
#include <descry/linalg/mass_matrix.hpp>
#include <descry/mesh/eigen_mesh.hpp>

namespace descry::test {

/// The cotangent Laplacian plus `shift` times the lumped vertex areas on the diagonal: symmetric
/// positive definite for shift > 0, the systems the heat method and the eigensolver factor.
inline Eigen::SparseMatrix<double> shifted_laplacian(const EigenMesh& m, double shift) {
  const auto C = cotan_laplacian(m);
  const auto a = vertex_areas(m);
  Eigen::SparseMatrix<double> A = C;
  for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += shift * a[i];
  A.makeCompressed();
  return A;
}

}  // namespace descry::test
