// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Combinatorial topology of a triangle mesh, built on `build_adjacency`: connected components,
/// ordered boundary loops, non-manifold edges and vertices, orientation consistency and
/// orientability, and per component the Euler characteristic chi = V - E + F and the genus
/// g = (2 - chi - b) / 2 (b boundary loops; for closed components g = (2 - chi) / 2).
///
/// Everything is O(F log F) and loop-bounded: non-manifold input gives a report, never a hang.

#include <algorithm>
#include <array>
#include <cstdint>
#include <numeric>
#include <optional>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/union_find.hpp"
#include "descry/mesh/adjacency.hpp"

namespace descry {

/// Component labels. Two vertices are in one component when a chain of faces joins them (a
/// shared vertex is enough, so a bowtie is one component).
struct ConnectedComponents {
  Index count = 0;
  /// Per vertex: component id in [0, count), or -1 for a vertex no face references.
  std::vector<Index> vertex_label;
  /// Per face: component id in [0, count).
  std::vector<Index> face_label;
};

/// Ordered boundary loops: edges with exactly one incident face, chained vertex to vertex.
struct BoundaryLoops {
  /// Each loop lists its vertices in order, the first not repeated at the end; loops follow the
  /// faces' orientation where it is consistent. Where a vertex has more than two boundary edges
  /// (a pinch) the walk takes any unused edge, so every boundary edge is in exactly one loop.
  std::vector<std::vector<Index>> loops;
  /// Edge ids (MeshAdjacency) of every boundary edge.
  std::vector<Index> boundary_edges;
  /// Loops that could not be closed (only possible next to non-manifold edges).
  Index open_chains = 0;
};

/// Topology of one connected component.
struct ComponentTopology {
  Index num_vertices = 0, num_edges = 0, num_faces = 0;
  Index num_boundary_loops = 0;
  /// chi = V - E + F of this component.
  Index euler_characteristic = 0;
  bool closed = false;    ///< no boundary edge
  bool manifold = false;  ///< no non-manifold edge or vertex
  /// Every edge with two faces is traversed once in each direction (edges with more faces are
  /// not judged).
  bool consistently_oriented = false;
  /// Some choice of face flips makes the two-face edges consistent.
  bool orientable = false;
  /// (2 - chi - b) / 2, set only for a manifold orientable component (where it is meaningful).
  std::optional<Index> genus;
};

/// The full topological summary of a mesh.
struct MeshTopology {
  MeshAdjacency adjacency;
  ConnectedComponents components;
  BoundaryLoops boundary;
  std::vector<ComponentTopology> per_component;
  /// Edge ids with more than two incident faces.
  std::vector<Index> non_manifold_edges;
  /// Vertices whose incident faces form more than one fan (bowtie / pinch vertices).
  std::vector<Index> non_manifold_vertices;
  /// Edge ids with exactly two faces that traverse them in the same direction.
  std::vector<Index> misoriented_edges;
  /// Vertices no face references.
  std::vector<Index> unreferenced_vertices;
  /// V - E + F of the whole mesh (unreferenced vertices count +1 each, as points).
  Index euler_characteristic = 0;
  bool closed = false, manifold = false, consistently_oriented = false, orientable = false;
  /// Sum of the genus of the closed manifold orientable components.
  Index genus_of_closed_components = 0;
};

namespace detail {

/// +1 if face f traverses edge e from edges(e,0) to edges(e,1), -1 otherwise.
template <TriangleMesh M>
int edge_direction(const M& mesh, const MeshAdjacency& A, Index f, Index e) {
  const auto t = face(mesh, f);
  for (int k = 0; k < 3; ++k)
    if (A.face_edges(f, k) == e) return t[k] == A.edges(e, 0) ? 1 : -1;
  return 0;
}

}  // namespace detail

/// How `vertex_components` labels vertices that no face references.
enum class IsolatedVertices {
  unlabelled,    ///< label -1, not counted (as connected_components)
  own_component  ///< each is a component of its own (linear algebra needs a label per matrix row)
};

/// Connected components of the vertices through shared faces, in one union-find pass over the
/// faces (no adjacency is built: ~50x cheaper than connected_components on a 40K-vertex mesh).
/// \param mesh any TriangleMesh whose face indices are valid (check_mesh); not checked here.
/// \param isolated what vertices no face references get.
/// \returns count and per-vertex labels in [0, count) (or -1, see `isolated`), numbered in order
///   of each component's lowest vertex; `face_label` is left empty.
template <TriangleMesh M>
ConnectedComponents vertex_components(const M& mesh,
                                      IsolatedVertices isolated = IsolatedVertices::unlabelled) {
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  UnionFind uf(nv);
  std::vector<char> referenced(static_cast<std::size_t>(nv), 0);
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    for (int k = 0; k < 3; ++k) referenced[t[k]] = 1;
    uf.unite(t[0], t[1]);
    uf.unite(t[0], t[2]);
  }
  ConnectedComponents C;
  C.vertex_label.assign(static_cast<std::size_t>(nv), -1);
  std::vector<Index> root_label(static_cast<std::size_t>(nv), -1);
  for (Index v = 0; v < nv; ++v) {
    if (!referenced[v] && isolated == IsolatedVertices::unlabelled) continue;
    const Index r = uf.find(v);
    if (root_label[r] < 0) root_label[r] = C.count++;
    C.vertex_label[v] = root_label[r];
  }
  return C;
}

