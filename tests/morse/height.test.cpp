// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/morse/height.hpp>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("morse") {
  TEST_CASE("height along an axis") {
    const auto m = test::box(1, 2, 3);
    const VertexField z = HeightFunction{}.values(m);
    for (Index v = 0; v < 8; ++v) CHECK(z[v] == doctest::Approx(m.V(v, 2)));
    const VertexField d = HeightFunction{Vector3(2, 0, 0)}.values(m);
    for (Index v = 0; v < 8; ++v) CHECK(d[v] == doctest::Approx(m.V(v, 0)));
    CHECK_THROWS_AS(HeightFunction{Vector3::Zero()}.values(m), InvalidArgument);
    static_assert(MorseFunction<HeightFunction>);
  }
}
