// SPDX-License-Identifier: MPL-2.0
// Bit-exactness of DijkstraGeodesics against a textbook Dijkstra, for every heap and vertex order.
//
// Why equality (not a tolerance) is the right oracle: with non-negative weights and round-to-nearest
// addition, fl(d + w) is monotone in d and never below d, so the computed labels are the unique
// fixed point d[v] = min over neighbours u of fl(d[u] + w(u, v)): the minimum over paths of the
// path length summed in floating point from the source. Any correct label-setting or
// label-correcting order reaches that same fixed point, bit for bit, whatever the heap does with
// ties. Predecessors may differ between heaps only among exactly equal alternatives; each tree is
// checked to realise its distances exactly.

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <numeric>
#include <queue>
#include <utility>
#include <vector>

#include <descry/geodesic/dijkstra.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/mesh/adjacency.hpp>

#include "support/meshes.hpp"

using namespace descry;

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
  for (DijkstraHeap h : {DijkstraHeap::quaternary, DijkstraHeap::quaternary_decrease_key, DijkstraHeap::lazy_binary,
                         DijkstraHeap::radix})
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
    if (source) bad += (p == -1 && t.distance[v] == 0.0) ? 0 : 1;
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
