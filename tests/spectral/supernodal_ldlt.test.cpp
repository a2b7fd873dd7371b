// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <descry/io/read_mesh.hpp>
#include <descry/linalg/cotan_laplacian.hpp>
#include <descry/linalg/mass_matrix.hpp>
#include <descry/linalg/sparse_ldlt.hpp>
#include <descry/linalg/supernodal_cholesky.hpp>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "support/meshes.hpp"

using namespace descry;

namespace supernodal_test {

Eigen::SparseMatrix<double> shifted_laplacian(const EigenMesh& m, double shift) {
  const auto C = cotan_laplacian(m);
  const auto a = vertex_areas(m);
  Eigen::SparseMatrix<double> A = C;
  for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) += shift * a[i];
  A.makeCompressed();
  return A;
}

Eigen::VectorXd rhs(Eigen::Index n) { return Eigen::VectorXd::LinSpaced(n, -1.0, 2.0).array().sin() + 0.25; }

// Eigen's SimplicialLDLT with its own AMD: an independent reference solution.
Eigen::VectorXd eigen_solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  REQUIRE(ldlt.info() == Eigen::Success);
  return ldlt.solve(b);
}

SymmetricPermutation identity(Eigen::Index n) {
  SymmetricPermutation I(n);
  I.setIdentity();
  return I;
}

