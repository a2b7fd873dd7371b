// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/io/read_mesh.hpp>
#include <descry/voxel/voxelize.hpp>
#include <numbers>
#include <random>

#include "support.hpp"
#include "support/meshes.hpp"

using namespace descry;

namespace {

// Exact enclosed volume of a closed, outward-oriented triangle mesh (divergence theorem).
double mesh_volume(const EigenMesh& m) {
  double v = 0;
  for (Index f = 0; f < num_faces(m); ++f) {
    const Vector3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

// Removes every face whose centroid has z > zcut: a sphere with a round hole on top.
EigenMesh cut_top(const EigenMesh& m, double zcut) {
  EigenMesh out;
  out.V = m.V;
  std::vector<Index> keep;
  for (Index f = 0; f < num_faces(m); ++f) {
    const double zc = (m.V(m.F(f, 0), 2) + m.V(m.F(f, 1), 2) + m.V(m.F(f, 2), 2)) / 3;
    if (zc <= zcut) keep.push_back(f);
  }
  out.F.resize(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t i = 0; i < keep.size(); ++i) out.F.row(i) = m.F.row(keep[i]);
  return out;
}

}  // namespace

TEST_SUITE("voxel") {
  TEST_CASE("box: exact voxel counts") {
    const auto m = test::box(1.0, 1.0, 1.0);
    VoxelGridOptions o;
    o.resolution = 12;
    auto v = voxelize(m, o);
    CHECK(v.occupied == 12 * 12 * 12);
    CHECK(v.spans.size() == 144);
    CHECK(v.volume() == doctest::Approx(1.0));
    o.padding = 2;
    o.resolution = 14;
    v = voxelize(m, o);
    CHECK(v.occupied == 1000);
    CHECK(v.spans.size() == 100);
    for (const auto& s : v.spans) {
      CHECK(s.z_begin == 2);
      CHECK(s.z_end == 12);
    }
    o = {};
    o.placement = GridPlacement::fixed_cell;
    o.cell_size = 0.1;
    v = voxelize(test::box(1.0, 0.5, 0.3), o);
    CHECK(v.occupied == 10 * 5 * 3);
  }

  TEST_CASE("column centres exactly on edges and vertices are counted once") {
    // Cell 1/4 with centres at 0, 1/4, ..., 1: columns run through box faces, edges, vertices and
    // the face diagonals. The tie rule takes x = 0 (not 1) and z = 0 (not 1): 4 x 4 x 4 voxels.
    VoxelGrid g;
    g.cell = 0.25;
    g.origin = Vector3::Constant(-0.125);
    g.dims = {6, 6, 6};
    const auto m = test::box(1.0, 1.0, 1.0);
    for (auto method : {InsideTest::closed, InsideTest::winding})
      for (auto fill : {FillRule::nonzero, FillRule::even_odd}) {
        const auto v = voxelize(m, g, {method, fill});
        CHECK(v.occupied == 64);
        CHECK(v.spans.size() == 16);
      }
    // A finer triangulation with many vertices on column centres: the 1x1 grid patch of test::grid
    // closed by 5 more faces is hard to build, so use translated copies of the box instead: each
    // unit cube of a 2x2x1 block shares faces with its neighbours (internal faces cancel).
    auto block = test::disjoint_union(
        test::disjoint_union(m, test::translated(m, {1, 0, 0})),
        test::disjoint_union(test::translated(m, {0, 1, 0}), test::translated(m, {1, 1, 0})));
    g.dims = {10, 10, 6};
    const auto v = voxelize(block, g);
    CHECK(v.occupied == 8 * 8 * 4);
  }

  TEST_CASE("sphere volume converges with N_g") {
    const auto m = test::icosphere(4, 1.0);
    const double exact = mesh_volume(m);
    double prev = 1e9;
    for (Index n : {16, 32, 64, 128}) {
      VoxelGridOptions o;
      o.resolution = n;
      const auto v = voxelize(m, o);
      const double err = std::abs(v.volume() - exact) / exact;
      CHECK(err < prev * 1.1);
      prev = err;
      CHECK(v.occupied > 0);
    }
    CHECK(prev < 2e-3);
  }

  TEST_CASE("tetrahedron and torus volumes") {
    const auto t = test::tetrahedron();
    VoxelGridOptions o;
    o.resolution = 96;
    CHECK(voxelize(t, o).volume() == doctest::Approx(mesh_volume(t)).epsilon(0.01));
    const auto tor = test::torus(48, 24, 1.0, 0.3);
    CHECK(voxelize(tor, o).volume() == doctest::Approx(mesh_volume(tor)).epsilon(0.01));
  }

  TEST_CASE("closed path matches the brute-force winding number voxel by voxel") {
    const auto tor = test::torus(16, 8, 1.0, 0.35);
    VoxelGridOptions o;
    o.resolution = 14;
    o.padding = 1;
    o.up = Vector3(0.2, 0.3, 1.0);  // a rotated grid
    const auto g = make_voxel_grid(tor, o);
    const auto oracle = test::brute_force_winding_labels(tor, g);
    const auto v = voxelize(tor, g);
    CHECK(test::mismatches(v.to_dense(), oracle) == 0);
    CHECK_FALSE(v.used_winding);
    const auto w = voxelize(tor, g, {InsideTest::winding});
    CHECK(w.used_winding);
    CHECK(w.spans == v.spans);
  }

  TEST_CASE("spans are sorted, maximal and counted") {
    const auto m = test::torus(32, 16);
    VoxelGridOptions o;
    o.resolution = 24;
    const auto v = voxelize(m, o);
    std::int64_t n = 0;
    for (std::size_t s = 0; s < v.spans.size(); ++s) {
      const auto& a = v.spans[s];
      CHECK(a.z_begin < a.z_end);
      n += a.size();
      if (s > 0) {
        const auto& b = v.spans[s - 1];
        const bool ordered = b.y < a.y || (b.y == a.y && (b.x < a.x || (b.x == a.x && b.z_end < a.z_begin)));
        CHECK(ordered);
      }
    }
    CHECK(n == v.occupied);
    std::int64_t m2 = 0;
    v.for_each_centre([&](const Vector3& p) { m2 += p.allFinite(); });
    CHECK(m2 == v.occupied);
  }

  TEST_CASE("overlapping components: nonzero unites, even-odd takes the symmetric difference") {
    const auto a = test::box(1.0, 1.0, 1.0);
    const auto both = test::disjoint_union(a, test::translated(a, {0.5, 0.5, 0.5}));
    VoxelGrid g;
    g.cell = 0.125;
    g.origin = Vector3::Constant(-0.0625 * 0.99);
    g.dims = {14, 14, 14};
    const auto u = voxelize(both, g, {InsideTest::closed, FillRule::nonzero});
    const auto x = voxelize(both, g, {InsideTest::closed, FillRule::even_odd});
    // Each box holds 8^3 centres, the overlap 4^3.
    CHECK(u.occupied == 2 * 512 - 64);
    CHECK(x.occupied == 2 * 512 - 2 * 64);
  }

  TEST_CASE("open mesh: clear error without the winding option") {
    const auto open = cut_top(test::icosphere(3), 0.8);
    VoxelGridOptions o;
    o.resolution = 16;
    CHECK_FALSE(faces_form_cycle(open));
    CHECK(faces_form_cycle(test::icosphere(3)));
    CHECK_FALSE(boundary_edges(open).empty());
    CHECK(boundary_edges(test::icosphere(2)).empty());
    CHECK_THROWS_AS(voxelize(open, o), InvalidMeshError);
    try {
      voxelize(open, o);
    } catch (const InvalidMeshError& e) {
      CHECK(std::string(e.what()).find("InsideTest::winding") != std::string::npos);
      CHECK(e.elements().size() == 2);
    }
    CHECK(voxelize(open, o, {InsideTest::automatic}).used_winding);
    CHECK_FALSE(voxelize(test::icosphere(2), o, {InsideTest::automatic}).used_winding);
  }

  TEST_CASE("closedness test of voxelize: every kind of unmatched edge is caught") {
    VoxelGridOptions o;
    o.resolution = 12;
    const auto base = test::icosphere(2);
    auto throws_open = [&](const EigenMesh& m) {
      CHECK_FALSE(faces_form_cycle(m));
      CHECK_THROWS_AS(voxelize(m, o), InvalidMeshError);
      CHECK(voxelize(m, o, {InsideTest::automatic}).used_winding);
    };
    // One face flipped: its three edges are traversed twice in the same direction.
    auto flipped = base;
    std::swap(flipped.F(7, 1), flipped.F(7, 2));
    throws_open(flipped);
    // One face duplicated, one face removed, two faces removed far apart.
    auto dup = base;
    dup.F.conservativeResize(dup.F.rows() + 1, 3);
    dup.F.row(dup.F.rows() - 1) = dup.F.row(3);
    throws_open(dup);
    for (int drop : {1, 2}) {
      auto cut = base;
      const Index n = num_faces(cut);
      for (int k = 0; k < drop; ++k) cut.F.row(k * (n / 2)) = cut.F.row(n - 1 - k);
      cut.F.conservativeResize(n - drop, 3);
      throws_open(cut);
    }
    // Closed: two components, and a component listed twice with opposite orientations (its
    // edges cancel; nonzero fill then sees winding 0 inside it).
    const auto two = test::disjoint_union(base, test::translated(test::icosphere(1, 0.3), {3, 0, 0}));
    CHECK(faces_form_cycle(two));
    CHECK_NOTHROW(voxelize(two, o));
    auto both = base;
    both.F.conservativeResize(2 * base.F.rows(), 3);
    for (Index f = 0; f < num_faces(base); ++f)
      both.F.row(base.F.rows() + f) << base.F(f, 0), base.F(f, 2), base.F(f, 1);
    CHECK(faces_form_cycle(both));
    CHECK(voxelize(both, o).occupied == 0);
  }

  TEST_CASE("winding path: sphere with a hole matches the brute-force winding number") {
    const auto full = test::icosphere(2);
    const auto open = cut_top(full, 0.7);
    VoxelGridOptions o;
    o.resolution = 14;
    const auto g = make_voxel_grid(full, o);
    const auto v = voxelize(open, g, {InsideTest::winding});
    CHECK(v.used_winding);
    CHECK(v.winding_evaluations > 0);
    CHECK(v.winding_evaluations < g.num_cells());
    CHECK(test::mismatches(v.to_dense(), test::brute_force_winding_labels(open, g)) == 0);
    // The hole (a cap of about 6% of the volume) is partly bridged: more than the cut sphere is filled.
    const auto c = voxelize(full, g);
    CHECK(v.occupied < c.occupied);
    CHECK(double(v.occupied) > 0.9 * double(c.occupied));
  }

  TEST_CASE("winding path: open tube and a flat patch") {
    const auto tube = test::cylinder(16, 4, 0.5, 1.0);
    VoxelGridOptions o;
    o.resolution = 11;
    o.padding = 1;
    const auto g = make_voxel_grid(tube, o);
    const auto v = voxelize(tube, g, {InsideTest::winding});
    CHECK(test::mismatches(v.to_dense(), test::brute_force_winding_labels(tube, g)) == 0);
    const auto patch = test::grid(4, 4);
    o.resolution = 12;  // even: no voxel centre lies on the patch's plane (|w| = 1/2 there)
    const auto p = voxelize(patch, o, {InsideTest::winding});
    CHECK(p.occupied == 0);  // a flat patch has |w| <= 1/2 everywhere off the patch
  }

  TEST_CASE("strict closedness from the adjacency") {
    const auto s = test::icosphere(1);
    CHECK(is_closed_manifold(s, build_adjacency(s)));
    const auto open = cut_top(s, 0.5);
    CHECK_FALSE(is_closed_manifold(open, build_adjacency(open)));
    auto flipped = s;
    std::swap(flipped.F(0, 1), flipped.F(0, 2));
    CHECK_FALSE(is_closed_manifold(flipped, build_adjacency(flipped)));
    CHECK_FALSE(faces_form_cycle(flipped, FillRule::nonzero));
    CHECK(faces_form_cycle(flipped, FillRule::even_odd));
  }

  TEST_CASE("bad input gives clear errors") {
    EigenMesh empty;
    CHECK_THROWS_AS(voxelize(empty, VoxelGridOptions{}), InvalidMeshError);
    auto nan = test::tetrahedron();
    nan.V(1, 2) = std::nan("");
    CHECK_THROWS_AS(voxelize(nan, VoxelGridOptions{}), InvalidMeshError);
    VoxelGridOptions o;
    o.resolution = 0;
    CHECK_THROWS_AS(voxelize(test::tetrahedron(), o), InvalidArgument);
    o = {};
    o.placement = GridPlacement::fixed_cell;
    o.cell_size = 1e-9;
    CHECK_THROWS_AS(voxelize(test::tetrahedron(), o), ResourceError);
    o.cell_size = -1;
    CHECK_THROWS_AS(voxelize(test::tetrahedron(), o), InvalidArgument);
    VoxelGrid g;
    g.cell = 0;
    g.dims = {4, 4, 4};
    CHECK_THROWS_AS(voxelize(test::tetrahedron(), g), InvalidArgument);
  }

  TEST_CASE("closed CGAL meshes: voxel volume converges to the exact volume") {
    for (const char* name : {"meshes/elephant.off", "meshes/sphere.off", "meshes/double-torus-example.off",
                             "meshes/cube.off", "meshes/knot1.off"}) {
      CAPTURE(name);
      const EigenMesh m = read_mesh(test::cgal_mesh(name));
      REQUIRE(faces_form_cycle(m));
      const double exact = std::abs(mesh_volume(m));
      double prev = infinity;
      for (Index n : {24, 48, 96}) {
        VoxelGridOptions o;
        o.resolution = n;
        const auto v = voxelize(m, o);
        const double err = std::abs(v.volume() - exact) / exact;
        CAPTURE(n);
        CHECK(err < prev * 1.05 + 1e-3);
        prev = err;
      }
      CHECK(prev < 0.02);
    }
  }

  TEST_CASE("a CGAL mesh with holes: only the winding path accepts it") {
    const EigenMesh m = read_mesh(test::cgal_mesh("meshes/elephant-with-holes.off"));
    const EigenMesh full = read_mesh(test::cgal_mesh("meshes/elephant.off"));
    VoxelGridOptions o;
    o.resolution = 12;
    CHECK_THROWS_AS(voxelize(m, o), InvalidMeshError);
    const auto g = make_voxel_grid(full, o);
    const auto w = voxelize(m, g, {InsideTest::winding});
    const auto c = voxelize(full, g);
    CHECK(w.used_winding);
    // Same animal: the holes are bridged by the winding number.
    CHECK(double(w.occupied) == doctest::Approx(double(c.occupied)).epsilon(0.2));
  }
}

// The winding path (detail/open_mesh_winding.hpp): its column solver against brute force (exact
// w_S of every mesh triangle at every voxel centre, |w| > 1/2), and the bounds it rests on against
// exact values.

namespace open_winding_test {

EigenMesh keep_faces(const EigenMesh& m, const std::vector<Index>& keep) {
  EigenMesh out;
  out.V = m.V;
  out.F.resize(static_cast<Eigen::Index>(keep.size()), 3);
  for (std::size_t i = 0; i < keep.size(); ++i) out.F.row(static_cast<Eigen::Index>(i)) = m.F.row(keep[i]);
  return out;
}

// Sphere with round holes around the given directions (faces whose centroid is within `angle`).
EigenMesh holes_in_sphere(const EigenMesh& s, const std::vector<Vector3>& dirs, double angle) {
  std::vector<Index> keep;
  for (Index f = 0; f < num_faces(s); ++f) {
    const Vector3 c =
        (Vector3(s.V.row(s.F(f, 0))) + Vector3(s.V.row(s.F(f, 1))) + Vector3(s.V.row(s.F(f, 2))))
            .normalized();
    bool cut = false;
    for (const Vector3& d : dirs) cut = cut || c.dot(d.normalized()) > std::cos(angle);
    if (!cut) keep.push_back(f);
  }
  return keep_faces(s, keep);
}

void check_against_reference(const EigenMesh& m, const VoxelGrid& g) {
  const auto v = voxelize(m, g, {InsideTest::winding});
  CHECK(v.used_winding);
  CHECK(test::mismatches(v.to_dense(), test::brute_force_winding_labels(m, g)) == 0);
  // Every centre decided, most of them without an evaluation.
  CHECK(v.winding_evaluations <= g.num_cells());
  CHECK(v.winding_reference_evaluations <= v.winding_evaluations);
}

/// The caps of `s` as voxelize builds them (a cone from each loop's mean), one component per
/// group: hole_of(edge) names the group (0 .. holes-1) of each boundary edge.
template <class HoleOf>
detail::CapWinding caps_by_hole(const EigenMesh& s, const std::vector<BoundaryEdge>& be, std::size_t holes,
                                HoleOf hole_of, bool shuffle_edges = false) {
  std::vector<detail::WindingCap> caps;
  std::vector<std::pair<Vector3, Vector3>> edges;
  std::vector<Index> mult;
  std::vector<std::size_t> offset{0};
  std::vector<Vector3> apex;
  std::vector<double> radius, area;
  for (std::size_t hole = 0; hole < holes; ++hole) {
    std::vector<BoundaryEdge> mine;
    for (const auto& e : be)
      if (hole_of(e) == hole) mine.push_back(e);
    REQUIRE_FALSE(mine.empty());
    Vector3 c = Vector3::Zero();
    for (const auto& e : mine) c += Vector3(s.V.row(e.from));
    c /= double(mine.size());
    double r = 0, a = 0;
    for (const auto& e : mine) {
      const Vector3 u = s.V.row(e.from), v = s.V.row(e.to);
      caps.push_back({c, v, u, e.multiplicity});
      edges.emplace_back(u, v);
      mult.push_back(e.multiplicity);
      r = std::max(r, (u - c).norm());
      a += 0.5 * (v - c).cross(u - c).norm();
    }
    offset.push_back(caps.size());
    apex.push_back(c);
    radius.push_back(r);
    area.push_back(a);
  }
  // Edges listed in another order than the caps within the first hole (the fused value and
  // gradient kernel then does not apply: the separate ones must give the same).
  if (shuffle_edges && offset[1] >= 2) {
    std::swap(edges[0], edges[1]);
    std::swap(mult[0], mult[1]);
  }
  return detail::CapWinding(caps, offset, apex, radius, area, edges, mult);
}

}  // namespace open_winding_test

using open_winding_test::caps_by_hole;
using open_winding_test::check_against_reference;
using open_winding_test::holes_in_sphere;
using open_winding_test::keep_faces;

TEST_SUITE("voxel") {
  TEST_CASE("winding path, column solver: spheres with one and several holes match brute force") {
    const auto s = test::icosphere(2);
    VoxelGridOptions o;
    o.resolution = 20;
    o.padding = 1;
    const auto g = make_voxel_grid(s, o);
    check_against_reference(holes_in_sphere(s, {{0, 0, 1}}, 0.6), g);
    check_against_reference(holes_in_sphere(s, {{0, 0, 1}, {1, 0, 0}, {0, -1, -1}}, 0.5), g);
    // Half a sphere: one hole as large as the sphere (its cap is the equator disk).
    check_against_reference(holes_in_sphere(s, {{0.1, 0.2, 1}}, std::numbers::pi / 2), g);
    // A rotated grid.
    o.up = Vector3(0.3, -0.2, 1.0);
    check_against_reference(holes_in_sphere(s, {{0, 0, 1}, {0, 1, 0}}, 0.7), make_voxel_grid(s, o));
    // A grid whose sides differ and are not multiples of the box pass's slabs and boxes (8).
    VoxelGrid h;
    h.cell = 0.11;
    h.origin = Vector3(-0.8, -1.25, -1.0);
    h.dims = {15, 23, 19};
    const auto three = holes_in_sphere(s, {{0, 0, 1}, {1, 0, 0}, {0, -1, -1}}, 0.5);
    check_against_reference(three, h);
    CHECK(voxelize(three, h, {InsideTest::winding}).winding_box_evaluations > 0);
  }

  TEST_CASE("winding path, column solver: cube missing a face, open cylinder, CGAL meshes with holes") {
    const auto box = test::box(1.0, 1.0, 1.0);
    // Drop the two triangles of one face (the faces whose vertices all have x = max).
    std::vector<Index> keep;
    const double xmax = box.V.col(0).maxCoeff();
    for (Index f = 0; f < num_faces(box); ++f) {
      bool on = true;
      for (int c = 0; c < 3; ++c) on = on && box.V(box.F(f, c), 0) == xmax;
      if (!on) keep.push_back(f);
    }
    REQUIRE(keep.size() + 2 == static_cast<std::size_t>(num_faces(box)));
    const auto open_box = keep_faces(box, keep);
    VoxelGridOptions o;
    o.resolution = 17;
    o.padding = 2;
    // Tilted grid: no voxel centre on the missing face's plane, where w = 1/2 exactly.
    o.up = Vector3(0.1, 0.05, 1.0);
    check_against_reference(open_box, make_voxel_grid(open_box, o));
    const auto tube = test::cylinder(24, 6, 0.5, 1.5);
    o.resolution = 18;
    check_against_reference(tube, make_voxel_grid(tube, o));
    o = {};
    o.resolution = 16;
    const EigenMesh dt = read_mesh(test::cgal_mesh("meshes/double-torus-3-holes.off"));
    check_against_reference(dt, make_voxel_grid(dt, o));
    o.resolution = 12;
    const EigenMesh el = read_mesh(test::cgal_mesh("meshes/elephant-with-holes.off"));
    check_against_reference(el, make_voxel_grid(el, o));
  }

  TEST_CASE("winding path: far fewer evaluations than zone centres") {
    const auto s = holes_in_sphere(test::icosphere(3), {{0, 0, 1}, {1, 0, 0}}, 0.5);
    VoxelGridOptions o;
    o.resolution = 40;
    const auto v = voxelize(s, o, {InsideTest::winding});
    CHECK(v.winding_evaluations > 0);
    CHECK(v.winding_evaluations * 4 < std::int64_t(40) * 40 * 40);
    // The volume is that of the sphere (two holes of ~6% area each are bridged), within 10%.
    CHECK(v.volume() == doctest::Approx(4.0 / 3.0 * std::numbers::pi).epsilon(0.1));
  }

  TEST_CASE("cap bounds: estimate, |w_D| bound and gradient bound hold against exact values") {
    // Caps of a sphere with two holes, built as voxelize builds them (cone from the loop mean).
    // icosphere(3): holes of more than 24 edges, so the piece trees of large caps are exercised.
    const auto s = holes_in_sphere(test::icosphere(3), {{0, 0, 1}, {1, 1, 0}}, 0.6);
    const auto be = boundary_edges(s);
    REQUIRE_FALSE(be.empty());
    // One component per hole: group by the hole direction of the edge.
    const detail::CapWinding cw = caps_by_hole(
        s, be, 2, [&](const BoundaryEdge& e) -> std::size_t { return s.V(e.from, 2) > 0.3 ? 0 : 1; });
    auto wd = [&](const Vector3& p) { return cw.component_winding(0, p) + cw.component_winding(1, p); };
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-3.0, 3.0);
    int far_estimates = 0;
    for (int t = 0; t < 400; ++t) {
      const Vector3 p(U(rng), U(rng), U(rng));
      const double exact = wd(p);
      for (double tol : {1e-4, 1e-2, 1.0}) {
        const auto e = cw.estimate(p, tol);
        CHECK(std::abs(e.value - exact) <= e.error + 1e-12);
        far_estimates += e.error > 0;
      }
      const double zb = p.z() + std::abs(U(rng)) / 3;
      const double B = cw.value_bound(p.x(), p.y(), p.z(), zb);
      for (double z = p.z(); z <= zb; z += (zb - p.z()) / 8 + 1e-9)
        CHECK(std::abs(wd(Vector3(p.x(), p.y(), z))) <= B + 1e-12);
      // |dw/dz| <= G on the segment: central differences at 9 points (w_D is smooth off the caps;
      // a difference across a cap shows as a jump of ~1, far above any bound, and is skipped).
      const double G = cw.gradient_bound(p.x(), p.y(), p.z(), zb);
      const double h = 1e-5;
      for (double z = p.z(); z <= zb; z += (zb - p.z()) / 8 + 1e-9) {
        const double d = (wd(Vector3(p.x(), p.y(), z + h)) - wd(Vector3(p.x(), p.y(), z - h))) / (2 * h);
        if (std::abs(d) * 2 * h < 0.5) CHECK(std::abs(d) <= G * (1 + 1e-4) + 1e-6);
      }
    }
    CHECK(far_estimates > 100);  // the dipole / bound branches were exercised
    // The segment-to-segment distance against sampling.
    for (int t = 0; t < 200; ++t) {
      const Vector3 u(U(rng), U(rng), U(rng)), v(U(rng), U(rng), U(rng));
      const double x = U(rng), y = U(rng), za = U(rng), zb = za + std::abs(U(rng));
      const double d2 = detail::segment_column_distance2(u, v, x, y, za, zb);
      double best = 1e300;
      for (int a = 0; a <= 400; ++a) {
        const Vector3 q = u + (v - u) * (a / 400.0);
        const double z = std::clamp(q.z(), za, zb);
        best = std::min(best, (q - Vector3(x, y, z)).squaredNorm());
      }
      CHECK(d2 <= best + 1e-12);
      CHECK(d2 >= best - 0.05 * std::sqrt(best) - 1e-3);
    }
  }

  TEST_CASE("cap bounds: seven holes, estimate (far, near, exact) and |w_D| bound against exact values") {
    // Sphere with 7 holes, points near and far (the dipole / area branches of far caps), and the
    // vectorised exact sum (tolerance 0) against the plain one.
    const std::vector<Vector3> dirs{{0, 0, 1},  {1, 0, 0},  {0, 1, 0}, {-1, 0, 0},
                                    {0, -1, 0}, {0, 0, -1}, {1, 1, 1}};
    const auto s = holes_in_sphere(test::icosphere(2), dirs, 0.35);
    const auto be = boundary_edges(s);
    REQUIRE_FALSE(be.empty());
    // An edge belongs to the hole whose direction is nearest to its first vertex.
    auto hole_of = [&](const BoundaryEdge& e) {
      const Vector3 u = Vector3(s.V.row(e.from)).normalized();
      std::size_t best = 0;
      for (std::size_t h = 1; h < dirs.size(); ++h)
        if (u.dot(dirs[h].normalized()) > u.dot(dirs[best].normalized())) best = h;
      return best;
    };
    const detail::CapWinding cw = caps_by_hole(s, be, dirs.size(), hole_of);
    const detail::CapWinding shuffled = caps_by_hole(s, be, dirs.size(), hole_of, true);
    REQUIRE(cw.num_components() == dirs.size());
    auto wd = [&](const Vector3& p) {
      double w = 0;
      for (std::size_t q = 0; q < cw.num_components(); ++q) w += cw.component_winding(q, p);
      return w;
    };
    std::mt19937 rng(11);
    int approximated = 0;
    for (double range : {1.5, 4.0, 12.0}) {
      std::uniform_real_distribution<double> U(-range, range);
      for (int t = 0; t < 150; ++t) {
        const Vector3 p(U(rng), U(rng), U(rng));
        const double exact = wd(p);
        for (double tol : {1e-4, 1e-2, 1.0}) {
          const auto e = cw.estimate(p, tol);
          CHECK(std::abs(e.value - exact) <= e.error + 1e-12);
          approximated += e.error > 1e-9;
        }
        CHECK(std::abs(cw.estimate(p, 0.0).value - exact) <= 1e-11);
        const double zb = p.z() + std::abs(U(rng)) / 3;
        const double B = cw.value_bound(p.x(), p.y(), p.z(), zb);
        for (double z = p.z(); z <= zb; z += (zb - p.z()) / 8 + 1e-9)
          CHECK(std::abs(wd(Vector3(p.x(), p.y(), z))) <= B + 1e-12);
      }
    }
    CHECK(approximated > 100);
    // What the box pass rests on: in a ball that meets no cap, w_D(p) lies within e + e_g |d| +
    // H |d|^2 / 2 of w_D(c) + grad . d (d = p - c), and |w_D| <= value_bound_ball there; the
    // gradient (exact near, dipoles far) against central differences.
    std::uniform_real_distribution<double> U(-2.5, 2.5), R(0.05, 0.8), S(-1.0, 1.0);
    int balls = 0, near_edges = 0;
    for (int t = 0; t < 300; ++t) {
      const Vector3 c(U(rng), U(rng), U(rng));
      const double rho = R(rng);
      double eg = 0;
      const Vector3 g = cw.gradient(c, 1e-3, eg);
      if (!std::isfinite(eg)) {
        ++near_edges;
        continue;
      }
      const double h = 1e-6;
      for (int a = 0; a < 3; ++a) {
        Vector3 e = Vector3::Zero();
        e[a] = h;
        const double fd = (wd(c + e) - wd(c - e)) / (2 * h);
        if (std::abs(fd) * 2 * h < 0.5) CHECK(std::abs(fd - g[a]) <= eg + 1e-5 * (1 + std::abs(fd)));
      }
      double eg0 = 0;
      const Vector3 g0 = cw.gradient(c, 0.0, eg0);
      CHECK((g0 - g).norm() <= eg + eg0);
      // The fused value and gradient against the exact ones.
      detail::CapWinding::Estimate ev{0, 0};
      Vector3 gv;
      double egv = 0;
      REQUIRE(cw.estimate_with_gradient(c, 5e-3, 1e-3, ev, gv, egv));
      CHECK(std::abs(ev.value - wd(c)) <= ev.error + 1e-12);
      CHECK((gv - g0).norm() <= egv + eg0);
      REQUIRE(shuffled.estimate_with_gradient(c, 5e-3, 1e-3, ev, gv, egv));
      CHECK(std::abs(ev.value - wd(c)) <= ev.error + 1e-12);
      CHECK((gv - g0).norm() <= egv + eg0);
      if (cw.ball_meets_caps(c, rho)) continue;
      ++balls;
      const auto est = cw.estimate(c, 5e-3);
      const double H = cw.hessian_bound_ball(c, rho), B = cw.value_bound_ball(c, rho);
      for (int k = 0; k < 10; ++k) {
        Vector3 d(S(rng), S(rng), S(rng));
        d *= rho * std::abs(S(rng)) / d.norm();
        const double w = wd(c + d), r = d.norm();
        CHECK(std::abs(w - est.value - g.dot(d)) <= est.error + eg * r + 0.5 * H * r * r + 1e-12);
        CHECK(std::abs(w) <= B + 1e-12);
      }
    }
    CHECK(balls > 100);
    // Far away the bound is small and the whole cluster is taken at once: still >= |w_D|.
    const Vector3 far(30.0, -20.0, 10.0);
    CHECK(cw.value_bound(far.x(), far.y(), far.z(), far.z() + 1.0) < 0.01);
    CHECK(std::abs(wd(far)) <= cw.value_bound(far.x(), far.y(), far.z(), far.z() + 1.0));
  }
}
