// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/amrg/shape_index.hpp>
#include <numbers>
#include <sstream>
#include <vector>

#include "support/amrg.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("amrg") {
  TEST_CASE("curvature and shape index on a sphere, its inside-out copy and a cylinder") {
    const double r = 2.0;
    auto s = test::icosphere(4, r);
    const auto c = vertex_curvatures(s);
    CHECK(c.mean.mean() == doctest::Approx(1.0 / r).epsilon(0.01));
    CHECK(c.gaussian.mean() == doctest::Approx(1.0 / (r * r)).epsilon(0.01));
    CHECK(c.shape_index.minCoeff() > 0.9);
    s.F.col(1).swap(s.F.col(2));  // inward orientation: a concave cup
    CHECK(vertex_curvatures(s).shape_index.maxCoeff() < -0.9);
    const auto cyl = test::cylinder(48, 40, 1.0, 4.0);
    const auto cc = vertex_curvatures(cyl, {.diffusion_passes = 2});
    // Interior vertices, away from both rims: H = 1/2r, K = 0, s = 1/2 (a ridge).
    for (Index v = 48 * 10; v < 48 * 30; ++v) {
      CHECK(cc.mean[v] == doctest::Approx(0.5).epsilon(0.02));
      CHECK(std::abs(cc.gaussian[v]) < 1e-6);
      CHECK(cc.shape_index[v] == doctest::Approx(0.5).epsilon(0.02));
    }
    CHECK(shape_index(0, 0) == 0.0);
    CHECK(shape_index(0, -1) == doctest::Approx(0.0));  // minimal saddle
    CHECK(shape_index(1, 1) == doctest::Approx(1.0));   // umbilic cap
    CHECK_THROWS_AS(vertex_curvatures(s, {.diffusion_passes = -1}), InvalidArgument);
  }
}
