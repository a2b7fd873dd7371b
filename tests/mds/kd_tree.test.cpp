// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/mds/kd_tree.hpp>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "support/mds.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("mds") {
  TEST_CASE("k-d tree nearest neighbour is exact") {
    std::mt19937 rng(1);
    for (int n : {1, 2, 9, 100, 1000}) {
      const PointMatrix P = random_points(n, rng);
      const KdTree3 t(P);
      for (int q = 0; q < 50; ++q) {
        const Vector3 x = random_points(1, rng, 2.0).row(0).transpose();
        double best = INFINITY;
        for (int i = 0; i < n; ++i) best = std::min(best, (P.row(i).transpose() - x).squaredNorm());
        const auto h = t.nearest(x);
        CHECK(h.dist2 == best);
        CHECK((P.row(h.index).transpose() - x).squaredNorm() == best);
      }
    }
    // duplicates and collinear points
    PointMatrix D = PointMatrix::Zero(40, 3);
    for (int i = 0; i < 40; ++i) D(i, 0) = i / 4;
    const KdTree3 td(D);
    CHECK(td.nearest(Vector3(3.2, 0, 0)).dist2 == doctest::Approx(0.04));
    CHECK_THROWS_AS(KdTree3(PointMatrix::Constant(2, 3, NAN)), InvalidArgument);
  }
}
