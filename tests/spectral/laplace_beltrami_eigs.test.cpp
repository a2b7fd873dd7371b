// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <descry/spectral/laplace_beltrami_eigs.hpp>
#include <numbers>
#include <numeric>
#include <random>
#include <vector>

#include "support/meshes.hpp"

using namespace descry;

namespace {

void check_orthonormal_and_residual(const EigenMesh& m, const LaplaceBeltramiResult& r, MassType mass) {
  const auto C = cotan_laplacian(m);
  const VertexField a = vertex_areas(m, {.type = mass});
  const Eigen::MatrixXd& P = r.eigenvectors;
  const Eigen::MatrixXd G = P.transpose() * a.asDiagonal() * P;
  CHECK((G - Eigen::MatrixXd::Identity(G.rows(), G.cols())).cwiseAbs().maxCoeff() < 1e-8);
  for (Eigen::Index j = 0; j < P.cols(); ++j) {
    const Eigen::VectorXd res = C * P.col(j) - r.eigenvalues[j] * a.cwiseProduct(P.col(j));
    // Residual in the R^{-1} norm, relative to the eigenvalue scale (1 + lambda).
    const double rn = std::sqrt(res.cwiseProduct(a.cwiseInverse()).dot(res));
    CHECK(rn < 1e-6 * (1.0 + r.eigenvalues[j]));
  }
  for (Eigen::Index j = 1; j < r.eigenvalues.size(); ++j) CHECK(r.eigenvalues[j] >= r.eigenvalues[j - 1]);
}

// Maximum relative error of the first 9 sphere eigenvalues against l (l + 1).
double sphere_error(int level) {
  const auto m = test::icosphere(level);
  const auto r = laplace_beltrami_eigs(m, {.k = 9});
  const double exact[9] = {0, 2, 2, 2, 6, 6, 6, 6, 6};
  double err = std::abs(r.eigenvalues[0]);
  for (int j = 1; j < 9; ++j) err = std::max(err, std::abs(r.eigenvalues[j] - exact[j]) / exact[j]);
  return err;
}

}  // namespace

