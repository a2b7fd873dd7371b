// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/synth/topology.hpp>
#include <utility>

#include "support/meshes.hpp"

using namespace descry;
using namespace descry::synth;

TEST_SUITE("synth") {
  TEST_CASE("surface_topology: counts of a sphere, a torus, an open grid and two components") {
    const SurfaceTopology s = surface_topology(test::icosphere(2));
    CHECK(s.vertices == 162);
    CHECK(s.faces == 320);
    CHECK(s.edges == 480);
    CHECK(s.euler == 2);
    CHECK(s.components == 1);
    CHECK(s.closed_manifold());
    CHECK(s.is_sphere());
    CHECK(s.genus() == 0);

    const SurfaceTopology t = surface_topology(test::torus(12, 8));
    CHECK(t.euler == 0);
    CHECK(t.genus() == 1);
    CHECK(!t.is_sphere());

    const SurfaceTopology g = surface_topology(test::grid(3, 2));  // 12 vertices, 12 faces
    CHECK(g.boundary_edges == 2 * (3 + 2));
    CHECK(g.edges == 3 * 3 + 4 * 2 + 6);  // horizontal, vertical, diagonal
    CHECK(!g.closed_manifold());
    CHECK(g.genus() == -1);

    const SurfaceTopology two =
        surface_topology(test::disjoint_union(test::box(), test::tetrahedron(), {5, 0, 0}));
    CHECK(two.components == 2);
    CHECK(two.euler == 4);
    CHECK(two.closed_manifold());
    CHECK(two.genus() == -1);  // not one connected surface
  }

  TEST_CASE("surface_topology: isolated vertices, a flipped face, a fin") {
    EigenMesh m = test::box();
    m.V.conservativeResize(9, 3);
    m.V.row(8) << 7, 7, 7;
    SurfaceTopology t = surface_topology(m);
    CHECK(t.isolated_vertices == 1);
    CHECK(!t.closed_manifold());

    m = test::box();
    std::swap(m.F(0, 1), m.F(0, 2));  // face 0 reversed
    t = surface_topology(m);
    CHECK(t.misoriented_edges == 3);
    CHECK(!t.closed_manifold());

    m = test::box();  // a third face on edge (0, 1): a non-manifold fin
    m.V.conservativeResize(9, 3);
    m.V.row(8) << 0.5, -1, 0;
    m.F.conservativeResize(13, 3);
    m.F.row(12) << 0, 1, 8;
    t = surface_topology(m);
    CHECK(t.nonmanifold_edges == 1);
    CHECK(!t.closed_manifold());
  }

  TEST_CASE("largest_component keeps the component with the most faces, renumbered in order") {
    const EigenMesh m = test::disjoint_union(test::tetrahedron(), test::icosphere(1), {4, 0, 0});
    const EigenMesh big = largest_component(m);
    CHECK(num_faces(big) == 80);
    CHECK(num_vertices(big) == 42);
    CHECK(big.F == test::icosphere(1).F);  // the second block, indices shifted back by 4
    CHECK((big.V.rowwise() - Eigen::RowVector3d(4, 0, 0) - test::icosphere(1).V).cwiseAbs().maxCoeff() <
          1e-12);
    CHECK(num_faces(largest_component(EigenMesh{})) == 0);
  }
}
