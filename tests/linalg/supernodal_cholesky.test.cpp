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

#include "linalg/support.hpp"
#include "support/meshes.hpp"

using namespace descry;

namespace supernodal_test {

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

TEST_SUITE("linalg") {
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
      const auto A = test::shifted_laplacian(c.mesh, 0.1);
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
    const auto A = test::shifted_laplacian(m, 0.1);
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
    Eigen::SparseMatrix<double> Z = test::shifted_laplacian(m, 0.1);
    for (Eigen::SparseMatrix<double>::InnerIterator it(Z, 7); it; ++it) {
      it.valueRef() = 0.0;
      Z.coeffRef(7, it.row()) = 0.0;
    }
    CHECK_THROWS_AS(SparseLdlt(Z, P, "t", LdltBackend::supernodal), NumericalError);
    // A NaN on the diagonal.
    Eigen::SparseMatrix<double> N = test::shifted_laplacian(m, 0.1);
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
    Eigen::SparseMatrix<double> A = test::shifted_laplacian(m, 0.1);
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
    const Eigen::SparseMatrix<double> A = test::shifted_laplacian(m, 0.1);
    auto P = amd_ordering(A);
    P.indices()[0] = P.indices()[1];
    CHECK_THROWS_AS(supernodal_analysis(A, P), InvalidArgument);
    const SupernodalSymbolic S = supernodal_analysis(A, amd_ordering(A));
    const Eigen::SparseMatrix<double> B = test::shifted_laplacian(test::icosphere(2), 0.1);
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
    const auto A = test::shifted_laplacian(m, 1e-3);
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
    const auto other = test::shifted_laplacian(test::torus(30, 11), 0.1);
    CHECK_THROWS_AS(SparseLdlt(other, first.symbolic(), "t"), InvalidArgument);
    CHECK_THROWS_AS(SparseLdlt(A2, std::shared_ptr<const SupernodalSymbolic>(), "t"), InvalidArgument);
    // An uncompressed matrix with the same entries is the same pattern.
    Eigen::SparseMatrix<double> U = A2;
    U.uncompress();
    CHECK((SparseLdlt(U, first.symbolic(), "t").solve(b) - second.solve(b)).norm() == 0.0);
  }

