// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Dense>
#include <cmath>
#include <descry/linalg/cotan_laplacian.hpp>
#include <descry/linalg/mass_matrix.hpp>
#include <random>

#include "support/meshes.hpp"

using namespace descry;

namespace {

bool all_finite(const Eigen::SparseMatrix<double>& C) {
  for (int k = 0; k < C.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(C, k); it; ++it)
      if (!std::isfinite(it.value())) return false;
  return true;
}

double max_row_sum(const Eigen::SparseMatrix<double>& C) {
  const Eigen::VectorXd r = C * Eigen::VectorXd::Ones(C.cols());
  return r.cwiseAbs().maxCoeff();
}

double asymmetry(const Eigen::SparseMatrix<double>& C) {
  const Eigen::SparseMatrix<double> D = C - Eigen::SparseMatrix<double>(C.transpose());
  return D.norm();
}

double min_eigenvalue(const Eigen::SparseMatrix<double>& C) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(C), Eigen::EigenvaluesOnly);
  return es.eigenvalues()[0];
}

// A flat mesh with obtuse triangles: a grid whose interior vertices are jittered (seeded) by
// at most 0.2 cell per axis, too little to fold a triangle.
EigenMesh jittered_grid(int n, double amount, unsigned seed) {
  EigenMesh m = test::grid(n, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount / n, amount / n);
  for (int j = 1; j < n; ++j)
    for (int i = 1; i < n; ++i) {
      m.V(j * (n + 1) + i, 0) += u(rng);
      m.V(j * (n + 1) + i, 1) += u(rng);
    }
  return m;
}

}  // namespace