/// Connected components from prebuilt adjacency (vertices joined by edges).
inline ConnectedComponents connected_components(const MeshAdjacency& A) {
  UnionFind uf(A.num_vertices);
  for (Index e = 0; e < A.num_edges(); ++e) uf.unite(A.edges(e, 0), A.edges(e, 1));
  ConnectedComponents C;
  C.vertex_label.assign(static_cast<std::size_t>(A.num_vertices), -1);
  std::vector<Index> root_label(static_cast<std::size_t>(A.num_vertices), -1);
  for (Index v = 0; v < A.num_vertices; ++v) {
    if (A.vertex_face_offsets[v + 1] == A.vertex_face_offsets[v]) continue;  // unreferenced
    const Index r = uf.find(v);
    if (root_label[r] < 0) root_label[r] = C.count++;
    C.vertex_label[v] = root_label[r];
  }
  C.face_label.resize(static_cast<std::size_t>(A.num_faces));
  for (Index f = 0; f < A.num_faces; ++f) C.face_label[f] = C.vertex_label[A.edges(A.face_edges(f, 0), 0)];
  return C;
}

/// Connected components of a mesh. \throws InvalidMeshError as build_adjacency.
template <TriangleMesh M>
ConnectedComponents connected_components(const M& mesh) {
  return connected_components(build_adjacency(mesh));
}

/// Ordered boundary loops from prebuilt adjacency of `mesh`.
template <TriangleMesh M>
BoundaryLoops boundary_loops(const M& mesh, const MeshAdjacency& A) {
  BoundaryLoops B;
  const Index ne = A.num_edges();
  std::vector<char> is_boundary(static_cast<std::size_t>(ne), 0), used(static_cast<std::size_t>(ne), 0);
  // Tail vertex of each boundary edge in its face's direction.
  std::vector<Index> tail(static_cast<std::size_t>(ne), -1);
  for (Index e = 0; e < ne; ++e)
    if (A.faces_of_edge(e).size() == 1) {
      is_boundary[e] = 1;
      B.boundary_edges.push_back(e);
      const int d = detail::edge_direction(mesh, A, A.faces_of_edge(e)[0], e);
      tail[e] = d > 0 ? A.edges(e, 0) : A.edges(e, 1);
    }
  for (const Index e0 : B.boundary_edges) {
    if (used[e0]) continue;
    std::vector<Index> loop;
    const Index start = tail[e0];
    Index cur = start, e = e0;
    // Each step consumes one boundary edge, so the walk ends after at most #boundary edges.
    while (true) {
      used[e] = 1;
      loop.push_back(cur);
      cur = A.edges(e, 0) == cur ? A.edges(e, 1) : A.edges(e, 0);
      if (cur == start) break;
      // Prefer the unused boundary edge leaving `cur` in face direction; else any unused one.
      Index next = -1;
      for (const Index c : A.incident_edges(cur)) {
        if (!is_boundary[c] || used[c]) continue;
        if (tail[c] == cur) {
          next = c;
          break;
        }
        if (next < 0) next = c;
      }
      if (next < 0) {
        ++B.open_chains;
        loop.push_back(cur);
        break;
      }
      e = next;
    }
    B.loops.push_back(std::move(loop));
  }
  return B;
}

