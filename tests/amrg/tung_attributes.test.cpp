// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/amrg/tung_attributes.hpp>
#include <numbers>
#include <sstream>
#include <vector>

#include "support/amrg.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("amrg") {
  TEST_CASE("raw attribute oracles on a sphere") {
    const double r = 1.5;
    const auto m = test::icosphere(3, r);
    const auto a = height_amrg_via_context(m, 2, tung_attributes());
    const auto& r0 = a.resolutions[0];
    REQUIRE(r0.nodes.size() == 1);
    double area = 0;
    for (Index f = 0; f < num_faces(m); ++f) {
      const Vector3 p = m.V.row(m.F(f, 0)), q = m.V.row(m.F(f, 1)), s = m.V.row(m.F(f, 2));
      area += 0.5 * (q - p).cross(s - p).norm();
    }
    CHECK(r0.attribute_totals[0] == doctest::Approx(area));               // area
    CHECK(r0.attribute_totals[1] == doctest::Approx(1.0).epsilon(1e-9));  // mu extent of [0,1]
    CHECK(r0.attribute_totals[2] == doctest::Approx(4.0 / 3 * std::numbers::pi * r * r * r).epsilon(0.02));
    // Cords from the centre of a sphere all have length r = radius: everything in the last bin.
    const auto& cord = r0.nodes[0].attributes[3];
    CHECK(cord.size() == 16);
    CHECK(cord.back() == doctest::Approx(1.0));
    // Convex everywhere: the curvature histogram is in the top bins.
    const auto& curv = r0.nodes[0].attributes[6];
    CHECK(curv[15] + curv[14] == doctest::Approx(1.0));
  }
}
