// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/io/read_mesh.hpp>
#include <descry/mesh/validate.hpp>
#include <limits>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("mesh") {
  TEST_CASE("validate: a clean closed mesh") {
    const auto r = validate(test::icosphere(2));
    CHECK(r.clean());
    CHECK(r.well_formed());
    CHECK(r.closed);
    CHECK(r.manifold);
    CHECK(r.components.size() == 1);
    CHECK(r.euler_characteristic == 2);
    CHECK(r.genus == 0);
    CHECK(r.num_edges == 480);
    CHECK_NOTHROW(
        require(r, {.manifold = true, .oriented = true, .closed = true, .single_component = true}, "t"));
  }
  TEST_CASE("validate never throws and names every defect") {
    EigenMesh m = test::box();  // 8 vertices, 12 faces
    m.V.conservativeResize(11, 3);
    m.V.row(8) = m.V.row(3);                                       // duplicate vertex
    m.V.row(9) << std::numeric_limits<double>::quiet_NaN(), 0, 0;  // NaN
    m.V.row(10) << 5, 5, 5;                                        // unreferenced
    m.F.conservativeResize(17, 3);
    m.F.row(12) << 0, 1, 42;                         // out of range
    m.F.row(13) << 0, 0, 1;                          // repeated index
    m.F.row(14) = m.F.row(2);                        // duplicate face
    m.F.row(15) << m.F(2, 1), m.F(2, 0), m.F(2, 2);  // duplicate, opposite orientation
    m.F.row(16) << 9, 0, 1;                          // touches the NaN vertex
    MeshReport r;
    REQUIRE_NOTHROW(r = validate(m));
    CHECK(r.nonfinite_vertices == std::vector<Index>{9});
    CHECK(r.out_of_range_faces == std::vector<Index>{12});
    CHECK(r.repeated_index_faces == std::vector<Index>{13});
    CHECK(r.degenerate_faces == std::vector<Index>{13});
    CHECK(r.duplicate_faces == std::vector<Index>{14, 15});
    CHECK(r.duplicate_vertices == std::vector<Index>{8});
    CHECK(r.unreferenced_vertices == std::vector<Index>{8, 10});
    CHECK_FALSE(r.manifold);  // three/four faces on the duplicated triangle's edges
    CHECK_FALSE(r.non_manifold_edges.empty());
    CHECK_FALSE(r.well_formed());
    CHECK(r.face_component[12] == -1);
    CHECK(r.face_component[0] == 0);
    CHECK_THROWS_WITH_AS(require(r, {}, "algo"), doctest::Contains("algo: mesh has 1 vertices with NaN"),
                         InvalidMeshError);
    try {
      require(r, {}, "algo");
    } catch (const InvalidMeshError& e) {
      CHECK(e.elements() == std::vector<std::int64_t>{9});
    }
  }
  TEST_CASE("validate: zero-area and needle faces by relative tolerance") {
    EigenMesh m;
    m.V.resize(6, 3);
    m.V << 0, 0, 0, 1, 0, 0, 2, 0, 0,      // collinear
        0, 0, 1, 1e6, 0, 1, 1e6, 1e-9, 1;  // needle: 2A / l^2 = 1e-15
    m.F.resize(2, 3);
    m.F << 0, 1, 2, 3, 4, 5;
    const auto r = validate(m);
    CHECK(r.degenerate_faces == std::vector<Index>{0, 1});
    CHECK(r.well_formed());
    CHECK_THROWS_AS(require(r, {.non_degenerate = true}, "x"), InvalidMeshError);
    // A tiny but well-shaped triangle is not degenerate: the test is scale free.
    EigenMesh small = test::tetrahedron();
    small.V *= 1e-9;
    CHECK(validate(small).degenerate_faces.empty());
  }
  TEST_CASE("require: messages name the failed requirement") {
    const auto open = validate(test::grid(3, 3));
    CHECK_NOTHROW(require(open, {.manifold = true}, "algo"));
    CHECK_THROWS_WITH_AS(require(open, {.closed = true}, "reeb"),
                         doctest::Contains("reeb: mesh is not closed (1 boundary loops, 12 boundary edges)"),
                         InvalidMeshError);
    const EigenMesh two = test::disjoint_union(test::tetrahedron(), test::tetrahedron(), {10, 10, 10});
    CHECK_THROWS_WITH_AS(require_valid(two, {.single_component = true}, "mds"),
                         doctest::Contains("2 connected components"), InvalidMeshError);
    CHECK_THROWS_WITH_AS(require(validate(EigenMesh{}), {}, "x"), doctest::Contains("empty"),
                         InvalidMeshError);
    auto flipped = test::icosphere(1);
    std::swap(flipped.F(0, 0), flipped.F(0, 1));
    CHECK_THROWS_WITH_AS(require_valid(flipped, {.oriented = true}, "x"),
                         doctest::Contains("3 inconsistently oriented edges"), InvalidMeshError);
  }
  TEST_CASE("validate on CGAL meshes: shuffled orientation, duplicates, genus") {
    const auto shuffled = validate(read_mesh(test::cgal_mesh("meshes/cube-shuffled.off")));
    CHECK_FALSE(shuffled.consistently_oriented);
    CHECK(shuffled.orientable);
    CHECK(shuffled.closed);
    const auto elephant = validate(read_mesh(test::cgal_mesh("meshes/elephant.off")));
    CHECK(elephant.clean());
    CHECK(elephant.genus == 3);
    const auto degtri = validate(read_mesh(test::cgal_mesh("meshes/degtri_sliding.off")));
    CHECK(degtri.degenerate_faces.size() == 4);
    const auto boeing = validate(read_mesh(test::cgal_mesh("meshes/boeing.off")));
    CHECK(boeing.components.size() == 122);
    CHECK(boeing.duplicate_vertices.size() == 1477);
  }
}
