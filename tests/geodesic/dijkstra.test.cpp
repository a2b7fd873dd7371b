// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/mesh/adjacency.hpp>
#include <functional>
#include <numeric>
#include <queue>
#include <random>
#include <utility>
#include <vector>

#include "support/meshes.hpp"

using namespace descry;

namespace {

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
    const auto m =
        test::disjoint_union(test::tetrahedron(), test::tetrahedron(), {10, 0, 0});  // two components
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

// Bit-exactness of DijkstraGeodesics against a textbook Dijkstra, for every heap and vertex order.
//
// Why equality (not a tolerance) is the right oracle: with non-negative weights and round-to-nearest
// addition, fl(d + w) is monotone in d and never below d, so the computed labels are the unique
// fixed point d[v] = min over neighbours u of fl(d[u] + w(u, v)): the minimum over paths of the
// path length summed in floating point from the source. Any correct label-setting or
// label-correcting order reaches that same fixed point, bit for bit, whatever the heap does with
// ties. Predecessors may differ between heaps only among exactly equal alternatives; each tree is
// checked to realise its distances exactly.
namespace {

// Edge length exactly as DijkstraGeodesics computes it (difference of Vector3, then norm), so the
// comparison tests the search, not two ways of rounding a length.
double edge_length(const EigenMesh& m, Index a, Index b) {
  return (Vector3(m.V.row(a).transpose()) - Vector3(m.V.row(b).transpose())).norm();
}

// Textbook lazy Dijkstra with std::priority_queue, in the mesh's own numbering.
VertexField reference(const EigenMesh& m, const std::vector<Index>& sources) {
  const MeshAdjacency adj = build_adjacency(m);
  VertexField d = VertexField::Constant(adj.num_vertices, infinity);
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
  for (Index s : sources) {
    d[s] = 0;
    q.emplace(0.0, s);
  }
  while (!q.empty()) {
    const auto [du, u] = q.top();
    q.pop();
    if (du > d[u]) continue;
    for (Index w : adj.neighbors(u)) {
      const double nd = du + edge_length(m, u, w);
      if (nd < d[w]) {
        d[w] = nd;
        q.emplace(nd, w);
      }
    }
  }
  return d;
}

std::vector<DijkstraOptions> all_options() {
  std::vector<DijkstraOptions> out;
  for (DijkstraHeap h : {DijkstraHeap::quaternary, DijkstraHeap::quaternary_decrease_key,
                         DijkstraHeap::lazy_binary, DijkstraHeap::radix})
    for (bool reorder : {true, false}) {
      DijkstraOptions o;
      o.heap = h;
      o.reorder_vertices = reorder;
      out.push_back(o);
    }
  return out;
}

// Every tree edge realises its distance exactly: d[v] == fl(d[pred v] + |pred v - v|), and the
// sources have no predecessor. By induction along a path (the path sums in the same order as the
// search), every tree path summed from its source gives the distance bit for bit; that is also
// checked directly on a sample of vertices.
void check_tree(const EigenMesh& m, const DijkstraTree& t, const std::vector<Index>& sources) {
  const auto nv = static_cast<Index>(m.V.rows());
  Index bad = 0;
  for (Index v = 0; v < nv; ++v) {
    const Index p = t.predecessor[v];
    const bool source = std::find(sources.begin(), sources.end(), v) != sources.end();
    if (source)
      bad += (p == -1 && t.distance[v] == 0.0) ? 0 : 1;
    else if (std::isfinite(t.distance[v]))
      bad += (p >= 0 && t.distance[p] + edge_length(m, p, v) == t.distance[v]) ? 0 : 1;
    else
      bad += p == -1 ? 0 : 1;
  }
  CHECK(bad == 0);
  for (Index v = 0; v < nv; v += 1 + nv / 16) {
    const auto path = tree_path(t, v);
    if (path.empty()) continue;
    double len = 0;
    for (std::size_t i = 1; i < path.size(); ++i) len += edge_length(m, path[i - 1], path[i]);
    CHECK(len == t.distance[v]);
    CHECK(std::find(sources.begin(), sources.end(), path.front()) != sources.end());
  }
}

// Grid with a duplicated vertex: zero-length edges and many exactly equal path lengths (ties).
EigenMesh grid_with_duplicate() {
  EigenMesh m = test::grid(9, 7, 9.0, 7.0);
  const auto nv = static_cast<Index>(m.V.rows());
  m.V.conservativeResize(nv + 1, 3);
  m.V.row(nv) = m.V.row(12);  // same position as vertex 12, joined to it by two faces
  const auto nf = static_cast<Index>(m.F.rows());
  m.F.conservativeResize(nf + 2, 3);
  m.F.row(nf) << 12, nv, 13;
  m.F.row(nf + 1) << nv, 12, 22;
  return m;
}

}  // namespace

TEST_SUITE("geodesic") {
  TEST_CASE("dijkstra: every heap and vertex order equals a textbook Dijkstra bit for bit") {
    std::vector<std::pair<const char*, EigenMesh>> meshes;
    meshes.emplace_back("icosphere(3)", test::icosphere(3));
    meshes.emplace_back("torus(30,11)", test::torus(30, 11, 1.0, 0.37));
    meshes.emplace_back("grid+duplicate", grid_with_duplicate());
    meshes.emplace_back("bull.off", read_mesh(test::cgal_mesh("meshes/bull.off")));
    for (const auto& [name, m] : meshes) {
      CAPTURE(name);
      const auto nv = static_cast<Index>(m.V.rows());
      const std::vector<std::vector<Index>> source_sets{{0}, {nv / 3}, {nv - 1, 5, nv / 2}};
      std::vector<VertexField> refs;
      for (const auto& src : source_sets) refs.push_back(reference(m, src));
      for (const DijkstraOptions& o : all_options()) {
        CAPTURE(static_cast<int>(o.heap));
        CAPTURE(o.reorder_vertices);
        const DijkstraGeodesics dj(m, o);
        DijkstraGeodesics::Workspace ws;  // reused across queries on purpose
        for (std::size_t q = 0; q < source_sets.size(); ++q) {
          const auto& src = source_sets[q];
          const VertexField& ref = refs[q];
          CHECK(dj.distance(src, infinity, ws) == ref);
          const DijkstraTree t = dj.shortest_path_tree(src, infinity, ws);
          CHECK(t.distance == ref);
          check_tree(m, t, src);
          // early stop: exactly the reference inside the radius, +inf outside
          const double r = 0.4 * ref.maxCoeff();
          const VertexField dr = dj.distance(src, r, ws);
          Index wrong = 0;
          for (Index v = 0; v < nv; ++v) wrong += (ref[v] <= r ? dr[v] == ref[v] : std::isinf(dr[v])) ? 0 : 1;
          CHECK(wrong == 0);
        }
      }
    }
  }

  TEST_CASE("dijkstra: the graph is the mesh's edge set on irregular connectivity") {
    // A 40-face fan (the centre's neighbour list is longer than the short-row sort handles),
    // half of its faces repeated with flipped orientation, an isolated vertex and a separate
    // triangle listed against the others' orientation: the set-up builds the graph from the face
    // list without the edge table, so it must find the same unique edges.
    const Index ring = 40;
    EigenMesh m;
    m.V.resize(ring + 5, 3);
    m.V.row(0) << 0.0, 0.0, 0.0;
    for (Index i = 0; i < ring; ++i) {
      const double a = 6.283185307179586 * static_cast<double>(i) / ring;
      m.V.row(1 + i) << std::cos(a), std::sin(a), 0.1 * static_cast<double>(i % 3);
    }
    m.V.row(ring + 1) << 3.0, 3.0, 3.0;  // isolated
    m.V.row(ring + 2) << 5.0, 0.0, 0.0;
    m.V.row(ring + 3) << 5.0, 1.0, 0.0;
    m.V.row(ring + 4) << 5.0, 0.0, 1.0;
    m.F.resize(ring + ring / 2 + 1, 3);
    for (Index i = 0; i < ring; ++i) m.F.row(i) << 0, 1 + i, 1 + (i + 1) % ring;
    for (Index i = 0; i < ring / 2; ++i) m.F.row(ring + i) << 1 + (2 * i + 1) % ring, 1 + 2 * i, 0;
    m.F.row(ring + ring / 2) << ring + 4, ring + 3, ring + 2;
    CHECK(DijkstraGeodesics(m).num_edges() == build_adjacency(m).num_edges());
    const std::vector<std::vector<Index>> source_sets{{0}, {7}, {ring + 1, 20}, {ring + 3}};
    for (const DijkstraOptions& o : all_options()) {
      CAPTURE(static_cast<int>(o.heap));
      CAPTURE(o.reorder_vertices);
      const DijkstraGeodesics dj(m, o);
      for (const auto& src : source_sets) {
        CHECK(dj.distance(src) == reference(m, src));
        check_tree(m, dj.shortest_path_tree(src), src);
      }
    }
  }

  TEST_CASE("dijkstra: all vertices at one point (zero bounding box: the internal order degenerates)") {
    EigenMesh m = test::icosphere(1);
    m.V.rowwise() = Eigen::RowVector3d(2.0, -1.0, 0.5);
    for (const DijkstraOptions& o : all_options()) {
      const DijkstraGeodesics dj(m, o);
      const VertexField d = dj.distance(std::array<Index, 1>{3});
      CHECK(d == VertexField::Zero(m.V.rows()));
      const DijkstraTree t = dj.shortest_path_tree(std::array<Index, 1>{3});
      CHECK(t.predecessor[3] == -1);
      check_tree(m, t, {3});
    }
  }

  TEST_CASE("dijkstra: every vertex a source (the heap grows past its initial storage)") {
    const auto m = test::icosphere(3);
    const auto nv = static_cast<Index>(m.V.rows());
    std::vector<Index> all(static_cast<std::size_t>(nv));
    std::iota(all.begin(), all.end(), 0);
    for (const DijkstraOptions& o : all_options()) {
      const DijkstraGeodesics dj(m, o);
      DijkstraGeodesics::Workspace ws;
      CHECK(dj.distance(all, infinity, ws) == VertexField::Zero(nv));
      // the same workspace, now with a grown heap, still answers a single-source query exactly
      CHECK(dj.distance(std::array<Index, 1>{7}, infinity, ws) == reference(m, {7}));
    }
  }
}