TEST_SUITE("spectral") {
  TEST_CASE("unit sphere: eigenvalues l(l+1) with multiplicity 2l+1, R-orthonormal, small residual") {
    const auto m = test::icosphere(3);  // 642 vertices: the Lanczos path
    const auto r = laplace_beltrami_eigs(m, {.k = 9});
    REQUIRE(r.eigenvalues.size() == 9);
    CHECK(r.converged == 9);
    CHECK(r.info == Spectra::CompInfo::Successful);
    CHECK(r.eigenvalues[0] == 0.0);
    CHECK(r.zero_multiplicity == 1);
    CHECK(r.num_components == 1);
    for (int j = 1; j <= 3; ++j) CHECK(r.eigenvalues[j] == doctest::Approx(2.0).epsilon(0.01));
    for (int j = 4; j <= 8; ++j) CHECK(r.eigenvalues[j] == doctest::Approx(6.0).epsilon(0.02));
    check_orthonormal_and_residual(m, r, MassType::voronoi);
    // The l = 1 eigenfunctions are the coordinate functions: their span contains x, y, z.
    const VertexField a = vertex_areas(m);
    const Eigen::MatrixXd P = r.eigenvectors.middleCols(1, 3);
    for (int c = 0; c < 3; ++c) {
      const Eigen::VectorXd x = m.V.col(c);
      const Eigen::VectorXd proj = P * (P.transpose() * a.cwiseProduct(x));
      CHECK((x - proj).norm() < 0.02 * x.norm());
    }
    // The constant eigenfunction is 1 / sqrt(area) and positive.
    CHECK(r.eigenvectors.col(0).minCoeff() == doctest::Approx(1.0 / std::sqrt(a.sum())));
  }

  TEST_CASE("both sparse Cholesky backends: the sphere spectrum, R-orthonormal, the same eigenvalues") {
    const auto m = test::icosphere(3);
    std::vector<LdltBackend> backends{LdltBackend::eigen};
    if (cholmod_available) backends.push_back(LdltBackend::cholmod);
    std::vector<Eigen::VectorXd> values;
    for (LdltBackend b : backends) {
      const auto r = laplace_beltrami_eigs(m, {.k = 9, .backend = b});
      REQUIRE(r.eigenvalues.size() == 9);
      CHECK(r.eigenvalues[0] == 0.0);
      for (int j = 1; j <= 3; ++j) CHECK(r.eigenvalues[j] == doctest::Approx(2.0).epsilon(0.01));
      for (int j = 4; j <= 8; ++j) CHECK(r.eigenvalues[j] == doctest::Approx(6.0).epsilon(0.02));
      check_orthonormal_and_residual(m, r, MassType::voronoi);
      values.push_back(r.eigenvalues);
    }
    for (std::size_t b = 1; b < values.size(); ++b)
      for (int j = 0; j < 9; ++j) CHECK(values[b][j] == doctest::Approx(values[0][j]).epsilon(1e-9));
    // A simple eigenvalue (ellipsoid): the same sign-fixed Fiedler vector from both backends.
    auto e = test::icosphere(3);
    e.V.col(1) *= 0.8;
    e.V.col(2) *= 0.6;
    const VertexField f0 = fiedler_vector(e, {.backend = LdltBackend::eigen});
    const VertexField f1 = fiedler_vector(e, {.backend = backends.back()});
    CHECK((f0 - f1).cwiseAbs().maxCoeff() < 1e-6 * f0.cwiseAbs().maxCoeff());
  }

  TEST_CASE("unit sphere: eigenvalue error converges at second order under refinement") {
    const double e2 = sphere_error(2), e3 = sphere_error(3), e4 = sphere_error(4);
    MESSAGE("sphere eigenvalue errors, icosphere 2/3/4: " << e2 << " " << e3 << " " << e4);
    CHECK(e3 < e2);
    CHECK(e4 < e3);
    // h halves per level; O(h^2) means a ratio near 4. Accept an observed order above 1.6.
    CHECK(std::log2(e2 / e3) > 1.6);
    CHECK(std::log2(e3 / e4) > 1.6);
  }

  TEST_CASE("flat rectangle with Neumann boundary: pi^2 (m^2/a^2 + n^2/b^2)") {
    const double a = 2.0, b = 1.3;
    std::vector<double> exact;
    for (int p = 0; p < 6; ++p)
      for (int q = 0; q < 6; ++q)
        exact.push_back(std::numbers::pi * std::numbers::pi * (p * p / (a * a) + q * q / (b * b)));
    std::sort(exact.begin(), exact.end());
    double prev_err = 1e9;
    for (int n : {10, 20}) {
      const auto m = test::grid(2 * n, static_cast<int>(std::lround(1.3 * n)), a, b);
      for (MassType mass : {MassType::voronoi, MassType::barycentric}) {
        const auto r = laplace_beltrami_eigs(m, {.k = 8, .mass = mass, .dense_max = 100});
        REQUIRE(r.eigenvalues.size() == 8);
        check_orthonormal_and_residual(m, r, mass);
        double err = 0.0;
        for (int j = 1; j < 8; ++j) err = std::max(err, std::abs(r.eigenvalues[j] - exact[j]) / exact[j]);
        CHECK(err < (n == 10 ? 0.05 : 0.015));
        if (mass == MassType::voronoi) {
          CHECK(err < prev_err);
          prev_err = err;
        }
      }
    }
  }

  TEST_CASE("spectrum is invariant under rigid motion and vertex re-ordering") {
    auto m = test::icosphere(3);
    m.V.col(0) *= 1.0;
    m.V.col(1) *= 0.8;
    m.V.col(2) *= 0.6;  // an ellipsoid: simple eigenvalues, so phi_2 is unique up to sign
    const auto r = laplace_beltrami_eigs(m, {.k = 6});
    // Rotate, translate and permute the vertices.
    const Eigen::Matrix3d Rot =
        Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    const Index n = num_vertices(m);
    std::vector<Index> perm(static_cast<std::size_t>(n));
    std::iota(perm.begin(), perm.end(), Index{0});
    std::mt19937 rng(11);
    std::shuffle(perm.begin(), perm.end(), rng);  // new vertex i is old vertex perm[i]
    std::vector<Index> inv(perm.size());
    for (Index i = 0; i < n; ++i) inv[perm[i]] = i;
    EigenMesh q;
    q.V.resize(n, 3);
    for (Index i = 0; i < n; ++i)
      q.V.row(i) = (Rot * m.V.row(perm[i]).transpose() + Eigen::Vector3d(3, -2, 5)).transpose();
    q.F = m.F;
    for (Index f = 0; f < q.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) q.F(f, k) = inv[m.F(f, k)];
    const auto s = laplace_beltrami_eigs(q, {.k = 6});
    for (int j = 0; j < 6; ++j) CHECK(s.eigenvalues[j] == doctest::Approx(r.eigenvalues[j]).epsilon(1e-8));
    // The sign convention does not depend on the vertex order: phi_2 maps to phi_2.
    for (Index i = 0; i < n; ++i)
      CHECK(s.eigenvectors(i, 1) == doctest::Approx(r.eigenvectors(perm[i], 1)).epsilon(1e-5));
    const auto f1 = fiedler_vector(m), f2 = fiedler_vector(q);
    CHECK(std::abs(f1.maxCoeff() - f2.maxCoeff()) < 1e-6);
  }

  TEST_CASE("disconnected mesh: zero eigenvalue of multiplicity 2, and fiedler_vector refuses") {
    const auto s1 = test::icosphere(2);
    auto s2 = test::icosphere(2, 2.0);
    s2.V.col(0).array() += 10.0;
    const auto m = test::disjoint_union(s1, s2);  // 162 + 162 vertices
    for (int dense_max : {0, 2000}) {
      const auto r = laplace_beltrami_eigs(m, {.k = 13, .dense_max = dense_max});
      CHECK(r.num_components == 2);
      CHECK(r.zero_multiplicity == 2);
      REQUIRE(r.eigenvalues.size() == 13);
      CHECK(r.eigenvalues[0] == 0.0);
      CHECK(r.eigenvalues[1] == 0.0);
      // Radius 2: l(l+1)/4 = 0.5 (x3), 1.5 (x5); then radius 1: 2 (x3).
      for (int j = 2; j <= 4; ++j) CHECK(r.eigenvalues[j] == doctest::Approx(0.5).epsilon(0.01));
      for (int j = 5; j <= 9; ++j) CHECK(r.eigenvalues[j] == doctest::Approx(1.5).epsilon(0.03));
      for (int j = 10; j <= 12; ++j) CHECK(r.eigenvalues[j] == doctest::Approx(2.0).epsilon(0.02));
      check_orthonormal_and_residual(m, r, MassType::voronoi);
      // The zero eigenvectors are component indicators.
      CHECK(r.eigenvectors.col(0).tail(162).cwiseAbs().maxCoeff() == 0.0);
      CHECK(r.eigenvectors.col(1).head(162).cwiseAbs().maxCoeff() == 0.0);
    }
    CHECK_THROWS_AS(fiedler_vector(m), InvalidMeshError);
    CHECK_NOTHROW(fiedler_vector(s1));
  }

  TEST_CASE("dense and Lanczos paths agree; the stateful solver factors once for any k") {
    auto m = test::icosphere(2);
    m.V.col(1) *= 0.8;
    m.V.col(2) *= 0.6;  // simple eigenvalues
    const auto rd = laplace_beltrami_eigs(m, {.k = 6, .dense_max = 100000});
    LaplaceBeltramiSolver solver(m, {.dense_max = 0});
    const auto r6 = solver.solve(6), r3 = solver.solve(3);
    CHECK(r6.operations > 0);
    for (int j = 0; j < 6; ++j) CHECK(r6.eigenvalues[j] == doctest::Approx(rd.eigenvalues[j]).epsilon(1e-8));
    for (int j = 0; j < 3; ++j) CHECK(r3.eigenvalues[j] == doctest::Approx(r6.eigenvalues[j]).epsilon(1e-8));
    // A simple eigenvalue: both paths must return the same (sign-fixed) function.
    CHECK((r6.eigenvectors.col(1) - rd.eigenvectors.col(1)).cwiseAbs().maxCoeff() < 1e-5);
    CHECK(solver.num_components() == 1);
    CHECK(solver.shift() < 0.0);
  }

  TEST_CASE("non-convergence: ConvergenceError when strict, a partial result otherwise") {
    const auto m = test::icosphere(3);
    LaplaceBeltramiOptions o{.k = 12, .tolerance = 1e-14, .max_iterations = 1, .ncv = 13, .dense_max = 0};
    CHECK_THROWS_AS(laplace_beltrami_eigs(m, o), ConvergenceError);
    o.strict = false;
    const auto r = laplace_beltrami_eigs(m, o);
    CHECK(r.converged < 12);
    CHECK(r.converged == r.eigenvalues.size());
    CHECK(r.info == Spectra::CompInfo::NotConverging);
  }

  TEST_CASE("invalid arguments") {
    const auto m = test::tetrahedron();
    CHECK_THROWS_AS(laplace_beltrami_eigs(m, {.k = 0}), InvalidArgument);
    CHECK_THROWS_AS(laplace_beltrami_eigs(m, {.k = 5}), InvalidArgument);
    CHECK_THROWS_AS(laplace_beltrami_eigs(m, {.shift = 0.0}), InvalidArgument);
    const auto r = laplace_beltrami_eigs(m, {.k = 4});
    // Regular tetrahedron: one zero and a triply degenerate non-zero eigenvalue.
    CHECK(r.eigenvalues[0] == 0.0);
    CHECK(r.eigenvalues[1] == doctest::Approx(r.eigenvalues[3]));
    auto bad = m;
    bad.V.conservativeResize(5, 3);
    bad.V.row(4) << 0, 0, 0;  // an unreferenced vertex has no area
    CHECK_THROWS_AS(laplace_beltrami_eigs(bad, {.k = 2}), InvalidMeshError);
    const auto rb = laplace_beltrami_eigs(bad, {.k = 3, .min_vertex_area = 1e-6});
    CHECK(rb.num_components == 2);
    CHECK(rb.zero_multiplicity == 2);
  }
}
