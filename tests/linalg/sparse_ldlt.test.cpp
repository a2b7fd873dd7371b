// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <algorithm>
#include <descry/linalg/cotan_laplacian.hpp>
#include <descry/linalg/mass_matrix.hpp>
#include <descry/linalg/sparse_ldlt.hpp>
#include <thread>
#include <vector>

#include "linalg/support.hpp"
#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("linalg") {
  TEST_CASE("nested dissection ordering is a permutation; SparseLdlt solves like a plain LDLT") {
    const auto m = test::torus(40, 16);
    const Eigen::SparseMatrix<double> A = test::shifted_laplacian(m, 0.01);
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
    CHECK(ldlt_fill(A, amd_ordering(A)).first ==
          doctest::Approx(static_cast<double>(amd.matrixL().nestedExpression().nonZeros())));
    const auto best = fill_reducing_ordering(A, m.V, FillOrdering::automatic, LdltBackend::eigen);
    CHECK(ldlt_fill(A, best).second <=
          std::min(ldlt_fill(A, P).second, ldlt_fill(A, amd_ordering(A)).second) * (1 + 1e-12) + 1.0);
    // Fill is compared on large meshes in bench/bench_spectral.cpp (on a mesh this small AMD wins).
    MESSAGE("fill: nested dissection " << nd.factor_nonzeros() << ", AMD "
                                       << amd.matrixL().nestedExpression().nonZeros());
    // A singular matrix is reported.
    Eigen::SparseMatrix<double> Z(3, 3);
    Z.insert(0, 0) = 1.0;
    Z.insert(1, 1) = -1.0;
    Z.insert(2, 2) = 0.0;
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> I(3);
    I.setIdentity();
    CHECK_THROWS_AS(SparseLdlt(Z, I), NumericalError);
  }

  TEST_CASE("SparseLdlt backends: automatic resolves to descry's supernodal factorisation") {
    CHECK(resolve_backend(LdltBackend::eigen) == LdltBackend::eigen);
    CHECK(resolve_backend(LdltBackend::cholmod) == LdltBackend::cholmod);
    CHECK(resolve_backend(LdltBackend::supernodal) == LdltBackend::supernodal);
    CHECK(resolve_backend(LdltBackend::automatic) == LdltBackend::supernodal);
    CHECK(orders_with_cholmod(LdltBackend::automatic) == cholmod_available);
    CHECK_FALSE(orders_with_cholmod(LdltBackend::eigen));
    const auto m = test::icosphere(2);
    const auto A = test::shifted_laplacian(m, 0.1);
    // Small or large, automatic factors with the supernodal backend.
    const SparseLdlt s(A, amd_ordering(A));
    CHECK(s.backend() == LdltBackend::supernodal);
    CHECK(s.symbolic() != nullptr);
    CHECK_FALSE(SparseLdlt(A, amd_ordering(A), "t", LdltBackend::eigen).parallel_solve_available());
    if (!cholmod_available)
      CHECK_THROWS_AS(SparseLdlt(A, amd_ordering(A), "t", LdltBackend::cholmod), InvalidArgument);
  }

  TEST_CASE("SparseLdlt: CHOLMOD and Eigen give the same solution and the same fill for one ordering") {
    if (!cholmod_available) return;
    const auto m = test::torus(48, 20);  // 960 vertices, several supernodes of width > 1
    const auto A = test::shifted_laplacian(m, 1e-3);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 2.0).array().sin();
    for (FillOrdering how : {FillOrdering::amd, FillOrdering::nested_dissection}) {
      const auto P = fill_reducing_ordering(A, m.V, how);
      const SparseLdlt e(A, P, "t", LdltBackend::eigen), c(A, P, "t", LdltBackend::cholmod);
      CHECK(c.backend() == LdltBackend::cholmod);
      const Eigen::VectorXd xe = e.solve(b), xc = c.solve(b);
      CHECK((A * xc - b).norm() < 1e-10 * b.norm() * (1.0 + xc.norm()));
      CHECK((xc - xe).norm() < 1e-9 * xe.norm());
      // Post-ordering by CHOLMOD keeps the fill of the given ordering (Liu's count, exact).
      CHECK(static_cast<double>(c.factor_nonzeros()) == doctest::Approx(ldlt_fill(A, P).first));
      CHECK(c.factor_nonzeros() == e.factor_nonzeros());
    }
    // Not positive definite: both report it as NumericalError.
    Eigen::SparseMatrix<double> Z = A;
    Z.coeffRef(5, 5) = -1.0;
    const auto P = amd_ordering(Z);
    CHECK_THROWS_AS(SparseLdlt(Z, P, "t", LdltBackend::cholmod), NumericalError);
    CHECK_THROWS_AS(SparseLdlt(Z, P, "t", LdltBackend::eigen), NumericalError);
    // Size mismatch.
    SymmetricPermutation small(3);
    small.setIdentity();
    CHECK_THROWS_AS(SparseLdlt(A, small, "t", LdltBackend::cholmod), InvalidArgument);
  }

  TEST_CASE("fill_reducing_ordering for CHOLMOD: a permutation, never more fill than nested dissection") {
    if (!cholmod_available) return;
    for (const EigenMesh& m : {test::icosphere(3), test::torus(48, 20)}) {
      const auto A = test::shifted_laplacian(m, 1e-3);
      const auto nd = nested_dissection_ordering(A, m.V);
      for (FillOrdering how : {FillOrdering::automatic, FillOrdering::amd}) {
        const auto P = fill_reducing_ordering(A, m.V, how, LdltBackend::cholmod);
        std::vector<int> seen(static_cast<std::size_t>(A.rows()), 0);
        for (Eigen::Index i = 0; i < P.size(); ++i) ++seen[static_cast<std::size_t>(P.indices()[i])];
        CHECK(std::all_of(seen.begin(), seen.end(), [](int c) { return c == 1; }));
        // CHOLMOD's AMD is a different implementation than Eigen's: comparable fill.
        CHECK(ldlt_fill(A, P).first <= 1.25 * ldlt_fill(A, amd_ordering(A)).first);
        if (how == FillOrdering::automatic) CHECK(ldlt_fill(A, P).first <= ldlt_fill(A, nd).first);
      }
    }
  }

  TEST_CASE("SparseLdlt (CHOLMOD): solve() from several threads at once equals the serial solve") {
    if (!cholmod_available) return;
    const auto m = test::icosphere(3);
    const auto A = test::shifted_laplacian(m, 1e-2);
    const SparseLdlt c(A, amd_ordering(A), "t", LdltBackend::cholmod);
    constexpr int kThreads = 4, kRounds = 25;
    std::vector<Eigen::VectorXd> rhs, serial;
    for (int t = 0; t < kThreads; ++t) {
      rhs.push_back(Eigen::VectorXd::LinSpaced(A.rows(), -1.0 - t, 1.0 + 2 * t).array().cos());
      serial.push_back(c.solve(rhs.back()));
    }
    std::vector<double> worst(kThreads, 0.0);
    std::vector<std::thread> th;
    for (int t = 0; t < kThreads; ++t)
      th.emplace_back([&, t] {
        for (int r = 0; r < kRounds; ++r)
          worst[t] = std::max(worst[t], (c.solve(rhs[t]) - serial[t]).cwiseAbs().maxCoeff());
      });
    for (auto& t : th) t.join();
    for (int t = 0; t < kThreads; ++t) CHECK(worst[t] == 0.0);
    CHECK((A * serial[0] - rhs[0]).norm() < 1e-10 * rhs[0].norm() * (1.0 + serial[0].norm()));
  }

  TEST_CASE("SparseLdlt (CHOLMOD): the two-thread solve equals the one-thread solve, for any timing") {
    if (!cholmod_available) return;
    const auto m = test::icosphere(6);  // 40962 vertices: a factor large enough to split
    const auto A = test::shifted_laplacian(m, 1e-3);
    const SparseLdlt c(A, fill_reducing_ordering(A, m.V), "t", LdltBackend::cholmod);
    REQUIRE(c.parallel_solve_available());
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), 0.0, 30.0).array().sin();
    const Eigen::VectorXd x1 = c.solve(b, 1), x2 = c.solve(b, 2);
    // Dense blocks (~200 flops per entry) or not, automatic is the supernodal backend, whose
    // two-thread solve is CHOLMOD's (same column form, same split rule).
    const SparseLdlt s(A, fill_reducing_ordering(A, m.V));
    CHECK(s.backend() == LdltBackend::supernodal);
    CHECK(s.parallel_solve_available());
    CHECK((s.solve(b, 2) - s.solve(b, 1)).norm() < 1e-12 * x1.norm());
    CHECK((x2 - x1).norm() < 1e-12 * x1.norm());
    CHECK((A * x2 - b).norm() < 1e-10 * b.norm() * (1.0 + x2.norm()));
    // Deterministic: repeated and concurrent two-thread solves are bitwise identical.
    std::vector<Eigen::VectorXd> out(3);
    std::vector<std::thread> th;
    for (int t = 0; t < 3; ++t) th.emplace_back([&, t] { out[t] = c.solve(b, 2); });
    for (auto& t : th) t.join();
    for (const auto& o : out) CHECK((o - x2).cwiseAbs().maxCoeff() == 0.0);
    CHECK_THROWS_AS(c.solve(Eigen::VectorXd::Zero(3)), InvalidArgument);
  }
}

