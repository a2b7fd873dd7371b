// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/mesh/adjacency.hpp>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("mesh") {
  TEST_CASE("adjacency of a tetrahedron") {
    const auto m = test::tetrahedron();
    const auto A = build_adjacency(m);
    CHECK(A.num_edges() == 6);
    for (Index e = 0; e < 6; ++e) CHECK(A.faces_of_edge(e).size() == 2);
    for (Index v = 0; v < 4; ++v) {
      CHECK(A.neighbors(v).size() == 3);
      CHECK(A.faces_of_vertex(v).size() == 3);
      CHECK(std::is_sorted(A.neighbors(v).begin(), A.neighbors(v).end()));
    }
  }
  TEST_CASE("adjacency of a grid: edge count and boundary edges") {
    const auto m = test::grid(4, 3);
    const auto A = build_adjacency(m);
    // Edges of a triangulated grid: horizontal + vertical + diagonals.
    CHECK(A.num_edges() == 4 * 4 + 5 * 3 + 4 * 3);
    int boundary = 0;
    for (Index e = 0; e < A.num_edges(); ++e) boundary += A.faces_of_edge(e).size() == 1;
    CHECK(boundary == 2 * (4 + 3));
    for (Index f = 0; f < num_faces(m); ++f)
      for (int k = 0; k < 3; ++k) {
        const Index e = A.face_edges(f, k);
        const Index a = std::min(m.F(f, k), m.F(f, (k + 1) % 3)),
                    b = std::max(m.F(f, k), m.F(f, (k + 1) % 3));
        CHECK(A.edges(e, 0) == a);
        CHECK(A.edges(e, 1) == b);
      }
  }
  TEST_CASE("adjacency rejects bad indices") {
    auto m = test::tetrahedron();
    m.F(2, 1) = 7;
    CHECK_THROWS_AS(build_adjacency(m), InvalidMeshError);
    m.F(2, 1) = m.F(2, 0);
    CHECK_THROWS_AS(build_adjacency(m), InvalidMeshError);
  }
}
