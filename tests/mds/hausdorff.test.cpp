// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/mds/hausdorff.hpp>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "support/fpe.hpp"
#include "support/mds.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("mds") {
  TEST_CASE("Hausdorff and Chamfer distances equal brute force on random sets") {
    std::mt19937 rng(2);
    for (auto [n, m] : {std::pair{1, 1}, {1, 50}, {37, 5}, {300, 400}}) {
      CAPTURE(n);
      CAPTURE(m);
      const PointMatrix X = random_points(n, rng), Y = random_points(m, rng, 1.3);
      const double h = std::max(brute_directed(X, Y, false), brute_directed(Y, X, false));
      const double c = 0.5 * (brute_directed(X, Y, true) + brute_directed(Y, X, true));
      CHECK(hausdorff_distance(X, Y) == doctest::Approx(h).epsilon(1e-14));
      CHECK(hausdorff_distance(Y, X) == doctest::Approx(h).epsilon(1e-14));
      CHECK(chamfer_distance(X, Y) == doctest::Approx(c).epsilon(1e-12));
      CHECK(directed_hausdorff(X, KdTree3(Y)) == doctest::Approx(brute_directed(X, Y, false)).epsilon(1e-14));
    }
    const PointMatrix X = random_points(20, rng);
    CHECK(hausdorff_distance(X, X) == 0.0);
    CHECK(chamfer_distance(X, X) == 0.0);
    // one far outlier: Hausdorff sees it fully, Chamfer only by 1/n
    PointMatrix Y = X;
    Y(7, 0) += 100;
    CHECK(hausdorff_distance(X, Y) > 90);
    CHECK(chamfer_distance(X, Y) < 100.0 / 20);
    CHECK_THROWS_AS(hausdorff_distance(PointMatrix(0, 3), X), InvalidArgument);
    CHECK_THROWS_AS(chamfer_distance(X, PointMatrix::Constant(3, 3, INFINITY)), InvalidArgument);
  }

  TEST_CASE(
      "bounded surface Hausdorff and Chamfer: bit for bit below the bound, at least the bound otherwise") {
    std::mt19937 rng(11);
    const EigenMesh m = icosphere(3), e = icosphere(2, 1.3);
    const TriangleBvh sm(m.V, m.F), se(e.V, e.F);
    const HausdorffDistance h;
    for (int trial = 0; trial < 20; ++trial) {
      CAPTURE(trial);
      const PointMatrix X = random_points(1 + 40 * trial, rng, 1.5), Y = random_points(50, rng, 0.8);
      const double exact = h(X, sm, Y, se);
      REQUIRE(std::isfinite(exact));
      CHECK(h.bounded(X, sm, Y, se, infinity) == exact);
      CHECK(h.bounded(X, sm, Y, se, std::nextafter(exact, infinity)) == exact);
      CHECK(h.bounded(X, sm, Y, se, 2 * exact + 1) == exact);
      // At or below the true value: never below the bound (so never mistaken for a better one).
      for (double f : {1.0, 0.999, 0.5, 0.1, 0.0}) CHECK(h.bounded(X, sm, Y, se, f * exact) >= f * exact);
      CHECK(h.bounded(X, sm, Y, se, 0.0) >= 0.0);
      const ChamferDistance c;
      const double mean = c(X, sm, Y, se);
      CHECK(c.bounded(X, sm, Y, se, infinity) == mean);
      CHECK(c.bounded(X, sm, Y, se, std::nextafter(mean, infinity)) == mean);
      for (double f : {1.0, 0.7, 0.2, 0.0}) CHECK(c.bounded(X, sm, Y, se, f * mean) >= f * mean);
    }
    // Rows on the surface (distance 0) first: the same value whatever the floor.
    PointMatrix Z = m.V.topRows(30);
    Z.row(29) *= 1.7;
    CHECK(h.bounded(Z, sm, Z, sm, infinity) == h(Z, sm, Z, sm));
    CHECK_THROWS_AS(h.bounded(Z, sm, Z, sm, -1.0), InvalidArgument);
    {
      test::UntrappedFpe nan_compares;  // the refusal compares the NaN bound
      CHECK_THROWS_AS(h.bounded(Z, sm, Z, sm, NAN), InvalidArgument);
    }
    CHECK_THROWS_AS(h.bounded(PointMatrix(0, 3), sm, Z, sm, 1.0), InvalidArgument);
    CHECK_THROWS_AS(ChamferDistance{}.bounded(Z, sm, Z, sm, -1.0), InvalidArgument);
    CHECK_THROWS_AS(ChamferDistance{}.bounded(Z, sm, PointMatrix(0, 3), sm, 1.0), InvalidArgument);
  }

  TEST_CASE("squared give-up threshold: its square root reaches the bound, tiny and huge bounds too") {
    std::mt19937 rng(4);
    std::uniform_real_distribution<double> U(-300, 300);
    for (int k = 0; k < 2000; ++k) {
      const double b = std::exp(U(rng));
      const double g2 = detail::squared_give_up(b);
      CHECK(std::sqrt(g2) >= b);
      CHECK(g2 <= std::nextafter(b * b, infinity) + 5e-324);  // about b^2, not more
    }
    CHECK(detail::squared_give_up(0.0) == 0.0);
    CHECK(detail::squared_give_up(infinity) == infinity);
    CHECK(std::sqrt(detail::squared_give_up(1e-200)) >= 1e-200);  // b^2 underflows
  }
}