bool bit_identical(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() &&
         (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

}  // namespace supernodal_test

using supernodal_test::bit_identical;
using supernodal_test::eigen_solve;
using supernodal_test::identity;
using supernodal_test::rhs;

TEST_SUITE("spectral") {
  TEST_CASE(
      "supernodal LDL^T: same solutions and the same structural fill as Eigen's on cotangent matrices") {
    struct Case {
      const char* name;
      EigenMesh mesh;
    };
    std::vector<Case> cases;
    cases.push_back({"icosphere(3)", test::icosphere(3)});
    cases.push_back({"grid 24x20 (boundary)", test::grid(24, 20)});
    cases.push_back({"torus(40,16)", test::torus(40, 16)});
    cases.push_back({"CGAL elephant", read_mesh(test::cgal_mesh("meshes/elephant.off"))});
    for (const auto& c : cases) {
      CAPTURE(c.name);
      const auto A = supernodal_test::shifted_laplacian(c.mesh, 0.1);
      const Eigen::VectorXd b = rhs(A.rows());
      for (FillOrdering how : {FillOrdering::amd, FillOrdering::nested_dissection}) {
        const SymmetricPermutation P = fill_reducing_ordering(A, c.mesh.V, how, LdltBackend::eigen);
        const SparseLdlt s(A, P, "t", LdltBackend::supernodal), e(A, P, "t", LdltBackend::eigen);
        REQUIRE(s.backend() == LdltBackend::supernodal);
        const Eigen::VectorXd x = s.solve(b), xr = eigen_solve(A, b);
        CHECK((A * x - b).norm() <= 1e-13 * b.norm() * (1.0 + x.norm()));
        CHECK((x - xr).norm() <= 1e-12 * xr.norm());
        CHECK((x - e.solve(b)).norm() <= 1e-12 * xr.norm());
        // Liu's structural count: amalgamation zeros are not counted (nor stored).
        CHECK(s.factor_nonzeros() == e.factor_nonzeros());
        REQUIRE(s.symbolic());
        CHECK(s.symbolic()->nonzeros == static_cast<double>(e.factor_nonzeros()));
        CHECK(static_cast<Eigen::Index>(s.symbolic()->rowidx.size()) == e.factor_nonzeros());
      }
    }
  }

  TEST_CASE(
      "supernodal analysis: supernodes tile the columns, post-ordered, rows sorted, parents above children") {
    const auto m = test::torus(40, 16);
    const auto A = supernodal_test::shifted_laplacian(m, 0.1);
    const SupernodalSymbolic S = supernodal_analysis(A, amd_ordering(A));
    const int ns = S.num_supernodes();
    REQUIRE(ns > 1);
    CHECK(ns < S.n);  // amalgamation made some wider than one column
    CHECK(S.super.front() == 0);
    CHECK(S.super.back() == S.n);
    std::vector<int> seen(static_cast<std::size_t>(S.n), 0);
    for (int v : S.perm) ++seen[static_cast<std::size_t>(v)];
    CHECK(std::all_of(seen.begin(), seen.end(), [](int k) { return k == 1; }));
    int roots = 0;
    for (int s = 0; s < ns; ++s) {
      const int nc = S.super[s + 1] - S.super[s];
      CHECK(nc >= 1);
      for (int t = S.pi[s]; t + 1 < S.pi[s + 1]; ++t) CHECK(S.rows[t] < S.rows[t + 1]);
      for (int t = 0; t < nc; ++t) CHECK(S.rows[S.pi[s] + t] == S.super[s] + t);
      if (S.parent[s] < 0)
        ++roots;
      else
        CHECK(S.parent[s] > s);
    }
    CHECK(roots == 1);  // a connected mesh has one elimination tree
    // Explicit zeros of amalgamation: present, but a minority.
    CHECK(S.padding > 0.0);
    CHECK(S.padding < 0.5 * (S.nonzeros + S.n));
    // No amalgamation at all: only maximal supernodes and no padding, same fill.
    SupernodalAmalgamation none;
    none.nrelax = {0, 0, 0};
    none.zrelax = {0.0, 0.0, 0.0};
    const SupernodalSymbolic F = supernodal_analysis(A, amd_ordering(A), none);
    CHECK(F.padding == 0.0);
    CHECK(F.nonzeros == S.nonzeros);
    CHECK(F.num_supernodes() > ns);
    const Eigen::VectorXd b = rhs(A.rows());
    const SparseLdlt fs(A, std::make_shared<const SupernodalSymbolic>(F), "t");
    CHECK((fs.solve(b) - eigen_solve(A, b)).norm() <= 1e-12 * eigen_solve(A, b).norm());
  }

  TEST_CASE("supernodal LDL^T: indefinite, singular and non-finite matrices are NumericalError") {
    const auto m = test::icosphere(2);
    const auto C = cotan_laplacian(m);
    const auto a = vertex_areas(m);
    // C - 10 R: the sphere's eigenvalues 2 and 6 lie below 10, so it is indefinite.
    Eigen::SparseMatrix<double> A = C;
    for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) -= 10.0 * a[i];
    const auto P = amd_ordering(A);
    CHECK_THROWS_AS(SparseLdlt(A, P, "t", LdltBackend::supernodal), NumericalError);
    std::string message;
    try {
      const SparseLdlt f(A, P, "who", LdltBackend::supernodal);
    } catch (const NumericalError& e) {
      message = e.what();
    }
    CHECK(message.rfind("who: ", 0) == 0);
    CHECK(message.find("not positive definite") != std::string::npos);
    // Singular: an explicit zero row and column.
    Eigen::SparseMatrix<double> Z = supernodal_test::shifted_laplacian(m, 0.1);
    for (Eigen::SparseMatrix<double>::InnerIterator it(Z, 7); it; ++it) {
      it.valueRef() = 0.0;
      Z.coeffRef(7, it.row()) = 0.0;
    }
    CHECK_THROWS_AS(SparseLdlt(Z, P, "t", LdltBackend::supernodal), NumericalError);
    // A NaN on the diagonal.
    Eigen::SparseMatrix<double> N = supernodal_test::shifted_laplacian(m, 0.1);
    N.coeffRef(3, 3) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(SparseLdlt(N, P, "t", LdltBackend::supernodal), NumericalError);
    // The tiny diagonal examples of sparse_ldlt.test.cpp.
    Eigen::SparseMatrix<double> D(3, 3);
    D.insert(0, 0) = 1.0;
    D.insert(1, 1) = -1.0;
    D.insert(2, 2) = 0.0;
    CHECK_THROWS_AS(SparseLdlt(D, identity(3), "t", LdltBackend::supernodal), NumericalError);
  }

  TEST_CASE("supernodal LDL^T: a NaN in a large dense front is NumericalError, not an FP trap") {
    // The root front of icosphere(4) under AMD is past kSupernodalSmallFront, so it goes to the
    // Eigen kernels, which compare their entries (FE_INVALID is trapped in the tests).
    const auto m = test::icosphere(4);
    Eigen::SparseMatrix<double> A = supernodal_test::shifted_laplacian(m, 0.1);
    const SupernodalSymbolic S = supernodal_analysis(A, amd_ordering(A));
    const auto last = static_cast<std::size_t>(S.num_supernodes() - 1);
    const std::int64_t front =
        static_cast<std::int64_t>(S.pi[last + 1] - S.pi[last]) * (S.super[last + 1] - S.super[last]);
    REQUIRE(front > detail::kSupernodalSmallFront);
    const int v = S.perm[static_cast<std::size_t>(S.n - 1)];  // eliminated last: in the root front
    A.coeffRef(v, v) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(supernodal_factor(S, A, "t"), NumericalError);
    A.coeffRef(v, v) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(supernodal_factor(S, A, "t"), NumericalError);
  }

  TEST_CASE("supernodal_analysis: P must be a permutation; supernodal_factor names a size mismatch") {
    const auto m = test::icosphere(1);
    const Eigen::SparseMatrix<double> A = supernodal_test::shifted_laplacian(m, 0.1);
    auto P = amd_ordering(A);
    P.indices()[0] = P.indices()[1];
    CHECK_THROWS_AS(supernodal_analysis(A, P), InvalidArgument);
    const SupernodalSymbolic S = supernodal_analysis(A, amd_ordering(A));
    const Eigen::SparseMatrix<double> B = supernodal_test::shifted_laplacian(test::icosphere(2), 0.1);
    std::string message;
    try {
      (void)supernodal_factor(S, B, "who");
    } catch (const InvalidArgument& e) {
      message = e.what();
    }
    CHECK(message.find("the analysis was for") != std::string::npos);
  }

  TEST_CASE("supernodal LDL^T on two threads: bit-identical factor and solutions") {
    const auto m = test::icosphere(4);  // 2562 vertices: enough work for the two-thread schedule
    const auto A = supernodal_test::shifted_laplacian(m, 1e-3);
    const auto S = std::make_shared<const SupernodalSymbolic>(supernodal_analysis(A, amd_ordering(A)));
    REQUIRE_FALSE(S->bins[0].empty());
    REQUIRE_FALSE(S->bins[1].empty());
    REQUIRE_FALSE(S->top.empty());
    // Both dense kernels run: the small fronts' loops and Eigen's blocked ones for the top.
    std::int64_t largest = 0;
    for (int s = 0; s < S->num_supernodes(); ++s)
      largest = std::max<std::int64_t>(
          largest, std::int64_t{S->pi[s + 1] - S->pi[s]} * (S->super[s + 1] - S->super[s]));
    CHECK(largest > detail::kSupernodalSmallFront);
    const auto f1 = supernodal_factor(*S, A, "t", 1);
    for (int rep = 0; rep < 3; ++rep) {
      const auto f2 = supernodal_factor(*S, A, "t", 2);
      CHECK(bit_identical(f1.val, f2.val));
      CHECK(bit_identical(f1.inv_d, f2.inv_d));
      CHECK(f1.rowidx == f2.rowidx);
    }
    const SparseLdlt s1(A, S, "t", 1), s2(A, S, "t", 2);
    const Eigen::VectorXd b = rhs(A.rows());
    const Eigen::VectorXd x1 = s1.solve(b), x2 = s2.solve(b);
    CHECK(std::memcmp(x1.data(), x2.data(), sizeof(double) * static_cast<std::size_t>(x1.size())) == 0);
    CHECK((x1 - eigen_solve(A, b)).norm() <= 1e-11 * x1.norm());
    // The constructor with an ordering and two factorisation threads: the same factor.
    const SparseLdlt s3(A, amd_ordering(A), "t", LdltBackend::supernodal, 2);
    const Eigen::VectorXd x3 = s3.solve(b);
    CHECK(std::memcmp(x1.data(), x3.data(), sizeof(double) * static_cast<std::size_t>(x1.size())) == 0);
    // A pivot failure on either thread (or in the top) is the same NumericalError.
    Eigen::SparseMatrix<double> I = A;
    const auto a = vertex_areas(m);
    for (Eigen::Index i = 0; i < I.rows(); ++i) I.coeffRef(i, i) -= 10.0 * a[i];
    CHECK_THROWS_AS(supernodal_factor(*S, I, "t", 2), NumericalError);
    CHECK_THROWS_AS(supernodal_factor(*S, I, "t", 1), NumericalError);
  }

  TEST_CASE("supernodal LDL^T: one symbolic analysis factors a second matrix of the same pattern") {
    const auto m = test::torus(30, 12);
    const auto C = cotan_laplacian(m);
    const auto a = vertex_areas(m);
    Eigen::SparseMatrix<double> A1 = C, A2 = C;
    for (Eigen::Index i = 0; i < C.rows(); ++i) {
      A1.coeffRef(i, i) += 1e-3 * a[i];
      A2.coeffRef(i, i) += 0.5 * a[i];
    }
    A1.makeCompressed();
    A2.makeCompressed();
    const SparseLdlt first(A1, amd_ordering(A1), "t", LdltBackend::supernodal);
    const SparseLdlt second(A2, first.symbolic(), "t");
    CHECK(second.symbolic() == first.symbolic());
    const Eigen::VectorXd b = rhs(A1.rows());
    CHECK((second.solve(b) - eigen_solve(A2, b)).norm() <= 1e-12 * eigen_solve(A2, b).norm());
    // A1 = C + 1e-3 R is ~100x worse conditioned than A2 (its smallest eigenvalue 1e-3).
    CHECK((first.solve(b) - eigen_solve(A1, b)).norm() <= 1e-10 * eigen_solve(A1, b).norm());
    // A matrix of another pattern is refused, as is a missing analysis.
    const auto other = supernodal_test::shifted_laplacian(test::torus(30, 11), 0.1);
    CHECK_THROWS_AS(SparseLdlt(other, first.symbolic(), "t"), InvalidArgument);
    CHECK_THROWS_AS(SparseLdlt(A2, std::shared_ptr<const SupernodalSymbolic>(), "t"), InvalidArgument);
    // An uncompressed matrix with the same entries is the same pattern.
    Eigen::SparseMatrix<double> U = A2;
    U.uncompress();
    CHECK((SparseLdlt(U, first.symbolic(), "t").solve(b) - second.solve(b)).norm() == 0.0);
  }

  TEST_CASE("supernodal LDL^T: disconnected (block-diagonal) patterns, 1x1, diagonal and empty matrices") {
    // Two meshes side by side: two elimination trees.
    const auto A1 = supernodal_test::shifted_laplacian(test::torus(20, 10), 0.1);
    const auto A2 = supernodal_test::shifted_laplacian(test::icosphere(2), 0.1);
    const Eigen::Index n1 = A1.rows(), n = n1 + A2.rows();
    std::vector<Eigen::Triplet<double>> t;
    for (int k = 0; k < A1.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A1, k); it; ++it)
        t.emplace_back(it.row(), it.col(), it.value());
    for (int k = 0; k < A2.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A2, k); it; ++it)
        t.emplace_back(it.row() + n1, it.col() + n1, it.value());
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(t.begin(), t.end());
    const SparseLdlt s(A, amd_ordering(A), "t", LdltBackend::supernodal);
    int roots = 0;
    for (int p : s.symbolic()->parent) roots += p < 0;
    CHECK(roots == 2);
    const Eigen::VectorXd b = rhs(n);
    CHECK((s.solve(b) - eigen_solve(A, b)).norm() <= 1e-12 * eigen_solve(A, b).norm());
    CHECK(s.factor_nonzeros() == SparseLdlt(A, amd_ordering(A), "t", LdltBackend::eigen).factor_nonzeros());

    // 1 x 1.
    Eigen::SparseMatrix<double> one(1, 1);
    one.insert(0, 0) = 4.0;
    const SparseLdlt s1(one, identity(1), "t", LdltBackend::supernodal);
    CHECK(s1.solve(Eigen::VectorXd::Constant(1, 2.0))[0] == 0.5);
    CHECK(s1.factor_nonzeros() == 0);
    // Diagonal: every column its own tree.
    Eigen::SparseMatrix<double> d(5, 5);
    for (int i = 0; i < 5; ++i) d.insert(i, i) = i + 1.0;
    const SparseLdlt sd(d, identity(5), "t", LdltBackend::supernodal);
    const Eigen::VectorXd xd = sd.solve(Eigen::VectorXd::Ones(5));
    for (int i = 0; i < 5; ++i) CHECK(xd[i] == doctest::Approx(1.0 / (i + 1.0)));
    // 0 x 0: nothing to factor, nothing to solve.
    Eigen::SparseMatrix<double> e(0, 0);
    const SparseLdlt se(e, identity(0), "t", LdltBackend::supernodal);
    CHECK(se.rows() == 0);
    CHECK(se.solve(Eigen::VectorXd(0)).size() == 0);
    // Sizes that do not match.
    CHECK_THROWS_AS(SparseLdlt(d, identity(4), "t", LdltBackend::supernodal), InvalidArgument);
  }
}