TEST_SUITE("linalg") {
  TEST_CASE("cotan Laplacian of a flat grid: known weights, symmetric, rows sum to 0") {
    const auto m = test::grid(4, 4);
    const auto C = cotan_laplacian(m);
    CHECK(C.rows() == num_vertices(m));
    CHECK(asymmetry(C) < 1e-14);
    CHECK(max_row_sum(C) < 1e-13);
    // Right isosceles triangles: cot 45 = 1, cot 90 = 0. The axis edge between two interior
    // vertices sees two 45 degree angles: c = (1 + 1) / 2 = 1; the diagonal sees two right angles.
    const Index a = 1 * 5 + 1, b = 1 * 5 + 2, d = 2 * 5 + 2;
    CHECK(C.coeff(a, b) == doctest::Approx(-1.0));
    CHECK(std::abs(C.coeff(a, d)) < 1e-14);
    CHECK(C.coeff(a, a) == doctest::Approx(4.0));
  }

  TEST_CASE("cotan Laplacian reproduces the Dirichlet energy of linear functions (planar mesh)") {
    // For f linear on a planar mesh, f^T C f = |grad f|^2 * area exactly, and (C f)_i = 0 at
    // interior vertices (linear precision), also with obtuse triangles.
    const auto m = jittered_grid(8, 0.2, 7);
    const auto C = cotan_laplacian(m);
    Eigen::VectorXd f = 2.0 * m.V.col(0) - 3.0 * m.V.col(1);
    CHECK(f.dot(C * f) == doctest::Approx(13.0 * 1.0).epsilon(1e-12));
    const Eigen::VectorXd Cf = C * f;
    for (int j = 1; j < 8; ++j)
      for (int i = 1; i < 8; ++i) CHECK(std::abs(Cf[j * 9 + i]) < 1e-12);
  }

  TEST_CASE("cotan Laplacian is PSD with a one-dimensional kernel on a closed mesh") {
    const auto m = test::icosphere(1);
    const auto C = cotan_laplacian(m);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Eigen::MatrixXd(C), Eigen::EigenvaluesOnly);
    CHECK(std::abs(es.eigenvalues()[0]) < 1e-12);
    CHECK(es.eigenvalues()[1] > 1e-3);
    CHECK(asymmetry(C) < 1e-14);
    CHECK(max_row_sum(C) < 1e-13);
  }

  TEST_CASE("degenerate and needle triangles give finite entries and a PSD matrix") {
    // A fan around vertex 0 with: a zero-area face (collinear), a needle, and a face whose
    // three vertices coincide with each other.
    EigenMesh m;
    m.V.resize(9, 3);
    m.V << 0, 0, 0,   //
        1, 0, 0,      //
        0, 1, 0,      //
        2, 0, 0,      // collinear with 0 and 1
        1e-13, 1, 0,  // needle with 0 and 2
        5, 5, 5,      //
        5, 5, 5,      // coincident with 5
        5, 5, 5,      // coincident with 5
        -1, -1, 0;
    m.F.resize(6, 3);
    m.F << 0, 1, 2,  //
        0, 3, 1,     // zero area
        0, 2, 4,     // needle
        5, 6, 7,     // a point
        0, 8, 1,     //
        2, 8, 0;
    auto r = cotan_laplacian_detailed(m);
    CHECK(all_finite(r.C));
    CHECK(r.clamped_faces == 2);
    CHECK(r.skipped_faces == 1);
    CHECK(asymmetry(r.C) < 1e-6 * r.C.norm());
    CHECK(min_eigenvalue(r.C) > -1e-9 * r.C.norm());
    // Same with the intrinsic Delaunay variant: flips must terminate and stay finite.
    auto rd = cotan_laplacian_detailed(m, {.intrinsic_delaunay = true});
    CHECK(all_finite(rd.C));
    CHECK(min_eigenvalue(rd.C) > -1e-9 * rd.C.norm());
    // And the mass matrix: the point face gets 0, so its vertices have zero area -> error.
    CHECK_THROWS_AS(vertex_areas(m), InvalidMeshError);
    const auto a = vertex_areas(m, {.min_vertex_area = 1e-9});
    CHECK(a.minCoeff() > 0.0);
    CHECK(a.allFinite());
  }

  TEST_CASE("intrinsic Delaunay: non-negative weights, same linear precision, fewer negative edges") {
    const auto m = jittered_grid(10, 0.2, 3);
    const auto plain = cotan_laplacian_detailed(m);
    const auto r = cotan_laplacian_detailed(m, {.intrinsic_delaunay = true});
    CHECK(r.delaunay_converged);
    CHECK(r.flips > 0);
    int negative_plain = 0, negative_delaunay = 0;
    for (int k = 0; k < r.C.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(r.C, k); it; ++it)
        if (it.row() != it.col() && it.value() > 1e-12) ++negative_delaunay;
    for (int k = 0; k < plain.C.outerSize(); ++k)
      for (Eigen::SparseMatrix<double>::InnerIterator it(plain.C, k); it; ++it)
        if (it.row() != it.col() && it.value() > 1e-12) ++negative_plain;
    CHECK(negative_plain > 0);      // the jittered grid has non-Delaunay edges ...
    CHECK(negative_delaunay == 0);  // ... which the flips remove (c_ij >= 0 everywhere)
    CHECK(asymmetry(r.C) < 1e-13);
    CHECK(max_row_sum(r.C) < 1e-12);
    // A planar mesh stays planar intrinsically: linear functions keep their exact energy.
    Eigen::VectorXd f = m.V.col(0) + 0.5 * m.V.col(1);
    CHECK(f.dot(r.C * f) == doctest::Approx(1.25).epsilon(1e-10));
    // On an already Delaunay mesh nothing flips and the matrix is the plain one.
    const auto s = test::icosphere(2);
    const auto rs = cotan_laplacian_detailed(s, {.intrinsic_delaunay = true});
    CHECK(rs.flips == 0);
    CHECK((rs.C - cotan_laplacian(s)).norm() < 1e-10 * rs.C.norm());
  }

  TEST_CASE(
      "cotan Laplacian: direct assembly equals summed triplets (boundary, unreferenced vertex, intrinsic)") {
    auto m = test::grid(7, 5);
    m.V.conservativeResize(m.V.rows() + 1, 3);
    m.V.row(m.V.rows() - 1) << 9.0, 9.0, 1.0;  // in no face: an empty column
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-0.2, 0.2);
    for (Index i = 0; i + 1 < m.V.rows(); ++i) m.V(i, 2) = jitter(rng);
    for (const bool idt : {false, true}) {
      const auto C = cotan_laplacian(m, {.intrinsic_delaunay = idt});
      CHECK(C.isCompressed());
      CHECK(C.col(m.V.rows() - 1).nonZeros() == 0);
      // Reference without intrinsic flips: one triplet per corner pair, summed by Eigen.
      if (!idt) {
        std::vector<Eigen::Triplet<double>> t;
        for (Index f = 0; f < m.F.rows(); ++f) {
          const Vector3 p0 = m.V.row(m.F(f, 0)), p1 = m.V.row(m.F(f, 1)), p2 = m.V.row(m.F(f, 2));
          const auto cot = face_cotangents(p0, p1, p2, 1e-10);
          for (int k = 0; k < 3; ++k) {
            const Index i = m.F(f, (k + 1) % 3), j = m.F(f, (k + 2) % 3);
            const double w = 0.5 * cot[k];
            t.emplace_back(i, j, -w);
            t.emplace_back(j, i, -w);
            t.emplace_back(i, i, w);
            t.emplace_back(j, j, w);
          }
        }
        Eigen::SparseMatrix<double> R(m.V.rows(), m.V.rows());
        R.setFromTriplets(t.begin(), t.end());
        REQUIRE(R.nonZeros() == C.nonZeros());
        for (Eigen::Index c = 0; c < R.cols(); ++c) {
          Eigen::SparseMatrix<double>::InnerIterator a(C, c), b(R, c);
          for (; a && b; ++a, ++b) {
            CHECK(a.row() == b.row());
            CHECK(a.value() == doctest::Approx(b.value()).epsilon(1e-13).scale(1.0));
          }
          CHECK(!a);
          CHECK(!b);
        }
      }
      // Symmetric, rows sum to zero, rows sorted inside each column.
      CHECK((Eigen::MatrixXd(C) - Eigen::MatrixXd(C).transpose()).cwiseAbs().maxCoeff() == 0.0);
      CHECK((Eigen::MatrixXd(C) * Eigen::VectorXd::Ones(C.rows())).cwiseAbs().maxCoeff() < 1e-12);
      for (Eigen::Index c = 0; c < C.cols(); ++c)
        for (int k = C.outerIndexPtr()[c] + 1; k < C.outerIndexPtr()[c + 1]; ++k)
          CHECK(C.innerIndexPtr()[k - 1] < C.innerIndexPtr()[k]);
    }
  }

  TEST_CASE("cotan Laplacian: invalid input throws") {
    EigenMesh empty;
    CHECK_THROWS_AS(cotan_laplacian(empty), InvalidMeshError);
    auto m = test::tetrahedron();
    m.V(1, 2) = std::nan("");
    CHECK_THROWS_AS(cotan_laplacian(m), InvalidMeshError);
    CHECK_THROWS_AS(cotan_laplacian(test::tetrahedron(), {.area_floor = -1.0}), InvalidArgument);
    CHECK_THROWS_AS(cotan_laplacian(test::tetrahedron(), {.max_flips_per_edge = 0}), InvalidArgument);
  }
}