/// Ordered boundary loops of a mesh. \throws InvalidMeshError as build_adjacency.
template <TriangleMesh M>
BoundaryLoops boundary_loops(const M& mesh) {
  return boundary_loops(mesh, build_adjacency(mesh));
}

/// Edge ids with more than two incident faces.
inline std::vector<Index> non_manifold_edges(const MeshAdjacency& A) {
  std::vector<Index> out;
  for (Index e = 0; e < A.num_edges(); ++e)
    if (A.faces_of_edge(e).size() > 2) out.push_back(e);
  return out;
}

/// Vertices whose incident faces split into more than one fan, where faces of one fan are
/// chained through edges incident to the vertex.
inline std::vector<Index> non_manifold_vertices(const MeshAdjacency& A) {
  std::vector<Index> out;
  std::vector<Index> local;
  for (Index v = 0; v < A.num_vertices; ++v) {
    const auto fv = A.faces_of_vertex(v);  // ascending
    if (fv.size() < 2) continue;
    local.resize(fv.size());
    std::iota(local.begin(), local.end(), 0);
    auto find = [&](Index x) {
      while (local[x] != x) x = local[x] = local[local[x]];
      return x;
    };
    auto slot = [&](Index f) {
      return static_cast<Index>(std::lower_bound(fv.begin(), fv.end(), f) - fv.begin());
    };
    Index groups = static_cast<Index>(fv.size());
    for (const Index e : A.incident_edges(v)) {
      const auto fe = A.faces_of_edge(e);
      for (std::size_t i = 1; i < fe.size(); ++i) {
        const Index a = find(slot(fe[0])), b = find(slot(fe[i]));
        if (a != b) {
          local[std::max(a, b)] = std::min(a, b);
          --groups;
        }
      }
    }
    if (groups > 1) out.push_back(v);
  }
  return out;
}

/// Edge ids with exactly two faces that traverse them in the same direction.
template <TriangleMesh M>
std::vector<Index> misoriented_edges(const M& mesh, const MeshAdjacency& A) {
  std::vector<Index> out;
  for (Index e = 0; e < A.num_edges(); ++e) {
    const auto fe = A.faces_of_edge(e);
    if (fe.size() != 2) continue;
    if (detail::edge_direction(mesh, A, fe[0], e) == detail::edge_direction(mesh, A, fe[1], e))
      out.push_back(e);
  }
  return out;
}