TEST_SUITE("linalg") {
  TEST_CASE(
      "analyse_ordering: the predicted factor size is exact; an analysed ordering factors like a plain one") {
    const auto m = test::torus(48, 20);
    const Eigen::SparseMatrix<double> A = test::shifted_laplacian(m, 0.01);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 2.0);
    for (const auto backend : {LdltBackend::eigen, LdltBackend::automatic}) {
      for (const auto how : {FillOrdering::automatic, FillOrdering::amd, FillOrdering::nested_dissection}) {
        const LdltOrdering o = analyse_ordering(A, m.V, how, backend);
        const auto fill = ldlt_fill(A, o.P);
        if (o.nonzeros >= 0.0) {
          // CHOLMOD counts the diagonal, ldlt_fill does not.
          const double diag = orders_with_cholmod(backend) ? static_cast<double>(A.rows()) : 0.0;
          CHECK(o.nonzeros == doctest::Approx(fill.first + diag));
          CHECK(o.flops > 0.0);
        }
        // Without a reason to try nested dissection, automatic is AMD.
        if (how == FillOrdering::automatic && o.flops_per_entry() >= 0.0 &&
            o.flops_per_entry() < kNestedDissectionMinFlopsPerEntry)
          CHECK(fill.first ==
                doctest::Approx(ldlt_fill(A, analyse_ordering(A, m.V, FillOrdering::amd, backend).P).first));
        const SparseLdlt s(A, o, "t", backend);
        CHECK(s.backend() == resolve_backend(backend));
        const Eigen::VectorXd x = s.solve(b);
        CHECK((A * x - b).norm() < 1e-10 * b.norm() * (1.0 + x.norm()));
        CHECK((x - SparseLdlt(A, o.P, "t", LdltBackend::eigen).solve(b)).norm() < 1e-9 * x.norm());
      }
    }
  }
}
