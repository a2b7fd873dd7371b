// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include <descry/geodesic/dijkstra.hpp>

#include "support/meshes.hpp"

using namespace descry;

namespace {

// Two tetrahedra 10 m apart: two connected components.
EigenMesh two_tetrahedra() {
  const EigenMesh t = test::tetrahedron();
  EigenMesh m;
  m.V.resize(8, 3);
  m.F.resize(8, 3);
  m.V.topRows(4) = t.V;
  m.V.bottomRows(4) = t.V.rowwise() + Eigen::RowVector3d(10, 0, 0);
  m.F.topRows(4) = t.F;
  m.F.bottomRows(4) = t.F.array() + 4;
  return m;
}

// Reference: Bellman-Ford style relaxation to a fixed point, O(V E), on the raw face edges.
VertexField brute_force(const EigenMesh& m, Index s) {
  VertexField d = VertexField::Constant(m.V.rows(), infinity);
  d[s] = 0;
  for (bool changed = true; changed;) {
    changed = false;
    for (Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) {
        const Index a = m.F(f, k), b = m.F(f, (k + 1) % 3);
        const double w = (m.V.row(a) - m.V.row(b)).norm();
        if (d[a] + w < d[b]) d[b] = d[a] + w, changed = true;
        if (d[b] + w < d[a]) d[a] = d[b] + w, changed = true;
      }
  }
  return d;
}

Eigen::Matrix3d rotation(double a, double b, double c) {
  return (Eigen::AngleAxisd(a, Vector3::UnitZ()) * Eigen::AngleAxisd(b, Vector3::UnitY()) *
          Eigen::AngleAxisd(c, Vector3::UnitX()))
      .toRotationMatrix();
}

}  // namespace

