// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <algorithm>
#include <vector>

#include <descry/linalg/cotan_laplacian.hpp>
#include <descry/linalg/mass_matrix.hpp>
#include <descry/linalg/sparse_ldlt.hpp>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("spectral") {
  TEST_CASE("nested dissection ordering is a permutation; SparseLdlt solves like a plain LDLT") {
    const auto m = test::torus(40, 16);
    const auto C = cotan_laplacian(m);
    const auto a = vertex_areas(m);
    Eigen::SparseMatrix<double> A = C;
    for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += 0.01 * a[i];
    const auto P = nested_dissection_ordering(A, m.V, 8);
    std::vector<int> seen(static_cast<std::size_t>(A.rows()), 0);
    for (Eigen::Index i = 0; i < P.size(); ++i) {
      REQUIRE(P.indices()[i] >= 0);
      REQUIRE(P.indices()[i] < A.rows());
      ++seen[P.indices()[i]];
    }
    CHECK(std::all_of(seen.begin(), seen.end(), [](int s) { return s == 1; }));
    const SparseLdlt nd(A, P);
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> amd(A);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 2.0);
    const Eigen::VectorXd x = nd.solve(b);
    CHECK((A * x - b).norm() < 1e-10 * b.norm());
    CHECK((x - amd.solve(b)).norm() < 1e-9 * x.norm());
    // The predicted fill is exact; the chosen ordering is never worse than either candidate.
    CHECK(ldlt_fill(A, P).first == doctest::Approx(static_cast<double>(nd.factor_nonzeros())));
    CHECK(ldlt_fill(A, amd_ordering(A)).first == doctest::Approx(static_cast<double>(amd.matrixL().nestedExpression().nonZeros())));
    const auto best = fill_reducing_ordering(A, m.V, FillOrdering::automatic, LdltBackend::eigen);
    CHECK(ldlt_fill(A, best).second <= std::min(ldlt_fill(A, P).second, ldlt_fill(A, amd_ordering(A)).second) * (1 + 1e-12) + 1.0);
    // Fill is compared on large meshes in bench/bench_spectral.cpp (on a mesh this small AMD wins).
    MESSAGE("fill: nested dissection " << nd.factor_nonzeros() << ", AMD " << amd.matrixL().nestedExpression().nonZeros());
    // A singular matrix is reported.
    Eigen::SparseMatrix<double> Z(3, 3);
    Z.insert(0, 0) = 1.0;
    Z.insert(1, 1) = -1.0;
    Z.insert(2, 2) = 0.0;
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> I(3);
    I.setIdentity();
    CHECK_THROWS_AS(SparseLdlt(Z, I), NumericalError);
  }
}
