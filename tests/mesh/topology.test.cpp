// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/io/read_mesh.hpp>
#include <descry/mesh/measures.hpp>
#include <descry/mesh/topology.hpp>
#include <numbers>
#include <set>

#include "support/meshes.hpp"

using namespace descry;

namespace {
EigenMesh make(std::vector<Vector3> V, std::vector<std::array<Index, 3>> F) {
  EigenMesh m;
  m.V.resize(static_cast<Index>(V.size()), 3);
  m.F.resize(static_cast<Index>(F.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) m.V.row(static_cast<Index>(i)) = V[i].transpose();
  for (std::size_t i = 0; i < F.size(); ++i) m.F.row(static_cast<Index>(i)) << F[i][0], F[i][1], F[i][2];
  return m;
}
/// Moebius strip: n quads around a half-twisted band (non-orientable, one boundary loop).
EigenMesh moebius(int n) {
  std::vector<Vector3> V;
  std::vector<std::array<Index, 3>> F;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * i / n;
    for (int s = -1; s <= 1; s += 2) {
      const double w = 0.3 * s;
      V.emplace_back((1 + w * std::cos(t / 2)) * std::cos(t), (1 + w * std::cos(t / 2)) * std::sin(t),
                     w * std::sin(t / 2));
    }
  }
  for (int i = 0; i < n; ++i) {
    const Index a = 2 * i, b = 2 * i + 1;
    Index c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist
    F.push_back({a, c, b});
    F.push_back({b, c, d});
  }
  return make(V, F);
}
}  // namespace

