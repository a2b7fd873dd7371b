// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/morse/eigenfunction.hpp>
#include <descry/reeb/build_reeb_graph.hpp>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("morse") {
  TEST_CASE("Fiedler function of an elongated ellipsoid runs along its long axis") {
    EigenMesh m = test::icosphere(3);
    m.V.col(0) *= 3.0;
    const VertexField phi = EigenFunction{}.values(m);
    Index lo = 0, hi = 0;
    phi.minCoeff(&lo);
    phi.maxCoeff(&hi);
    CHECK(std::abs(m.V(lo, 0)) > 2.9);
    CHECK(std::abs(m.V(hi, 0)) > 2.9);
    CHECK(m.V(lo, 0) * m.V(hi, 0) < 0);
    // Its MRG is a path: one region per interval.
    const ReebGraph g = build_reeb_graph(m, Normalized<EigenFunction>{}, ReebGraphOptions{.resolution = 3});
    CHECK(g.finest().nodes.size() == 8);
    CHECK(first_betti_number(g.finest()) == 0);
  }

  TEST_CASE("an MRG from phi_2 on a torus shows its loop, and -phi_2 gives the same topology") {
    const auto m = test::torus(40, 16);
    const VertexField phi = normalize_to_unit_range(EigenFunction{}.values(m));
    const ReebGraph g = build_reeb_graph(m, phi, ReebGraphOptions{.resolution = 4});
    const ReebGraph h =
        build_reeb_graph(m, VertexField(1.0 - phi.array()), ReebGraphOptions{.resolution = 4});
    CHECK(first_betti_number(g.finest()) == 1);
    CHECK(first_betti_number(h.finest()) == 1);
    CHECK(g.finest().nodes.size() == h.finest().nodes.size());
    CHECK(g.finest().edges.size() == h.finest().edges.size());
  }

  TEST_CASE("EigenFunction rejects what it cannot represent") {
    CHECK_THROWS_AS(EigenFunction{.k = 0}.values(test::icosphere(1)), InvalidArgument);
    const auto a = test::icosphere(1);
    EigenMesh two;
    two.V.resize(2 * a.V.rows(), 3);
    two.V << a.V, (a.V.rowwise() + Eigen::RowVector3d(4, 0, 0));
    two.F.resize(2 * a.F.rows(), 3);
    two.F << a.F, (a.F.array() + static_cast<Index>(a.V.rows())).matrix();
    CHECK_THROWS_AS(EigenFunction{}.values(two), InvalidMeshError);
  }
}