TEST_SUITE("geodesic") {
  TEST_CASE("dijkstra on a grid equals the closed-form edge-graph metric, within the metrication bound") {
    // Unit-spaced 12 x 9 grid (cells 0.5 m): edges along x, y and the (+1,+1) diagonal, so the graph
    // distance over (dx, dy) cells is h(||dx|-|dy|| + sqrt2 min(|dx|,|dy|)) when dx, dy have the
    // same sign and h(|dx|+|dy|) otherwise. Ratio to Euclidean: 1 <= r <= sqrt 2 (45 degrees
    // across the diagonals), sqrt(4 - 2 sqrt2) = 1.0824 in the diagonals' quadrants.
    const int nx = 12, ny = 9;
    const double h = 0.5;
    const auto m = test::grid(nx, ny, nx * h, ny * h);
    const DijkstraGeodesics dj(m);
    CHECK(dj.num_vertices() == (nx + 1) * (ny + 1));
    CHECK(dj.num_edges() == nx * (ny + 1) + (nx + 1) * ny + nx * ny);
    const int si = 5, sj = 4;
    const std::array<Index, 1> src{sj * (nx + 1) + si};
    const VertexField d = dj.distance(src);
    double worst = 0;
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const int dx = i - si, dy = j - sj;
        const double expect = (dx >= 0) == (dy >= 0) || dx == 0 || dy == 0
                                  ? h * (std::abs(std::abs(dx) - std::abs(dy)) +
                                         std::sqrt(2.0) * std::min(std::abs(dx), std::abs(dy)))
                                  : h * (std::abs(dx) + std::abs(dy));
        const double v = d[j * (nx + 1) + i];
        CHECK(v == doctest::Approx(expect).epsilon(1e-12));
        const double euclid = h * std::hypot(dx, dy);
        CHECK(v >= euclid * (1 - 1e-12));
        CHECK(v <= std::sqrt(2.0) * euclid * (1 + 1e-12));
        if (euclid > 0) worst = std::max(worst, v / euclid);
      }
    CHECK(worst == doctest::Approx(std::sqrt(2.0)));  // attained on the anti-diagonal
  }

  TEST_CASE("dijkstra equals brute-force relaxation; heaps and vertex order give identical values") {
    const auto m = test::icosphere(2);
    DijkstraOptions lazy;
    lazy.heap = DijkstraHeap::lazy_binary;
    DijkstraOptions plain;
    plain.reorder_vertices = false;
    DijkstraOptions radix;
    radix.heap = DijkstraHeap::radix;
    DijkstraOptions dk;
    dk.heap = DijkstraHeap::quaternary_decrease_key;
    const DijkstraGeodesics a(m), b(m, lazy), c(m, plain), r(m, radix), q(m, dk);
    for (Index s : {0, 17, 161}) {
      const std::array<Index, 1> src{s};
      const VertexField ref = brute_force(m, s);
      const VertexField da = a.distance(src), db = b.distance(src), dc = c.distance(src);
      CHECK((da - ref).cwiseAbs().maxCoeff() < 1e-12);
      CHECK(da == db);
      CHECK(da == dc);
      CHECK(da == r.distance(src));
      CHECK(da == q.distance(src));
      CHECK(q.distance(src, 0.7) == a.distance(src, 0.7));
      CHECK(q.shortest_path_tree(src).distance == da);
      CHECK(r.distance(src, 0.7) == a.distance(src, 0.7));
      CHECK(r.shortest_path_tree(src).distance == da);
      CHECK(b.distance(src, 0.7) == a.distance(src, 0.7));
    }
  }

  TEST_CASE("dijkstra symmetry and triangle inequality on samples") {
    const auto m = test::torus(24, 12);
    const DijkstraGeodesics dj(m);
    const Index nv = dj.num_vertices();
    std::mt19937 rng(7);
    std::uniform_int_distribution<Index> pick(0, nv - 1);
    std::vector<Index> samples(12);
    for (auto& s : samples) s = pick(rng);
    std::vector<VertexField> rows;
    for (Index s : samples) rows.push_back(dj.distance(std::array<Index, 1>{s}));
    for (std::size_t i = 0; i < samples.size(); ++i)
      for (std::size_t j = 0; j < samples.size(); ++j) {
        // Equal as real numbers; in floating point the two sums run in opposite orders, so they
        // may differ in the last bits only.
        CHECK(rows[i][samples[j]] == doctest::Approx(rows[j][samples[i]]).epsilon(1e-14));
        for (std::size_t k = 0; k < samples.size(); ++k)
          CHECK(rows[i][samples[k]] <= rows[i][samples[j]] + rows[j][samples[k]] + 1e-12);
      }
  }

  TEST_CASE("multi-source distance is exactly the elementwise minimum of single sources") {
    const auto m = test::icosphere(3);
    const DijkstraGeodesics dj(m);
    const std::array<Index, 3> src{3, 200, 555};
    VertexField expect = VertexField::Constant(dj.num_vertices(), infinity);
    for (Index s : src) expect = expect.cwiseMin(dj.distance(std::array<Index, 1>{s}));
    const VertexField d = dj.distance(src);
    CHECK(d == expect);
    for (Index s : src) CHECK(d[s] == 0.0);
    // a repeated source changes nothing
    const std::array<Index, 4> rep{3, 200, 555, 200};
    CHECK(dj.distance(rep) == expect);
  }

  TEST_CASE("radius stop: identical values inside, +inf outside") {
    const auto m = test::icosphere(3);
    const DijkstraGeodesics dj(m);
    const std::array<Index, 1> src{10};
    const VertexField full = dj.distance(src);
    for (double r : {0.0, 0.3, 1.0, 10.0}) {
      const VertexField d = dj.distance(src, r);
      for (Index v = 0; v < dj.num_vertices(); ++v) {
        if (full[v] <= r)
          CHECK(d[v] == full[v]);
        else
          CHECK(std::isinf(d[v]));
      }
    }
    CHECK_THROWS_AS(dj.distance(src, -1.0), InvalidArgument);
    CHECK_THROWS_AS(dj.distance(src, std::nan("")), InvalidArgument);
  }

  TEST_CASE("disconnected mesh: other component is +inf and the query returns") {
    const auto m = two_tetrahedra();
    const DijkstraGeodesics dj(m);
    const VertexField d = dj.distance(std::array<Index, 1>{1});
    for (Index v = 0; v < 4; ++v) CHECK(std::isfinite(d[v]));
    for (Index v = 4; v < 8; ++v) CHECK(std::isinf(d[v]));
    // an unreferenced vertex is its own component
    EigenMesh lone = test::tetrahedron();
    lone.V.conservativeResize(5, 3);
    lone.V.row(4) << 5, 5, 5;
    const VertexField e = DijkstraGeodesics(lone).distance(std::array<Index, 1>{0});
    CHECK(std::isinf(e[4]));
    CHECK(DijkstraGeodesics(lone).distance(std::array<Index, 1>{4})[4] == 0.0);
  }

  TEST_CASE("invariance under rigid motion and vertex re-ordering") {
    const auto m = test::torus(20, 10);
    const Index nv = static_cast<Index>(m.V.rows());
    const std::array<Index, 2> src{0, 77};
    const VertexField d0 = DijkstraGeodesics(m).distance(src);

    EigenMesh moved = m;
    const Eigen::Matrix3d R = rotation(0.3, -1.1, 2.0);
    moved.V = (m.V * R.transpose()).rowwise() + Eigen::RowVector3d(4, -2, 7);
    CHECK((DijkstraGeodesics(moved).distance(src) - d0).cwiseAbs().maxCoeff() < 1e-12);

    // Permute the vertices: new vertex i is old perm[i].
    std::vector<Index> perm(static_cast<std::size_t>(nv));
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), std::mt19937(3));
    std::vector<Index> inv(perm.size());
    for (Index i = 0; i < nv; ++i) inv[perm[i]] = i;
    EigenMesh shuffled = m;
    for (Index i = 0; i < nv; ++i) shuffled.V.row(i) = m.V.row(perm[i]);
    for (Index f = 0; f < m.F.rows(); ++f)
      for (int k = 0; k < 3; ++k) shuffled.F(f, k) = inv[m.F(f, k)];
    const std::array<Index, 2> src2{inv[0], inv[77]};
    const VertexField d1 = DijkstraGeodesics(shuffled).distance(src2);
    for (Index i = 0; i < nv; ++i) CHECK(d1[i] == d0[perm[i]]);
  }

  TEST_CASE("shortest-path tree: paths realise the distances") {
    const auto m = test::icosphere(2);
    const DijkstraGeodesics dj(m);
    const std::array<Index, 2> src{5, 100};
    const DijkstraTree t = dj.shortest_path_tree(src);
    CHECK(t.distance == dj.distance(src));
    for (Index v = 0; v < dj.num_vertices(); v += 7) {
      const auto path = tree_path(t, v);
      REQUIRE(!path.empty());
      CHECK((path.front() == 5 || path.front() == 100));
      CHECK(path.back() == v);
      double len = 0;
      for (std::size_t i = 1; i < path.size(); ++i) len += (m.V.row(path[i]) - m.V.row(path[i - 1])).norm();
      CHECK(len == doctest::Approx(t.distance[v]).epsilon(1e-12));
    }
    CHECK(t.predecessor[5] == -1);
    // radius-limited tree: unreached vertices have no predecessor and no path
    const DijkstraTree r = dj.shortest_path_tree(src, 0.2);
    for (Index v = 0; v < dj.num_vertices(); ++v)
      if (std::isinf(r.distance[v])) {
        CHECK(r.predecessor[v] == -1);
        CHECK(tree_path(r, v).empty());
      }
    CHECK_THROWS_AS(tree_path(t, -1), InvalidArgument);
  }

  TEST_CASE("workspace reuse gives identical results; distance_into checks its size") {
    const auto m = test::icosphere(2);
    const DijkstraGeodesics dj(m);
    DijkstraGeodesics::Workspace ws;
    const VertexField a = dj.distance(std::array<Index, 1>{1}, 0.5, ws);
    const VertexField b = dj.distance(std::array<Index, 1>{2}, infinity, ws);
    CHECK(a == dj.distance(std::array<Index, 1>{1}, 0.5));
    CHECK(b == dj.distance(std::array<Index, 1>{2}));
    std::vector<double> out(3);
    CHECK_THROWS_AS(dj.distance_into(std::array<Index, 1>{1}, infinity, ws, out), InvalidArgument);
  }

  TEST_CASE("bad sources and bad meshes throw") {
    const auto m = test::tetrahedron();
    const DijkstraGeodesics dj(m);
    CHECK_THROWS_AS(dj.distance(std::span<const Index>{}), InvalidArgument);
    CHECK_THROWS_AS(dj.distance(std::array<Index, 1>{4}), InvalidArgument);
    CHECK_THROWS_AS(dj.distance(std::array<Index, 1>{-1}), InvalidArgument);
    EigenMesh bad = m;
    bad.V(0, 0) = std::nan("");
    CHECK_THROWS_AS(DijkstraGeodesics{bad}, InvalidMeshError);
    bad = m;
    bad.F(0, 0) = 9;
    CHECK_THROWS_AS(DijkstraGeodesics{bad}, InvalidMeshError);
    CHECK(dijkstra_distance(m, std::array<Index, 1>{0})[0] == 0.0);
  }
}
