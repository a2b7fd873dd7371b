// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/linalg/mass_matrix.hpp>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("linalg") {
  TEST_CASE("mass matrix: areas sum to the surface area, exact values on a grid and a triangle") {
    const auto g = test::grid(5, 4, 2.0, 1.0);
    for (MassType t : {MassType::voronoi, MassType::barycentric}) {
      const auto a = vertex_areas(g, {.type = t});
      CHECK(a.sum() == doctest::Approx(2.0).epsilon(1e-13));
      CHECK(a.minCoeff() > 0.0);
      // Interior vertex of a regular right-triangle grid: the area of one grid cell.
      CHECK(a[2 * 6 + 2] == doctest::Approx(0.4 * 0.25).epsilon(1e-13));
    }
    const auto s = test::icosphere(3);
    double area = 0.0;
    for (Index f = 0; f < num_faces(s); ++f) {
      const auto t = face(s, f);
      area +=
          0.5 * (position(s, t[1]) - position(s, t[0])).cross(position(s, t[2]) - position(s, t[0])).norm();
    }
    CHECK(vertex_areas(s).sum() == doctest::Approx(area).epsilon(1e-13));
    CHECK(vertex_areas(s, {.type = MassType::barycentric}).sum() == doctest::Approx(area).epsilon(1e-13));
    const auto R = mass_matrix(s);
    CHECK(R.nonZeros() == num_vertices(s));
    CHECK(R.diagonal().sum() == doctest::Approx(area).epsilon(1e-13));

    // One obtuse triangle: area/2 at the obtuse corner, area/4 at the others.
    EigenMesh t;
    t.V.resize(3, 3);
    t.V << 0, 0, 0, 4, 0, 0, 2, 0.5, 0;  // obtuse at vertex 2, area 1
    t.F.resize(1, 3);
    t.F << 0, 1, 2;
    const auto at = vertex_areas(t);
    CHECK(at[2] == doctest::Approx(0.5));
    CHECK(at[0] == doctest::Approx(0.25));
    CHECK(at[1] == doctest::Approx(0.25));
    // An acute one: the Voronoi areas of an equilateral triangle are area/3 each.
    t.V << 0, 0, 0, 1, 0, 0, 0.5, std::sqrt(3.0) / 2, 0;
    const auto ae = vertex_areas(t);
    for (int k = 0; k < 3; ++k) CHECK(ae[k] == doctest::Approx(std::sqrt(3.0) / 12));
  }

  TEST_CASE("mass matrix: an isolated vertex is an error unless a floor is requested") {
    auto m = test::tetrahedron();
    m.V.conservativeResize(5, 3);
    m.V.row(4) << 3, 3, 3;
    try {
      (void)vertex_areas(m);
      FAIL("expected InvalidMeshError");
    } catch (const InvalidMeshError& e) {
      REQUIRE(e.elements().size() == 1);
      CHECK(e.elements()[0] == 4);
    }
    const auto a = vertex_areas(m, {.min_vertex_area = 1e-8});
    CHECK(a[4] > 0.0);
    CHECK(a[4] < 1e-7 * a[0]);
    CHECK_THROWS_AS(vertex_areas(m, {.min_vertex_area = 2.0}), InvalidArgument);
  }
}
