// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/io/read_mesh.hpp>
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
ReebGraph build(const EigenMesh& m, const VertexField& f, Index R) {
  ReebGraphOptions o;
  o.resolution = R;
  o.contours = true;
  return build_reeb_graph(m, f, o);
}
Index genus_sum(const ReebResolution& r) {
  Index g = 0;
  for (const auto& n : r.nodes) g += n.genus;
  return g;
}
// Invariants every graph must satisfy, whatever the function.
void check_invariants(const ReebGraph& g, const EigenMesh& m, Index surface_genus) {
  const Scalar A = mesh_area(m);
  CHECK(std::abs(g.total_area - A) <= 1e-12 * A);
  for (Index r = 0; r < g.num_resolutions(); ++r) {
    const ReebResolution& res = g.resolutions[r];
    Scalar area = 0;
    for (const auto& n : res.nodes) {
      area += n.area;
      // Regions stay inside their interval (end intervals are open-ended).
      if (n.interval > 0) CHECK(n.value_min >= res.bounds[n.interval]);
      if (n.interval + 1 < res.num_intervals()) CHECK(n.value_max <= res.bounds[n.interval + 1]);
      CHECK(n.genus >= 0);
      if (r > 0) {
        REQUIRE(n.parent >= 0);
        CHECK(n.interval / 2 == g.resolutions[r - 1].nodes[n.parent].interval);
      }
    }
    CHECK(std::abs(area - A) <= 1e-12 * A);
    // Handles are seen either as graph loops or as node genus, at every resolution.
    CHECK(first_betti_number(res) + genus_sum(res) == surface_genus);
    CHECK(graph_components(res) == g.surface_components);
    for (const auto& e : res.edges) {
      CHECK(res.nodes[e.lower].interval == e.cut);
      CHECK(res.nodes[e.upper].interval == e.cut + 1);
    }
    if (r + 1 < g.num_resolutions()) {
      const ReebResolution& fine = g.resolutions[r + 1];
      for (Index k = 0; k < static_cast<Index>(res.nodes.size()); ++k) {
        Scalar child_area = 0;
        for (Index c : res.nodes[k].children) {
          CHECK(fine.nodes[c].parent == k);
          child_area += fine.nodes[c].area;
        }
        CHECK(std::abs(child_area - res.nodes[k].area) <= 1e-12 * A);
      }
    }
  }
  if (!g.contours.nodes.empty()) {
    CHECK(first_betti_number(g.contours) == first_betti_number(g.finest()));
    CHECK(graph_components(g.contours) == g.surface_components);
  }
}
}  // namespace

