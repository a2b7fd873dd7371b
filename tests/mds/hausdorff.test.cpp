// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/mds/hausdorff.hpp>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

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
}
