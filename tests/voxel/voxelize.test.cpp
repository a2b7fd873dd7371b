// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

#include <descry/voxel/voxelize.hpp>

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

EigenMesh translated(EigenMesh m, const Vector3& t) {
  m.V.rowwise() += t.transpose();
  return m;
}

EigenMesh merged(const EigenMesh& a, const EigenMesh& b) {
  EigenMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.F.resize(a.F.rows() + b.F.rows(), 3);
  m.F << a.F, (b.F.array() + static_cast<Index>(a.V.rows())).matrix();
  return m;
}

}  // namespace

TEST_SUITE("voxel") {
  TEST_CASE("grid placement: bounding cube and fixed cell") {
    const auto m = test::box(2.0, 1.0, 0.5);
    VoxelGridOptions o;
    o.resolution = 10;
    auto g = make_voxel_grid(m, o);
    CHECK(g.dims == std::array<Index, 3>{10, 10, 10});
    CHECK(g.cell == doctest::Approx(0.2));
    CHECK(g.origin.x() == doctest::Approx(0.0));
    CHECK(g.origin.y() == doctest::Approx(-0.5));  // centred on the box
    o.padding = 2;
    g = make_voxel_grid(m, o);
    CHECK(g.cell == doctest::Approx(2.0 / 6));
    o.placement = GridPlacement::fixed_cell;
    o.cell_size = 0.1;
    o.padding = 1;
    g = make_voxel_grid(m, o);
    CHECK(g.dims == std::array<Index, 3>{22, 12, 7});
    CHECK(g.origin.x() == doctest::Approx(-0.1));
  }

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
    auto block = merged(merged(m, translated(m, {1, 0, 0})), merged(translated(m, {0, 1, 0}), translated(m, {1, 1, 0})));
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
    const auto both = merged(a, translated(a, {0.5, 0.5, 0.5}));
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
    const auto two = merged(base, translated(test::icosphere(1, 0.3), {3, 0, 0}));
    CHECK(faces_form_cycle(two));
    CHECK_NOTHROW(voxelize(two, o));
    auto both = base;
    both.F.conservativeResize(2 * base.F.rows(), 3);
    for (Index f = 0; f < num_faces(base); ++f) both.F.row(base.F.rows() + f) << base.F(f, 0), base.F(f, 2), base.F(f, 1);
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
}