TEST_SUITE("reeb") {
  TEST_CASE("torus with a tilted height: one loop at fine resolution, genus when coarse") {
    const auto m = test::torus(48, 24);
    // The torus lies flat: a nearly horizontal axis gives 1 min, 2 saddles, 1 max.
    const VertexField f = height01(m, Vector3(1.0, 0.13, 0.07));
    const ReebGraph g = build(m, f, 5);
    CHECK(g.num_resolutions() == 6);
    CHECK(first_betti_number(g.finest()) == 1);
    CHECK(genus_sum(g.finest()) == 0);
    CHECK_FALSE(g.too_coarse);
    check_invariants(g, m, 1);
    // The coarsest resolution holds the whole torus in one node of genus 1, and says so.
    REQUIRE(g.coarsest().nodes.size() == 1);
    CHECK(g.coarsest().nodes[0].genus == 1);
    CHECK(g.coarsest().nodes[0].euler_characteristic == 0);
    CHECK(g.coarsest().too_coarse);
    CHECK(g.coarsest().nodes[0].vertices.size() == static_cast<std::size_t>(m.V.rows()));
    CHECK(g.coarsest().nodes[0].faces.size() == static_cast<std::size_t>(m.F.rows()));
  }

  TEST_CASE("a handle inside one interval sets the genus and the flag") {
    const auto m = test::torus(48, 24);
    // Height nearly along the torus axis; with 2 intervals, the cut through the middle crosses
    // the tube twice (two circles) so the graph shows the loop; with cuts near the top only the
    // lowest interval holds the whole handle.
    const VertexField f = height01(m, Vector3(0.05, 0.02, 1.0));
    ReebGraphOptions o;
    o.cuts = {0.95};
    const ReebGraph g = build_reeb_graph(m, f, o);
    REQUIRE(g.finest().nodes.size() == 2);
    CHECK(g.too_coarse);
    CHECK(g.finest().nodes[0].genus == 1);
    CHECK(g.finest().nodes[0].boundary_loops == 1);
    CHECK(g.finest().nodes[1].genus == 0);
    CHECK(first_betti_number(g.finest()) == 0);
    o.cuts = {0.5};
    const ReebGraph h = build_reeb_graph(m, f, o);
    CHECK(first_betti_number(h.finest()) == 1);
    CHECK(h.finest().edges.size() == 2);  // a multigraph: two contours, two parallel edges
    CHECK_FALSE(h.too_coarse);
  }

  TEST_CASE("sphere gives a tree; area and value ranges exact") {
    const auto m = test::icosphere(3);
    const ReebGraph g = build(m, height01(m, Vector3(0.2, 0.3, 1.0)), 4);
    CHECK(first_betti_number(g.finest()) == 0);
    CHECK(g.finest().nodes.size() == 16);  // a convex surface: one region per interval
    for (const auto& e : g.finest().edges) CHECK(e.closed);
    check_invariants(g, m, 0);
    // Endpoints of the contour graph: the two extrema.
    Index leaves = 0;
    for (Index d : degrees(g.contours)) leaves += d == 1;
    CHECK(leaves == 2);
  }

  TEST_CASE("contour lengths on a sphere match circles") {
    const auto m = test::icosphere(4);
    const VertexField z = HeightFunction{}.values(m);
    ReebGraphOptions o;
    o.cuts = {0.0};
    const ReebGraph g = build_reeb_graph(m, z, o);
    REQUIRE(g.finest().edges.size() == 1);
    CHECK(g.finest().edges[0].length == doctest::Approx(2 * M_PI).epsilon(0.01));
    CHECK(g.finest().edges[0].centroid.norm() < 1e-9);
    CHECK(g.finest().nodes[0].area == doctest::Approx(g.finest().nodes[1].area).epsilon(1e-9));
  }

  TEST_CASE("CGAL double and triple torus: Betti number equals genus") {
    for (auto [name, genus] :
         {std::pair{"meshes/double-torus-example.off", 2}, std::pair{"meshes/3torus.off", 3},
          std::pair{"meshes/eight.off", 2}, std::pair{"meshes/torus_quad.off", 1}}) {
      CAPTURE(name);
      const EigenMesh m = read_mesh(test::cgal_mesh(name));
      const ReebGraph g = build(m, height01(m, Vector3(0.31, 0.17, 0.93)), 5);
      CHECK(g.surface_euler_characteristic == 2 - 2 * genus);
      CHECK(first_betti_number(g.finest()) == genus);
      check_invariants(g, m, genus);
    }
  }

  TEST_CASE("ties: flat and quantised functions") {
    const auto m = test::torus(24, 12);
    SUBCASE("flat: one node of genus 1 per resolution") {
      const ReebGraph g = build(m, VertexField::Zero(m.V.rows()), 3);
      for (const auto& r : g.resolutions) {
        CHECK(r.nodes.size() == 1);
        CHECK(r.nodes[0].genus == 1);
      }
      check_invariants(g, m, 1);
    }
    SUBCASE("quantised values with cuts exactly on them") {
      VertexField f = height01(m, Vector3(1.0, 0.13, 0.07));
      for (Index v = 0; v < f.size(); ++v) f[v] = std::round(f[v] * 8) / 8;
      const ReebGraph g = build(m, f, 3);  // cuts k/8 equal to vertex values
      check_invariants(g, m, 1);
      const ReebGraph h = build(m, f, 6);
      check_invariants(h, m, 1);
    }
  }

  TEST_CASE("open meshes: cylinder and grid") {
    const auto c = test::cylinder(16, 8);
    const ReebGraph g = build(c, height01(c, Vector3(0.02, 0.01, 1.0)), 2);
    CHECK(g.finest().nodes.size() == 4);
    CHECK(first_betti_number(g.finest()) == 0);
    for (const auto& n : g.finest().nodes) {
      CHECK(n.genus == 0);
      CHECK(n.boundary_loops == 2);  // annuli
    }
    check_invariants(g, c, 0);
    const auto p = test::grid(10, 10);
    const ReebGraph h = build(p, height01(p, Vector3(1.0, 0.3, 0.0)), 3);
    for (const auto& e : h.finest().edges) CHECK_FALSE(e.closed);
    for (const auto& r : h.resolutions)
      for (const auto& n : r.nodes) {
        CHECK(n.genus == 0);
        CHECK(n.boundary_loops == 1);  // discs
        CHECK(n.euler_characteristic == 1);
      }
    check_invariants(h, p, 0);
  }

  TEST_CASE("several components: one graph component each") {
    const auto a = test::torus(24, 12);
    EigenMesh m;
    m.V.resize(2 * a.V.rows(), 3);
    m.V << a.V, (a.V.rowwise() + Eigen::RowVector3d(5.0, 0.0, 0.0));
    m.F.resize(2 * a.F.rows(), 3);
    m.F << a.F, (a.F.array() + static_cast<Index>(a.V.rows())).matrix();
    const ReebGraph g = build(m, height01(m, Vector3(1.0, 0.13, 0.07)), 6);
    CHECK(g.surface_components == 2);
    CHECK(graph_components(g.finest()) == 2);
    CHECK(first_betti_number(g.finest()) == 2);
    check_invariants(g, m, 2);
    for (const auto& n : g.finest().nodes) CHECK(n.component == (n.centroid.x() > 2.5 ? 1 : 0));
  }

  TEST_CASE("bad input gives clear errors") {
    auto m = test::tetrahedron();
    const VertexField f = VertexField::LinSpaced(4, 0.0, 1.0);
    SUBCASE("NaN coordinate") {
      m.V(2, 1) = std::nan("");
      CHECK_THROWS_AS(build_reeb_graph(m, f), InvalidMeshError);
    }
    SUBCASE("NaN value") {
      VertexField g = f;
      g[1] = std::nan("");
      CHECK_THROWS_AS(build_reeb_graph(m, g), InvalidArgument);
    }
    SUBCASE("wrong number of values") {
      CHECK_THROWS_AS(build_reeb_graph(m, VertexField::Zero(3)), InvalidArgument);
    }
    SUBCASE("non-manifold edge") {
      EigenMesh n = m;
      n.V.conservativeResize(5, 3);
      n.V.row(4) << 3, 3, 3;
      n.F.conservativeResize(5, 3);
      n.F.row(4) << 0, 1, 4;  // a third triangle on edge (0, 1)
      CHECK_THROWS_WITH_AS(build_reeb_graph(n, VertexField::LinSpaced(5, 0.0, 1.0)),
                           doctest::Contains("non-manifold edge"), InvalidMeshError);
    }
    SUBCASE("bad cuts and resolution") {
      ReebGraphOptions o;
      o.cuts = {0.5, 0.2};
      CHECK_THROWS_AS(build_reeb_graph(m, f, o), InvalidArgument);
      o.cuts.clear();
      o.resolution = 40;
      CHECK_THROWS_AS(build_reeb_graph(m, f, o), InvalidArgument);
    }
    SUBCASE("empty mesh") { CHECK_THROWS_AS(build_reeb_graph(EigenMesh{}, VertexField{}), InvalidMeshError); }
  }

  TEST_CASE("clip_face_to_interval rebuilds the pieces") {
    const auto m = test::torus(12, 8);
    const VertexField f = height01(m, Vector3(1.0, 0.13, 0.07));
    ReebGraphOptions o;
    o.resolution = 2;
    o.multiresolution = false;
    const ReebGraph g = build_reeb_graph(m, f, o);
    for (const auto& n : g.finest().nodes) {
      Scalar a = 0;
      for (Index t : n.faces) a += clip_face_to_interval(m, f, g.finest().cuts, t, n.interval).area();
      CHECK(a == doctest::Approx(n.area).epsilon(1e-12));
    }
  }
}