TEST_SUITE("mesh") {
  TEST_CASE("topology of generated closed meshes: sphere genus 0, torus genus 1") {
    const auto sphere = analyze_topology(test::icosphere(2));
    CHECK(sphere.components.count == 1);
    CHECK(sphere.euler_characteristic == 2);
    CHECK(sphere.closed);
    CHECK(sphere.manifold);
    CHECK(sphere.consistently_oriented);
    CHECK(sphere.per_component[0].genus == 0);
    CHECK(sphere.boundary.loops.empty());

    const auto torus = analyze_topology(test::torus(12, 8));
    CHECK(torus.euler_characteristic == 0);
    CHECK(torus.per_component[0].genus == 1);
    CHECK(torus.genus_of_closed_components == 1);
    CHECK(torus.adjacency.num_edges() == 12 * 8 * 3);
  }
  TEST_CASE("boundary loops of open meshes are ordered vertex cycles") {
    const auto g = test::grid(4, 3);
    const auto T = analyze_topology(g);
    REQUIRE(T.boundary.loops.size() == 1);
    const auto& loop = T.boundary.loops[0];
    CHECK(loop.size() == 14);
    CHECK(T.boundary.open_chains == 0);
    CHECK(T.per_component[0].euler_characteristic == 1);
    CHECK(T.per_component[0].genus == 0);
    CHECK_FALSE(T.closed);
    // Consecutive loop vertices are joined by boundary edges, and the loop follows the faces'
    // orientation: the boundary of a CCW grid seen from +Z runs counter-clockwise.
    double signed_area = 0;
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const Vector3 a = g.V.row(loop[i]), b = g.V.row(loop[(i + 1) % loop.size()]);
      CHECK((b - a).norm() == doctest::Approx(0.25).epsilon(0.34));  // grid steps 1/4 or 1/3
      signed_area += a.x() * b.y() - b.x() * a.y();
    }
    CHECK(signed_area / 2 == doctest::Approx(1.0));

    const auto cyl = analyze_topology(test::cylinder(10, 3));
    CHECK(cyl.boundary.loops.size() == 2);
    CHECK(cyl.boundary.loops[0].size() == 10);
    CHECK(cyl.per_component[0].euler_characteristic == 0);
    CHECK(cyl.per_component[0].genus == 0);
  }
  TEST_CASE("components of disjoint meshes, vertex and face labels") {
    EigenMesh a = test::tetrahedron(), b = test::box();
    EigenMesh m;
    m.V.resize(a.V.rows() + b.V.rows() + 1, 3);
    m.V << a.V, b.V, Eigen::RowVector3d(9, 9, 9);  // plus one isolated vertex
    m.F.resize(a.F.rows() + b.F.rows(), 3);
    m.F << a.F, (b.F.array() + static_cast<Index>(a.V.rows())).matrix();
    const auto T = analyze_topology(m);
    CHECK(T.components.count == 2);
    CHECK(T.components.vertex_label[0] == 0);
    CHECK(T.components.vertex_label[4] == 1);
    CHECK(T.components.vertex_label[12] == -1);
    CHECK(T.unreferenced_vertices == std::vector<Index>{12});
    for (Index f = 0; f < 4; ++f) CHECK(T.components.face_label[f] == 0);
    for (Index f = 4; f < 16; ++f) CHECK(T.components.face_label[f] == 1);
    CHECK(T.per_component[0].num_vertices == 4);
    CHECK(T.per_component[1].num_faces == 12);
    CHECK(T.euler_characteristic == 2 + 2 + 1);
    CHECK(T.genus_of_closed_components == 0);
  }
  TEST_CASE("vertex_components: one pass over faces, isolated vertices either way") {
    // An isolated vertex between two components, and the second component's faces listed first:
    // labels still follow each component's lowest vertex.
    EigenMesh a = test::tetrahedron(), b = test::icosphere(1);
    EigenMesh m;
    m.V.resize(a.V.rows() + 1 + b.V.rows(), 3);
    m.V << a.V, Eigen::RowVector3d(9, 9, 9), b.V;
    m.F.resize(a.F.rows() + b.F.rows(), 3);
    m.F << (b.F.array() + static_cast<Index>(a.V.rows() + 1)).matrix(), a.F;
    const auto plain = vertex_components(m);
    CHECK(plain.count == 2);
    CHECK(plain.vertex_label[0] == 0);
    CHECK(plain.vertex_label[4] == -1);
    CHECK(plain.vertex_label[5] == 1);
    CHECK(plain.vertex_label == connected_components(m).vertex_label);
    const auto own = vertex_components(m, IsolatedVertices::own_component);
    CHECK(own.count == 3);
    CHECK(own.vertex_label[4] == 1);
    for (Index v = 5; v < m.V.rows(); ++v) CHECK(own.vertex_label[v] == 2);
    for (Index v = 0; v < 4; ++v) CHECK(own.vertex_label[v] == 0);
    CHECK(vertex_components(EigenMesh{}).count == 0);
  }

  TEST_CASE("non-manifold edge and bowtie vertex") {
    // Three triangles on edge (0,1).
    const auto fin =
        make({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}}, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
    const auto T = analyze_topology(fin);
    REQUIRE(T.non_manifold_edges.size() == 1);
    CHECK(T.adjacency.edges(T.non_manifold_edges[0], 0) == 0);
    CHECK(T.adjacency.edges(T.non_manifold_edges[0], 1) == 1);
    CHECK_FALSE(T.manifold);
    CHECK_FALSE(T.per_component[0].genus.has_value());
    CHECK(T.non_manifold_vertices.empty());
    // Two triangles sharing only vertex 0.
    const auto bow = make({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}}, {{0, 1, 2}, {0, 3, 4}});
    const auto B = analyze_topology(bow);
    CHECK(B.non_manifold_vertices == std::vector<Index>{0});
    CHECK(B.components.count == 1);
    CHECK_FALSE(B.manifold);
    // The boundary walk through the pinch terminates and covers all 6 boundary edges.
    std::size_t n = 0;
    for (const auto& l : B.boundary.loops) n += l.size();
    CHECK(n == 6);
    CHECK(B.boundary.boundary_edges.size() == 6);
  }
  TEST_CASE("orientation: a flipped face, a Moebius strip") {
    auto m = test::icosphere(1);
    std::swap(m.F(3, 0), m.F(3, 1));
    const auto T = analyze_topology(m);
    CHECK(T.misoriented_edges.size() == 3);
    CHECK_FALSE(T.consistently_oriented);
    CHECK(T.orientable);  // flipping face 3 back repairs it
    CHECK(T.per_component[0].genus == 0);

    const auto mb = analyze_topology(moebius(12));
    CHECK_FALSE(mb.orientable);
    CHECK(mb.boundary.loops.size() == 1);
    CHECK(mb.boundary.loops[0].size() == 24);
    CHECK(mb.per_component[0].euler_characteristic == 0);
    CHECK_FALSE(mb.per_component[0].genus.has_value());
  }
  TEST_CASE("measures: area, signed volume and box of analytic shapes") {
    const auto b = test::box(1, 2, 3);
    CHECK(surface_area(b) == doctest::Approx(2 * (2 + 3 + 6)));
    CHECK(signed_volume(b) == doctest::Approx(6));
    EigenMesh flipped = b;
    flipped.F.col(0).swap(flipped.F.col(1));
    CHECK(signed_volume(flipped) == doctest::Approx(-6));
    const auto box = bounding_box(b);
    CHECK(box.min == Vector3(0, 0, 0));
    CHECK(box.max == Vector3(1, 2, 3));
    CHECK(bounding_box(EigenMesh{}).empty());
    // Torus volume 2 pi^2 R r^2, within the discretisation error of a 64 x 32 torus.
    const auto t = test::torus(64, 32, 1.0, 0.3);
    CHECK(signed_volume(t) == doctest::Approx(2 * std::numbers::pi * std::numbers::pi * 0.09).epsilon(0.01));
    CHECK(surface_area(t) == doctest::Approx(4 * std::numbers::pi * std::numbers::pi * 0.3).epsilon(0.01));
  }
  TEST_CASE("CGAL meshes: genus of tori and multi-holed tori, spheres, open meshes") {
    struct Case {
      const char* file;
      Index V, F, E, components, loops, chi, genus;
    };
    const Case cases[] = {
        {"meshes/sphere.off", 162, 320, 480, 1, 0, 2, 0},
        {"meshes/icosahedron.off", 12, 20, 30, 1, 0, 2, 0},
        {"meshes/torus_quad.off", 25, 50, 75, 1, 0, 0, 1},
        {"meshes/knot1.off", 3200, 6400, 9600, 1, 0, 0, 1},
        {"meshes/double-torus-example.off", 231, 466, 699, 1, 0, -2, 2},
        {"meshes/eight.off", 315, 634, 951, 1, 0, -2, 2},
        {"meshes/3torus.off", 19, 46, 69, 1, 0, -4, 3},
        {"meshes/elephant.off", 2775, 5558, 8337, 1, 0, -4, 3},
        {"meshes/knot2.off", 5760, 11520, 17280, 2, 0, 0, 2},
        {"meshes/cylinder.off", 1200, 2262, 3461, 1, 1, 1, 0},
        {"meshes/triangular_hole.off", 6, 6, 12, 1, 2, 0, 0},
        {"meshes/holes.off", 4291, 8288, 12584, 1, 7, -5, 0},
        {"meshes/blobby_3cc.off", 1820, 3417, 5235, 3, 4, 2, 0},
    };
    for (const Case& c : cases) {
      CAPTURE(c.file);
      const EigenMesh m = read_mesh(test::cgal_mesh(c.file));
      const auto T = analyze_topology(m);
      CHECK(num_vertices(m) == c.V);
      CHECK(num_faces(m) == c.F);
      CHECK(T.adjacency.num_edges() == c.E);
      CHECK(T.components.count == c.components);
      CHECK(static_cast<Index>(T.boundary.loops.size()) == c.loops);
      CHECK(T.euler_characteristic == c.chi);
      CHECK(T.manifold);
      CHECK(T.boundary.open_chains == 0);
      Index g = 0;
      for (const auto& pc : T.per_component) {
        REQUIRE(pc.genus.has_value());
        g += *pc.genus;
      }
      CHECK(g == c.genus);
    }
    // Three boundary loops on a double torus: chi = 2 - 2g - b = -5 with g = 2.
    const auto T = analyze_topology(read_mesh(test::cgal_mesh("meshes/double-torus-3-holes.off")));
    CHECK(T.per_component[0].num_boundary_loops == 3);
    CHECK(T.per_component[0].euler_characteristic == -5);
    CHECK(T.per_component[0].genus == 2);
    CHECK(T.genus_of_closed_components == 0);
  }
}
