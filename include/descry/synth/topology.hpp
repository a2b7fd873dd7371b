// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Topology of a triangle surface: closed / 2-manifold / consistently oriented, connected
/// components and the Euler characteristic (genus). Used to certify every generated mesh, and
/// `largest_component` to clean a fresh polygonisation.

#include <algorithm>
#include <numeric>
#include <vector>

#include "descry/mesh/adjacency.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry::synth {

/// What `surface_topology` found.
struct SurfaceTopology {
  Index vertices = 0, edges = 0, faces = 0;
  Index boundary_edges = 0;        ///< edges with one face
  Index nonmanifold_edges = 0;     ///< edges with three or more faces
  Index nonmanifold_vertices = 0;  ///< vertices whose faces form more than one fan
  Index isolated_vertices = 0;     ///< vertices in no face
  Index misoriented_edges = 0;     ///< interior edges traversed the same way by both faces
  Index components = 0;            ///< edge-connected face components
  Index euler = 0;                 ///< V - E + F
  /// Every edge in exactly two faces, every vertex a single fan, no isolated vertex, oriented.
  bool closed_manifold() const {
    return faces > 0 && boundary_edges == 0 && nonmanifold_edges == 0 && nonmanifold_vertices == 0 &&
           isolated_vertices == 0 && misoriented_edges == 0;
  }
  /// Genus of a closed connected oriented surface: (2 - chi) / 2; -1 when not applicable.
  int genus() const { return closed_manifold() && components == 1 ? (2 - euler) / 2 : -1; }
  /// A single closed oriented 2-manifold sphere.
  bool is_sphere() const { return closed_manifold() && components == 1 && euler == 2; }
};

namespace detail {
inline Index uf_find(std::vector<Index>& p, Index x) {
  while (p[x] != x) x = p[x] = p[p[x]];
  return x;
}
}  // namespace detail

/// Computes the topology report in O(F log F).
/// \throws InvalidMeshError for indices out of range, repeated vertices in a face, NaN (check_mesh).
template <TriangleMesh M>
SurfaceTopology surface_topology(const M& mesh) {
  const MeshAdjacency A = build_adjacency(mesh);
  SurfaceTopology t;
  t.vertices = A.num_vertices;
  t.faces = A.num_faces;
  t.edges = A.num_edges();
  std::vector<Index> parent(static_cast<std::size_t>(t.faces));
  std::iota(parent.begin(), parent.end(), 0);
  for (Index e = 0; e < t.edges; ++e) {
    const auto fs = A.faces_of_edge(e);
    if (fs.size() == 1) ++t.boundary_edges;
    if (fs.size() >= 3) ++t.nonmanifold_edges;
    if (fs.size() == 2) {
      // Orientation: the two faces must run through the edge in opposite directions.
      auto dir = [&](Index f) {
        const auto tri = face(mesh, f);
        for (int k = 0; k < 3; ++k)
          if (tri[k] == A.edges(e, 0) && tri[(k + 1) % 3] == A.edges(e, 1)) return 1;
        return -1;
      };
      if (dir(fs[0]) == dir(fs[1])) ++t.misoriented_edges;
    }
    for (std::size_t k = 1; k < fs.size(); ++k) {
      const Index a = detail::uf_find(parent, fs[0]), b = detail::uf_find(parent, fs[k]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  for (Index f = 0; f < t.faces; ++f) t.components += detail::uf_find(parent, f) == f;
  // Vertex fans: faces around v connected through edges incident to v.
  std::vector<Index> local;
  for (Index v = 0; v < t.vertices; ++v) {
    const auto vf = A.faces_of_vertex(v);
    if (vf.empty()) {
      ++t.isolated_vertices;
      continue;
    }
    local.assign(vf.size(), 0);
    std::iota(local.begin(), local.end(), 0);
    for (Index e : A.incident_edges(v)) {
      const auto fs = A.faces_of_edge(e);
      for (std::size_t k = 1; k < fs.size(); ++k) {
        const auto ia = std::lower_bound(vf.begin(), vf.end(), fs[0]) - vf.begin();
        const auto ib = std::lower_bound(vf.begin(), vf.end(), fs[k]) - vf.begin();
        const Index a = detail::uf_find(local, static_cast<Index>(ia)),
                    b = detail::uf_find(local, static_cast<Index>(ib));
        if (a != b) local[std::max(a, b)] = std::min(a, b);
      }
    }
    Index fans = 0;
    for (Index k = 0; k < static_cast<Index>(local.size()); ++k) fans += detail::uf_find(local, k) == k;
    if (fans > 1) ++t.nonmanifold_vertices;
  }
  t.euler = t.vertices - t.edges + t.faces;
  return t;
}

/// The edge-connected component with the most faces (ties: the one containing the lowest face
/// index), with vertices renumbered in their original order. Unreferenced vertices are dropped.
inline EigenMesh largest_component(const EigenMesh& m) {
  const Index nf = num_faces(m), nv = num_vertices(m);
  if (nf == 0) return m;
  // Union faces through shared vertices (enough for marching output, whose components never
  // touch at a vertex) - cheaper than the edge tables.
  std::vector<Index> parent(static_cast<std::size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  for (Index f = 0; f < nf; ++f)
    for (int k = 1; k < 3; ++k) {
      const Index a = detail::uf_find(parent, m.F(f, 0)), b = detail::uf_find(parent, m.F(f, k));
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  std::vector<Index> count(static_cast<std::size_t>(nv), 0);
  for (Index f = 0; f < nf; ++f) ++count[detail::uf_find(parent, m.F(f, 0))];
  Index best = 0;
  for (Index v = 0; v < nv; ++v)
    if (count[v] > count[best]) best = v;
  std::vector<Index> remap(static_cast<std::size_t>(nv), -1);
  std::vector<char> used(static_cast<std::size_t>(nv), 0);
  Index kept_faces = 0;
  for (Index f = 0; f < nf; ++f)
    if (detail::uf_find(parent, m.F(f, 0)) == best) {
      ++kept_faces;
      for (int k = 0; k < 3; ++k) used[m.F(f, k)] = 1;
    }
  Index n = 0;
  for (Index v = 0; v < nv; ++v)
    if (used[v]) remap[v] = n++;
  EigenMesh out;
  out.V.resize(n, 3);
  out.F.resize(kept_faces, 3);
  for (Index v = 0; v < nv; ++v)
    if (remap[v] >= 0) out.V.row(remap[v]) = m.V.row(v);
  Index g = 0;
  for (Index f = 0; f < nf; ++f)
    if (detail::uf_find(parent, m.F(f, 0)) == best) {
      for (int k = 0; k < 3; ++k) out.F(g, k) = remap[m.F(f, k)];
      ++g;
    }
  return out;
}

}  // namespace descry::synth