TEST_SUITE("reeb") {
  TEST_CASE("contour graph (SRG mode): contours, leaves at extrema, same loops") {
    const auto s = test::icosphere(3);
    const VertexField f = height01(s, Vector3(0.2, 0.3, 1.0));
    const ContourGraph c = build_contour_graph(s, f, midpoint_cuts(8));
    CHECK(c.nodes.size() == 10);  // 8 circles and 2 extrema
    CHECK(c.edges.size() == 9);
    CHECK(first_betti_number(c) == 0);
    Index minima = 0, maxima = 0;
    for (const auto& n : c.nodes) {
      minima += n.kind == ContourNodeKind::minimum;
      maxima += n.kind == ContourNodeKind::maximum;
      if (n.kind == ContourNodeKind::contour) CHECK(n.length > 0);
    }
    CHECK(minima == 1);
    CHECK(maxima == 1);

    const auto t = test::torus(48, 24);
    const VertexField g = height01(t, Vector3(1.0, 0.13, 0.07));
    const ContourGraph a = build_contour_graph(t, g, midpoint_cuts(16));
    const ContourGraph b = build_contour_graph(t, VertexField(1.0 - g.array()), midpoint_cuts(16));
    CHECK(first_betti_number(a) == 1);
    CHECK(a.nodes.size() == b.nodes.size());  // the sign of the function does not matter
    CHECK(a.edges.size() == b.edges.size());
    CHECK_THROWS_AS(build_contour_graph(t, g, {}), InvalidArgument);
    // A whole component inside one band: an isolated node.
    const ContourGraph iso = build_contour_graph(s, VertexField::Zero(s.V.rows()), {0.5});
    REQUIRE(iso.nodes.size() == 1);
    CHECK(iso.nodes[0].kind == ContourNodeKind::isolated);
  }
}

