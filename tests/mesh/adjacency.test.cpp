// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <descry/mesh/adjacency.hpp>
#include <map>
#include <random>
#include <vector>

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
  TEST_CASE("adjacency of irregular connectivity matches a map-based reference") {
    // A 70-face fan around vertex 0 (a row longer than the insertion-sort limit) in shuffled
    // order with half the faces flipped, the same fan around the last vertex, a non-manifold
    // edge (three faces), a repeated face and an isolated vertex.
    const Index n = 70;
    std::vector<std::array<Index, 3>> tris;
    for (Index i = 0; i < n; ++i) tris.push_back({0, 1 + i, 1 + (i + 1) % n});
    for (Index i = 0; i < n; ++i) tris.push_back({n + 1 + i, n + 1 + (i + 1) % n, 2 * n + 1});
    tris.push_back({0, 1, 2 * n + 2});
    tris.push_back({0, 2, 1});
    std::mt19937 rng(5);
    std::shuffle(tris.begin(), tris.end(), rng);
    for (std::size_t i = 0; i < tris.size(); i += 2) std::swap(tris[i][1], tris[i][2]);
    EigenMesh m;
    m.V = VertexMatrix::Random(2 * n + 4, 3);  // vertex 2n + 3 is isolated
    m.F.resize(static_cast<Index>(tris.size()), 3);
    for (Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) m.F(f, k) = tris[static_cast<std::size_t>(f)][k];
    const auto A = build_adjacency(m);

    std::map<std::pair<Index, Index>, std::vector<Index>> ref;  // edge -> faces, ascending
    for (Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Index a = m.F(f, k), b = m.F(f, (k + 1) % 3);
        ref[{std::min(a, b), std::max(a, b)}].push_back(f);
      }
    REQUIRE(A.num_edges() == static_cast<Index>(ref.size()));
    Index e = 0;
    for (const auto& [ab, faces] : ref) {
      CHECK(A.edges(e, 0) == ab.first);
      CHECK(A.edges(e, 1) == ab.second);
      const auto got = A.faces_of_edge(e);
      CHECK(std::vector<Index>(got.begin(), got.end()) == faces);
      ++e;
    }
    for (Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Index fe = A.face_edges(f, k);
        CHECK(A.edges(fe, 0) == std::min(m.F(f, k), m.F(f, (k + 1) % 3)));
        CHECK(A.edges(fe, 1) == std::max(m.F(f, k), m.F(f, (k + 1) % 3)));
      }
    for (Index v = 0; v < num_vertices(m); ++v) {
      std::vector<Index> nb;
      for (const auto& [ab, faces] : ref)
        if (ab.first == v || ab.second == v) nb.push_back(ab.first == v ? ab.second : ab.first);
      std::sort(nb.begin(), nb.end());
      const auto got = A.neighbors(v);
      CHECK(std::vector<Index>(got.begin(), got.end()) == nb);
      for (std::size_t j = 0; j < got.size(); ++j) {
        const Index ej = A.incident_edges(v)[j];
        CHECK(((A.edges(ej, 0) == v && A.edges(ej, 1) == got[j]) ||
               (A.edges(ej, 1) == v && A.edges(ej, 0) == got[j])));
      }
    }
    CHECK(A.neighbors(2 * n + 3).empty());
    CHECK(A.faces_of_vertex(0).size() == static_cast<std::size_t>(n + 2));
    CHECK(A.faces_of_edge(A.face_edges(0, 0)).size() >= 1);
  }
  TEST_CASE("adjacency rejects bad indices") {
    auto m = test::tetrahedron();
    m.F(2, 1) = 7;
    CHECK_THROWS_AS(build_adjacency(m), InvalidMeshError);
    m.F(2, 1) = m.F(2, 0);
    CHECK_THROWS_AS(build_adjacency(m), InvalidMeshError);
  }
}
