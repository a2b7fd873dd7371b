// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/morse/height.hpp>
#include <descry/morse/morse_function.hpp>
#include <descry/reeb/build_reeb_graph.hpp>

#include "support/meshes.hpp"

using namespace descry;

namespace {
Scalar mesh_area(const EigenMesh& m) {
  Scalar a = 0;
  for (Index f = 0; f < m.F.rows(); ++f) {
    const Vector3 p0 = m.V.row(m.F(f, 0)), p1 = m.V.row(m.F(f, 1)), p2 = m.V.row(m.F(f, 2));
    a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
  }
  return a;
}
VertexField height01(const EigenMesh& m, const Vector3& axis) {
  return normalize_to_unit_range(HeightFunction{axis}.values(m));
}
}  // namespace

TEST_SUITE("reeb") {
  TEST_CASE("torus with a tilted height: one loop at fine resolution") {
    const auto m = test::torus(48, 24);
    // Torus around +Z lying flat: height along a nearly horizontal axis gives 1 min, 2 saddles, 1 max.
    const VertexField f = height01(m, Vector3(1.0, 0.13, 0.07));
    ReebGraphOptions o;
    o.resolution = 5;
    const ReebGraph g = build_reeb_graph(m, f, o);
    CHECK(g.num_resolutions() == 6);
    CHECK(first_betti_number(g.finest()) == 1);
    CHECK(graph_components(g.finest()) == 1);
    CHECK_FALSE(g.too_coarse);
    Scalar area = 0;
    for (const auto& n : g.finest().nodes) area += n.area;
    CHECK(std::abs(area - mesh_area(m)) <= 1e-12 * mesh_area(m));
    // The coarsest resolution holds the whole torus in one node of genus 1.
    REQUIRE(g.coarsest().nodes.size() == 1);
    CHECK(g.coarsest().nodes[0].genus == 1);
    CHECK(g.coarsest().too_coarse);
  }
}
