// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/morse/vertex_order.hpp>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("morse") {
  TEST_CASE("symbolic perturbation: (value, index) order and cuts just above vertices") {
    const VertexField f = (VertexField(4) << 0.5, 0.5, 0.2, 0.5).finished();
    const VertexOrder o = make_vertex_order(f);
    CHECK(o.order == std::vector<Index>{2, 0, 1, 3});
    CHECK(o.rank == std::vector<Index>{1, 2, 0, 3});
    CHECK(vertex_below(f, 0, 1));
    CHECK_FALSE(vertex_below(f, 1, 0));
    const std::vector<Scalar> cuts{0.2, 0.5};
    CHECK(interval_of(0.2, cuts) == 0);  // a value equal to a cut lies below it
    CHECK(interval_of(0.3, cuts) == 1);
    CHECK(interval_of(0.5, cuts) == 1);
    CHECK(interval_of(0.7, cuts) == 2);
    CHECK_THROWS_AS(check_cuts(std::vector<Scalar>{0.1, 0.1}, "t"), InvalidArgument);
  }
}
