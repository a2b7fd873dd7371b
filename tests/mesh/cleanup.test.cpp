// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/io/read_mesh.hpp>
#include <descry/mesh/cleanup.hpp>
#include <descry/mesh/measures.hpp>
#include <descry/mesh/validate.hpp>
#include <random>

#include "support/meshes.hpp"

using namespace descry;

namespace {
/// "Triangle soup": every face gets its own three vertex copies, as an STL file stores them.
EigenMesh soup(const EigenMesh& m, double jitter = 0.0, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  EigenMesh s;
  s.V.resize(3 * m.F.rows(), 3);
  s.F.resize(m.F.rows(), 3);
  for (Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      s.V.row(3 * f + k) = m.V.row(m.F(f, k)) + Eigen::RowVector3d(u(rng), u(rng), u(rng));
      s.F(f, k) = 3 * f + k;
    }
  return s;
}
}  // namespace

TEST_SUITE("mesh") {
  TEST_CASE("weld: an exact triangle soup becomes the original indexed mesh") {
    const EigenMesh m = test::torus(10, 6);
    const EigenMesh s = soup(m);
    CHECK(validate(s).components.size() == 60 * 2);
    const CleanupResult w = weld_vertices(s);
    CHECK(w.mesh.V.rows() == m.V.rows());
    CHECK(w.mesh.F.rows() == m.F.rows());
    CHECK(w.removed_vertices == 3 * m.F.rows() - m.V.rows());
    const auto r = validate(w.mesh);
    CHECK(r.clean());
    CHECK(r.genus == 1);
    // vertex_map sends every soup corner to a vertex at the same position.
    for (Index v = 0; v < s.V.rows(); ++v) CHECK(w.mesh.V.row(w.vertex_map[v]) == s.V.row(v));
  }
  TEST_CASE("weld with tolerance: jittered soup, jitter below tolerance below edge length") {
    const EigenMesh m = test::icosphere(2);  // shortest edge ~0.27
    const EigenMesh s = soup(m, 1e-7);
    CHECK(weld_vertices(s).mesh.V.rows() == s.V.rows());  // exact welding finds nothing
    const CleanupResult w = weld_vertices(s, {.tolerance = 1e-5});
    CHECK(w.mesh.V.rows() == m.V.rows());
    const auto r = validate(w.mesh);
    CHECK(r.closed);
    CHECK(r.manifold);
    CHECK(r.euler_characteristic == 2);
    CHECK_THROWS_AS(weld_vertices(s, {.tolerance = -1}), InvalidArgument);
  }
  TEST_CASE("weld with tolerance equals the brute-force greedy rule (grid cells are invisible)") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    EigenMesh pts;
    pts.V.resize(400, 3);
    for (Index v = 0; v < 400; ++v) pts.V.row(v) << u(rng), u(rng), u(rng);
    pts.V.bottomRows(100) = pts.V.topRows(100).array() + 0.01;  // near duplicates, distance 0.0173
    pts.F.resize(0, 3);
    for (const double tol : {0.02, 0.15, 0.4}) {
      CAPTURE(tol);
      const CleanupResult w = weld_vertices(pts, {.tolerance = tol});
      // Brute force: each vertex joins the nearest earlier kept vertex within tol.
      std::vector<Index> kept, rep(400);
      for (Index v = 0; v < 400; ++v) {
        Index found = -1;
        double best = tol * tol;
        for (const Index k : kept) {
          const double d2 = (pts.V.row(k) - pts.V.row(v)).squaredNorm();
          if (d2 <= best && (found < 0 || d2 < best)) {
            best = d2;
            found = k;
          }
        }
        if (found < 0) kept.push_back(v);
        rep[v] = found < 0 ? v : found;
      }
      CHECK(w.mesh.V.rows() == static_cast<Index>(kept.size()));
      for (Index v = 0; v < 400; ++v) CHECK(w.mesh.V.row(w.vertex_map[v]) == pts.V.row(rep[v]));
    }
  }
  TEST_CASE("drop degenerate and duplicate faces, remove unreferenced vertices") {
    EigenMesh m = test::box();
    m.V.conservativeResize(10, 3);
    m.V.row(8) << 0.5, 0, 0;  // on the edge (0,0,0)-(1,0,0): a zero-area face
    m.V.row(9) << 7, 7, 7;    // unreferenced
    m.F.conservativeResize(15, 3);
    m.F.row(12) << 0, 0, 1;
    m.F.row(13) << 0, 8, 1;
    m.F.row(14) << m.F(5, 2), m.F(5, 1), m.F(5, 0);  // a flipped duplicate of face 5
    const CleanupResult d = drop_degenerate_faces(m);
    CHECK(d.removed_faces == 2);
    CHECK(d.mesh.F.rows() == 13);
    const CleanupResult u = drop_duplicate_faces(d.mesh);
    CHECK(u.face_map.size() == 12);
    CHECK(u.removed_faces == 1);
    const CleanupResult c = remove_unreferenced_vertices(u.mesh);
    CHECK(c.mesh.V.rows() == 8);
    CHECK(c.vertex_map[8] == -1);
    CHECK(c.vertex_map[9] == -1);
    CHECK(validate(c.mesh).clean());
    // clean_mesh does all of it with composed maps.
    const CleanupResult all = clean_mesh(m);
    CHECK(all.mesh.V.rows() == 8);
    CHECK(all.mesh.F.rows() == 12);
    CHECK(all.removed_faces == 3);
    CHECK(all.removed_vertices == 2);
    for (std::size_t j = 0; j < all.face_map.size(); ++j)
      CHECK(all.face_map[j] < 12);  // the originals survive
    CHECK(signed_volume(all.mesh) == doctest::Approx(1.0));
  }
  TEST_CASE("keep the largest component by area or by face count") {
    // A big coarse box (12 faces, area 6 * 4) and a small fine sphere (80 faces, area ~ 0.12).
    EigenMesh a = test::box(2, 2, 2), b = test::icosphere(1, 0.1);
    b.V.rowwise() += Eigen::RowVector3d(5, 5, 5);
    EigenMesh m;
    m.V.resize(a.V.rows() + b.V.rows(), 3);
    m.V << a.V, b.V;
    m.F.resize(a.F.rows() + b.F.rows(), 3);
    m.F << a.F, (b.F.array() + static_cast<Index>(a.V.rows())).matrix();
    const CleanupResult by_area = keep_largest_component(m);
    CHECK(by_area.mesh.F.rows() == 12);
    CHECK(by_area.mesh.V.rows() == 8);
    CHECK(surface_area(by_area.mesh) == doctest::Approx(24.0));
    const CleanupResult by_count = keep_largest_component(m, ComponentMeasure::face_count);
    CHECK(by_count.mesh.F.rows() == 80);
    CHECK(by_count.mesh.V.rows() == 42);
    CHECK(by_count.vertex_map[0] == -1);
    CHECK(by_count.vertex_map[8] == 0);
    CHECK(by_count.face_map.front() == 12);
    const auto cgal = keep_largest_component(read_mesh(test::cgal_mesh("meshes/blobby_3cc.off")));
    CHECK(validate(cgal.mesh).components.size() == 1);
  }
  TEST_CASE("clean-up refuses NaN and out-of-range input") {
    EigenMesh m = test::tetrahedron();
    m.V(1, 1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(weld_vertices(m), InvalidMeshError);
    m = test::tetrahedron();
    m.F(0, 0) = 4;
    CHECK_THROWS_AS(clean_mesh(m), InvalidMeshError);
  }
}