/// Full topological summary.
/// \throws InvalidMeshError for indices out of range, faces repeating a vertex or non-finite
///   coordinates (as build_adjacency; use validate() for a report that never throws).
template <TriangleMesh M>
MeshTopology analyze_topology(const M& mesh) {
  MeshTopology T;
  T.adjacency = build_adjacency(mesh);
  const MeshAdjacency& A = T.adjacency;
  T.components = connected_components(A);
  T.boundary = boundary_loops(mesh, A);
  T.non_manifold_edges = non_manifold_edges(A);
  T.non_manifold_vertices = non_manifold_vertices(A);
  T.misoriented_edges = misoriented_edges(mesh, A);
  const Index nc = T.components.count;
  const auto& vl = T.components.vertex_label;
  const auto& fl = T.components.face_label;
  for (Index v = 0; v < A.num_vertices; ++v)
    if (vl[v] < 0) T.unreferenced_vertices.push_back(v);

  T.per_component.assign(static_cast<std::size_t>(nc), ComponentTopology{});
  auto& P = T.per_component;
  for (Index v = 0; v < A.num_vertices; ++v)
    if (vl[v] >= 0) ++P[vl[v]].num_vertices;
  for (Index f = 0; f < A.num_faces; ++f) ++P[fl[f]].num_faces;
  for (Index e = 0; e < A.num_edges(); ++e) ++P[vl[A.edges(e, 0)]].num_edges;
  for (const auto& loop : T.boundary.loops) ++P[vl[loop.front()]].num_boundary_loops;
  std::vector<char> bad_manifold(static_cast<std::size_t>(nc), 0),
      bad_orient(static_cast<std::size_t>(nc), 0), has_boundary(static_cast<std::size_t>(nc), 0);
  for (const Index e : T.non_manifold_edges) bad_manifold[vl[A.edges(e, 0)]] = 1;
  for (const Index v : T.non_manifold_vertices) bad_manifold[vl[v]] = 1;
  for (const Index e : T.misoriented_edges) bad_orient[vl[A.edges(e, 0)]] = 1;
  for (const Index e : T.boundary.boundary_edges) has_boundary[vl[A.edges(e, 0)]] = 1;

  // Orientability: propagate face flips across two-face edges breadth first; a contradiction
  // means no flip assignment is consistent (a Moebius strip, a Klein bottle).
  std::vector<char> non_orientable(static_cast<std::size_t>(nc), 0);
  {
    std::vector<signed char> flip(static_cast<std::size_t>(A.num_faces), 0);  // 0 unvisited, +1 keep, -1 flip
    std::vector<Index> queue;
    for (Index s = 0; s < A.num_faces; ++s) {
      if (flip[s] != 0) continue;
      flip[s] = 1;
      queue.assign(1, s);
      for (std::size_t qi = 0; qi < queue.size(); ++qi) {
        const Index f = queue[qi];
        for (int k = 0; k < 3; ++k) {
          const Index e = A.face_edges(f, k);
          const auto fe = A.faces_of_edge(e);
          if (fe.size() != 2) continue;
          const Index g = fe[0] == f ? fe[1] : fe[0];
          const int df = detail::edge_direction(mesh, A, f, e) * flip[f];
          const int need = -df * detail::edge_direction(mesh, A, g, e);  // flip[g] making directions opposite
          if (flip[g] == 0) {
            flip[g] = static_cast<signed char>(need);
            queue.push_back(g);
          } else if (flip[g] != need) {
            non_orientable[fl[f]] = 1;
          }
        }
      }
    }
  }

  T.closed = T.manifold = T.consistently_oriented = T.orientable = true;
  for (Index c = 0; c < nc; ++c) {
    ComponentTopology& ct = P[c];
    ct.euler_characteristic = ct.num_vertices - ct.num_edges + ct.num_faces;
    ct.closed = !has_boundary[c];
    ct.manifold = !bad_manifold[c];
    ct.consistently_oriented = !bad_orient[c];
    ct.orientable = !non_orientable[c];
    const Index twice_g = 2 - ct.euler_characteristic - ct.num_boundary_loops;
    if (ct.manifold && ct.orientable && twice_g >= 0 && twice_g % 2 == 0) ct.genus = twice_g / 2;
    T.closed = T.closed && ct.closed;
    T.manifold = T.manifold && ct.manifold;
    T.consistently_oriented = T.consistently_oriented && ct.consistently_oriented;
    T.orientable = T.orientable && ct.orientable;
    if (ct.closed && ct.genus) T.genus_of_closed_components += *ct.genus;
  }
  T.euler_characteristic = A.num_vertices - A.num_edges() + A.num_faces;
  return T;
}

}  // namespace descry