TEST_SUITE("reeb") {
  TEST_CASE("any TriangleMesh model; keep_regions = false keeps the topology only") {
    const auto m = test::torus(24, 12);
    const VertexField f = height01(m, Vector3(1.0, 0.13, 0.07));
    const Eigen::MatrixXd V = m.V;
    const Eigen::MatrixXi F = m.F.cast<int>();
    const MeshView<Eigen::MatrixXd, Eigen::MatrixXi> view(V, F);
    ReebGraphOptions o;
    o.resolution = 4;
    const ReebGraph a = build_reeb_graph(m, f, o);
    o.keep_regions = false;
    const ReebGraph b = build_reeb_graph(view, f, o);
    REQUIRE(a.finest().nodes.size() == b.finest().nodes.size());
    CHECK(a.finest().edges.size() == b.finest().edges.size());
    for (std::size_t i = 0; i < a.finest().nodes.size(); ++i) {
      CHECK(a.finest().nodes[i].area == b.finest().nodes[i].area);
      CHECK(b.finest().nodes[i].vertices.empty());
      CHECK(b.finest().nodes[i].faces.empty());
    }
  }
}

TEST_SUITE("reeb") {
  TEST_CASE(
      "sweep stages on two triangles: pieces, regions, contours, then the array sweep equals the template") {
    // A unit square split along its diagonal (0, 2); the height x crosses cuts 0.25 and 0.75.
    const std::vector<std::array<Index, 3>> F{{0, 1, 2}, {0, 2, 3}};
    const std::vector<Vector3> P{Vector3(0, 0, 0), Vector3(1, 0, 0), Vector3(1, 1, 0), Vector3(0, 1, 0)};
    VertexField f(4);
    f << 0.0, 1.0, 1.0, 0.0;
    const std::vector<Scalar> cuts{0.25, 0.75};
    std::vector<Index> vint(4);
    for (Index v = 0; v < 4; ++v) vint[v] = interval_of(f[v], cuts);
    CHECK(vint == std::vector<Index>{0, 2, 2, 0});
    const detail::ReebEdgeTable ET = detail::reeb_edge_table(F, 4);
    REQUIRE(ET.size() == 5);  // 4 sides on the boundary, the diagonal inside
    const detail::ReebMeshArrays M{F, P, f, cuts, vint, ET};
    // Step 1: each triangle spans intervals 0..2, three pieces each.
    const detail::ReebPieces pc = detail::reeb_pieces(M);
    CHECK(pc.flo == std::vector<Index>{0, 0});
    CHECK(pc.poff == std::vector<Index>{0, 3, 6});
    CHECK(pc(1, 2) == 5);
    // Step 2: the diagonal joins the two triangles' pieces interval by interval: three bands.
    const detail::ReebRegions R = detail::reeb_regions(M, pc);
    CHECK(R.interval == std::vector<Index>{0, 1, 2});
    CHECK(R.pnode == std::vector<Index>{0, 1, 2, 0, 1, 2});
    // Steps 3-4: two open contours (segments of both triangles joined through the diagonal).
    std::vector<Index> vnode;
    ReebResolution fine = detail::reeb_fine_nodes(M, pc, R, std::vector<Index>(4, 0), true, vnode);
    CHECK(vnode == std::vector<Index>{0, 2, 2, 0});
    CHECK(fine.nodes[0].area == doctest::Approx(0.25));
    CHECK(fine.nodes[1].area == doctest::Approx(0.5));
    CHECK(fine.nodes[1].euler_characteristic == 1);  // a disc
    const std::vector<Index> sedge = detail::reeb_fine_edges(M, pc, R, fine);
    REQUIRE(fine.edges.size() == 2);
    CHECK(fine.edges[0].cut == 0);
    CHECK(fine.edges[1].cut == 1);
    CHECK(fine.edges[0].length == doctest::Approx(1.0));
    CHECK(sedge == std::vector<Index>{0, 1, -1, 0, 1, -1});
    // The whole sweep over these arrays is what the template builds from a mesh.
    ReebGraphOptions o;
    o.cuts = cuts;
    const ReebGraph a = detail::reeb_sweep(F, P, f, o);
    EigenMesh m;
    m.V.resize(4, 3);
    m.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
    m.F.resize(2, 3);
    m.F << 0, 1, 2, 0, 2, 3;
    const ReebGraph b = build_reeb_graph(m, f, o);
    REQUIRE(a.num_resolutions() == b.num_resolutions());
    CHECK(a.finest().nodes.size() == 3);
    CHECK(a.finest().edges.size() == b.finest().edges.size());
    CHECK(a.total_area == b.total_area);
    for (const auto& n : a.finest().nodes) CHECK(n.boundary_loops == 1);
  }
}
