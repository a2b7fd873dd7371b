// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/fast_marching.hpp>
#include <descry/morse/geodesic_field.hpp>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("morse") {
  TEST_CASE("geodesic distance from a vertex set") {
    static_assert(MorseFunction<GeodesicDistanceFunction<DijkstraGeodesics>>);
    const auto m = test::grid(6, 6);
    GeodesicDistanceFunction<DijkstraGeodesics> g{{0}};
    const VertexField d = g.values(m);
    CHECK(d[0] == 0.0);
    CHECK(d[6] == doctest::Approx(1.0));  // along the bottom row
    g.sources = {};
    CHECK_THROWS_AS(g.values(m), InvalidArgument);
    // Another component is unreachable: Morse values must be finite, so this is an error.
    EigenMesh two = m;
    two.V.conservativeResize(m.V.rows() + 3, 3);
    two.V.bottomRows(3) << 5, 5, 0, 6, 5, 0, 5, 6, 0;
    two.F.conservativeResize(m.F.rows() + 1, 3);
    two.F.bottomRows(1) << m.V.rows(), m.V.rows() + 1, m.V.rows() + 2;
    g.sources = {0};
    CHECK_THROWS_WITH_AS(g.values(two), doctest::Contains("not reachable"), InvalidArgument);
  }
}