  TEST_CASE("supernodal LDL^T: disconnected (block-diagonal) patterns, 1x1, diagonal and empty matrices") {
    // Two meshes side by side: two elimination trees.
    const auto A1 = test::shifted_laplacian(test::torus(20, 10), 0.1);
    const auto A2 = test::shifted_laplacian(test::icosphere(2), 0.1);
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

// The steps of supernodal_analysis() one by one, on matrices small enough to check by hand.
namespace supernodal_steps_test {

using Pairs = std::vector<std::pair<int, int>>;

// The SPD matrix with the given off-diagonal pattern (-1 entries, both triangles stored) and a
// dominant diagonal (degree + 1).
Eigen::SparseMatrix<double> with_edges(int n, const Pairs& edges) {
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> degree(static_cast<std::size_t>(n), 0.0);
  for (const auto& [a, b] : edges) {
    t.emplace_back(a, b, -1.0);
    t.emplace_back(b, a, -1.0);
    ++degree[static_cast<std::size_t>(a)];
    ++degree[static_cast<std::size_t>(b)];
  }
  for (int i = 0; i < n; ++i) t.emplace_back(i, i, degree[static_cast<std::size_t>(i)] + 1.0);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}
Eigen::SparseMatrix<double> tridiagonal(int n) {
  Pairs e;
  for (int i = 0; i + 1 < n; ++i) e.emplace_back(i, i + 1);
  return with_edges(n, e);
}
// Arrow: vertex `hub` coupled to every other vertex.
Eigen::SparseMatrix<double> arrow(int n, int hub) {
  Pairs e;
  for (int i = 0; i < n; ++i)
    if (i != hub) e.emplace_back(std::min(i, hub), std::max(i, hub));
  return with_edges(n, e);
}
Eigen::SparseMatrix<double> dense(int n) {
  Pairs e;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) e.emplace_back(i, j);
  return with_edges(n, e);
}
std::vector<int> identity_positions(int n) {
  std::vector<int> pos(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) pos[static_cast<std::size_t>(i)] = i;
  return pos;
}
std::vector<int> etree(const Eigen::SparseMatrix<double>& A, const std::vector<int>& pos) {
  return descry::detail::elimination_tree(descry::detail::permuted_lower_rows(A, pos.data()));
}
// No amalgamation at all: the fundamental supernodes.
const descry::SupernodalAmalgamation kNoRelax{{0, 0, 0}, {0.0, 0.0, 0.0}};

// The fundamental supernodes of A in its own order (its elimination tree post-ordered already).
descry::detail::FundamentalSupernodes fundamental(const Eigen::SparseMatrix<double>& A,
                                                  std::vector<int>& par) {
  const int n = static_cast<int>(A.rows());
  const std::vector<int> pos = identity_positions(n);
  const auto rows = descry::detail::permuted_lower_rows(A, pos.data());
  par = descry::detail::elimination_tree(rows);
  REQUIRE(descry::detail::tree_postorder(par) == pos);
  const auto cols = descry::detail::postordered_lower_columns(rows, pos, pos, pos);
  return descry::detail::fundamental_supernodes(par, cols, descry::detail::tree_children(par));
}

}  // namespace supernodal_steps_test

TEST_SUITE("linalg") {
  TEST_CASE("supernodal steps: permuted_lower_rows lists B = P A P^T's strict lower rows with A's indices") {
    using namespace supernodal_steps_test;
    // 3 x 3 dense, both triangles stored: column-major indices 0..8, diagonal at 0, 4, 8.
    const auto A = dense(3);
    const std::vector<int> id = identity_positions(3);
    const auto R = detail::permuted_lower_rows(A, id.data());
    CHECK(R.ptr == std::vector<int>{0, 0, 1, 3});
    CHECK(R.col == std::vector<int>{0, 0, 1});
    CHECK(R.src == std::vector<int>{1, 2, 5});  // A(1,0), A(2,0), A(2,1)
    CHECK(R.diag_src == std::vector<int>{0, 4, 8});
    // Reversed order: vertex v at position 2 - v. Row 1 of B (vertex 1) has A(2,1) in column 0;
    // row 2 (vertex 0) has A(1,0) in column 1 and A(2,0) in column 0, in A's order.
    const std::vector<int> rev{2, 1, 0};
    const auto Q = detail::permuted_lower_rows(A, rev.data());
    CHECK(Q.ptr == std::vector<int>{0, 0, 1, 3});
    CHECK(Q.col == std::vector<int>{0, 1, 0});
    CHECK(Q.src == std::vector<int>{5, 1, 2});
  }

  TEST_CASE("supernodal steps: elimination trees of tridiagonal, arrow, dense and block-diagonal patterns") {
    using namespace supernodal_steps_test;
    const auto id5 = identity_positions(5);
    CHECK(etree(tridiagonal(5), id5) == std::vector<int>{1, 2, 3, 4, -1});  // a path
    CHECK(etree(arrow(5, 4), id5) == std::vector<int>{4, 4, 4, 4, -1});     // hub last: a star
    CHECK(etree(arrow(5, 0), id5) == std::vector<int>{1, 2, 3, 4, -1});     // hub first: fill, a path
    CHECK(etree(dense(4), identity_positions(4)) == std::vector<int>{1, 2, 3, -1});
    CHECK(etree(with_edges(4, {{0, 1}, {2, 3}}), identity_positions(4)) == std::vector<int>{1, -1, 3, -1});
    CHECK(etree(with_edges(3, {}), identity_positions(3)) == std::vector<int>{-1, -1, -1});
    // The ordering moves the hub last: a star again (labels are elimination positions).
    const std::vector<int> hub_last{4, 0, 1, 2, 3};
    CHECK(etree(arrow(5, 0), hub_last) == std::vector<int>{4, 4, 4, 4, -1});
  }

  TEST_CASE("supernodal steps: tree_postorder and tree_children (roots and children ascending)") {
    const std::vector<int> parent{4, 3, 4, 4, -1};  // 4 <- {0, 2, 3}, 3 <- {1}
    CHECK(detail::tree_postorder(parent) == std::vector<int>{0, 2, 1, 3, 4});
    const auto K = detail::tree_children(parent);
    CHECK(K.ptr == std::vector<int>{0, 0, 0, 0, 1, 4});
    CHECK(K.idx == std::vector<int>{1, 0, 2, 3});
    CHECK(detail::tree_postorder({-1, 0, -1, 2}) == std::vector<int>{1, 0, 3, 2});  // a forest
    CHECK(detail::tree_postorder({1, 2, 3, -1}) == std::vector<int>{0, 1, 2, 3});   // a path
    CHECK(detail::tree_postorder({}).empty());
  }

  TEST_CASE("supernodal steps: fundamental supernodes and their rows below") {
    using namespace supernodal_steps_test;
    std::vector<int> par;
    // Tridiagonal: column j's structure {j+1} differs from {j+1} \ {j+1} = {} of its
    // predecessor, so only the last two columns share a supernode.
    auto fs = fundamental(tridiagonal(5), par);
    CHECK(fs.first == std::vector<int>{0, 1, 2, 3, 5});
    CHECK(fs.below_ptr == std::vector<int>{0, 1, 2, 3, 3});
    CHECK(fs.below == std::vector<int>{1, 2, 3});
    CHECK(fs.col == std::vector<int>{0, 1, 2, 3, 3});
    // Arrow, hub last: leaves {0}, {1}, {2}, each with row 4 below, and {3, 4}.
    fs = fundamental(arrow(5, 4), par);
    CHECK(fs.first == std::vector<int>{0, 1, 2, 3, 5});
    CHECK(fs.below == std::vector<int>{4, 4, 4});
    // Dense: one supernode; block-diagonal: one per block.
    fs = fundamental(dense(4), par);
    CHECK(fs.first == std::vector<int>{0, 4});
    CHECK(fs.below.empty());
    fs = fundamental(with_edges(4, {{0, 1}, {2, 3}}), par);
    CHECK(fs.first == std::vector<int>{0, 2, 4});
  }

  TEST_CASE("supernodal steps: relaxed amalgamation merges small supernodes, counting the zeros it adds") {
    using namespace supernodal_steps_test;
    std::vector<int> par;
    const auto fs = fundamental(tridiagonal(5), par);
    // Default rule: {0}, {1}, {2} merge up while at most 4 columns; {0,1,2} + {3,4} has 5
    // columns, 9 structural entries of 15 (z = 0.4 < 0.8 with at most 16 columns): merged too.
    const auto m = detail::relaxed_amalgamation(fs, par, {});
    CHECK(m.alive == std::vector<char>{0, 0, 0, 1});
    CHECK(m.first[3] == 0);
    CHECK(m.nc[3] == 5);
    CHECK(m.nnz[3] == 9.0);
    const auto none = detail::relaxed_amalgamation(fs, par, kNoRelax);
    CHECK(none.alive == std::vector<char>{1, 1, 1, 1});
    // Through the analysis: one 5-column supernode, 4 entries of L below the diagonal, 6 zeros.
    const auto S = supernodal_analysis(tridiagonal(5), supernodal_test::identity(5));
    CHECK(S.super == std::vector<int>{0, 5});
    CHECK(S.nonzeros == 4.0);
    CHECK(S.padding == 6.0);
    const auto F = supernodal_analysis(tridiagonal(5), supernodal_test::identity(5), kNoRelax);
    CHECK(F.super == std::vector<int>{0, 1, 2, 3, 5});
    CHECK(F.padding == 0.0);
  }

  TEST_CASE("supernodal steps: column counts and rows of the column form leave the amalgamation zeros out") {
    using namespace supernodal_steps_test;
    for (const auto& relax : {SupernodalAmalgamation{}, kNoRelax}) {
      const auto T = supernodal_analysis(tridiagonal(5), supernodal_test::identity(5), relax);
      CHECK(T.colptr == std::vector<int>{0, 1, 2, 3, 4, 4});
      CHECK(T.rowidx == std::vector<int>{1, 2, 3, 4});
      const auto R = supernodal_analysis(arrow(5, 4), supernodal_test::identity(5), relax);
      CHECK(R.colptr == std::vector<int>{0, 1, 2, 3, 4, 4});
      CHECK(R.rowidx == std::vector<int>{4, 4, 4, 4});
      const auto D = supernodal_analysis(dense(4), supernodal_test::identity(4), relax);
      CHECK(D.colptr == std::vector<int>{0, 3, 5, 6, 6});
      CHECK(D.rowidx == std::vector<int>{1, 2, 3, 2, 3, 3});
    }
  }

  TEST_CASE("supernodal steps: supernodal tree, relative maps, scatter map and stack sizes") {
    using namespace supernodal_steps_test;
    // Arrow, hub last, fundamental supernodes {0}, {1}, {2}, {3, 4}: rows [0 4], [1 4], [2 4],
    // [3 4]; each leaf's update row 4 is row 1 of the root's.
    const auto S = supernodal_analysis(arrow(5, 4), supernodal_test::identity(5), kNoRelax);
    CHECK(S.pi == std::vector<int>{0, 2, 4, 6, 8});
    CHECK(S.rows == std::vector<int>{0, 4, 1, 4, 2, 4, 3, 4});
    CHECK(S.parent == std::vector<int>{3, 3, 3, -1});
    CHECK(S.child_ptr == std::vector<int>{0, 0, 0, 0, 3});
    CHECK(S.child == std::vector<int>{0, 1, 2});
    CHECK(S.relmap == std::vector<int>{-1, 1, -1, 1, -1, 1, -1, -1});
    // Three 1 x 1 updates pile up before the root takes them.
    CHECK(S.stack_need[0] == 3);
    CHECK(S.max_update == 1);
    CHECK(S.max_front == 4);
    CHECK(S.bins[0].empty());  // far too small to split
    // Tridiagonal: a path of supernodes, each update row the first row of its parent.
    const auto T = supernodal_analysis(tridiagonal(5), supernodal_test::identity(5), kNoRelax);
    CHECK(T.parent == std::vector<int>{1, 2, 3, -1});
    CHECK(T.relmap == std::vector<int>{-1, 0, -1, 0, -1, 0, -1, -1});
    CHECK(T.stack_need[0] == 1);
    // Dense 3 x 3 (both triangles stored, column-major indices 0..8): one 3 x 3 block; the
    // lower entries land at their own column-major positions.
    const auto D = supernodal_analysis(dense(3), supernodal_test::identity(3));
    CHECK(D.aptr == std::vector<int>{0, 6});
    CHECK(D.asrc == std::vector<int>{0, 1, 2, 4, 5, 8});
    CHECK(D.adst == std::vector<int>{0, 1, 2, 4, 5, 8});
  }

  TEST_CASE("supernodal steps: the post-order relabels the pivots, and a 2 x 2 factor by hand") {
    using namespace supernodal_steps_test;
    // Hub 0 ordered last by P: the pivots are 1, 2, 3, 4, then 0.
    SymmetricPermutation P(5);
    P.indices() << 4, 0, 1, 2, 3;
    const auto S = supernodal_analysis(arrow(5, 0), P, kNoRelax);
    CHECK(S.perm == std::vector<int>{1, 2, 3, 4, 0});
    CHECK(S.super == std::vector<int>{0, 1, 2, 3, 5});
    // [[4, 2], [2, 5]] = L D L^T with l = 0.5, D = diag(4, 4).
    Eigen::SparseMatrix<double> A(2, 2);
    A.insert(0, 0) = 4.0;
    A.insert(1, 0) = 2.0;
    A.insert(0, 1) = 2.0;
    A.insert(1, 1) = 5.0;
    A.makeCompressed();
    const auto F = supernodal_factor(supernodal_analysis(A, supernodal_test::identity(2)), A);
    CHECK(F.val == std::vector<double>{0.5});
    CHECK(F.inv_d == std::vector<double>{0.25, 0.25});
  }
}
