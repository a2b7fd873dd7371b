// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Edge and incidence tables of a triangle mesh, built once and explicitly (no hidden caches):
/// unique undirected edges, face-edge and edge-face incidence, vertex-vertex and vertex-face
/// adjacency, all as flat compressed (CSR) arrays.

#include <algorithm>
#include <array>
#include <span>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/mesh/check.hpp"

namespace descry {

/// Incidence tables of a mesh with #V vertices, #F faces and #E unique edges.
struct MeshAdjacency {
  Index num_vertices = 0;
  Index num_faces = 0;
  /// #E by 2, each row (a, b) with a < b, rows sorted lexicographically.
  Eigen::Matrix<Index, Eigen::Dynamic, 2> edges;
  /// #F by 3: face_edges(f, k) is the edge from F(f,k) to F(f,(k+1)%3).
  FaceMatrix face_edges;
  /// CSR: faces incident to edge e are edge_faces[edge_face_offsets[e] .. edge_face_offsets[e+1]).
  std::vector<Index> edge_face_offsets, edge_faces;
  /// CSR: neighbours of vertex v (ascending) and the matching edge ids.
  std::vector<Index> vertex_offsets, vertex_neighbors, vertex_edges;
  /// CSR: faces incident to vertex v (ascending).
  std::vector<Index> vertex_face_offsets, vertex_faces;

  Index num_edges() const { return static_cast<Index>(edges.rows()); }
  std::span<const Index> neighbors(Index v) const {
    return {vertex_neighbors.data() + vertex_offsets[v], vertex_neighbors.data() + vertex_offsets[v + 1]};
  }
  std::span<const Index> incident_edges(Index v) const {
    return {vertex_edges.data() + vertex_offsets[v], vertex_edges.data() + vertex_offsets[v + 1]};
  }
  std::span<const Index> faces_of_vertex(Index v) const {
    return {vertex_faces.data() + vertex_face_offsets[v], vertex_faces.data() + vertex_face_offsets[v + 1]};
  }
  std::span<const Index> faces_of_edge(Index e) const {
    return {edge_faces.data() + edge_face_offsets[e], edge_faces.data() + edge_face_offsets[e + 1]};
  }
};

namespace detail {

/// One face side: its larger vertex and where it came from (3 * face + corner).
struct FaceSide {
  Index upper, slot;
};

/// The face sides of a checked mesh grouped by their smaller vertex (row a is
/// sides[offsets[a] .. offsets[a + 1])), each row sorted by (larger vertex, slot). A counting sort
/// on the smaller vertex keeps slots ascending within a row, so a stable insertion sort on the
/// larger vertex finishes a row of usual degree; a long row (a fan of many faces) is sorted by
/// std::sort on (upper, slot) so that no row costs quadratic time. O(V + F) for bounded degree.
template <TriangleMesh M>
void sorted_face_sides(const M& mesh, Index nv, std::vector<Index>& offsets, std::vector<FaceSide>& sides) {
  const Index nf = num_faces(mesh);
  offsets.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    for (int k = 0; k < 3; ++k) ++offsets[std::min(t[k], t[(k + 1) % 3]) + 1];
  }
  for (Index v = 0; v < nv; ++v) offsets[v + 1] += offsets[v];
  sides.resize(static_cast<std::size_t>(nf) * 3);
  std::vector<Index> fill(offsets.begin(), offsets.end() - 1);
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    for (int k = 0; k < 3; ++k) {
      const Index a = t[k], b = t[(k + 1) % 3];
      sides[fill[std::min(a, b)]++] = {std::max(a, b), 3 * f + k};
    }
  }
  for (Index v = 0; v < nv; ++v) {
    FaceSide* first = sides.data() + offsets[v];
    FaceSide* last = sides.data() + offsets[v + 1];
    if (last - first > 32) {
      std::sort(first, last, [](const FaceSide& x, const FaceSide& y) {
        return x.upper < y.upper || (x.upper == y.upper && x.slot < y.slot);
      });
      continue;
    }
    for (FaceSide* i = first + 1; i < last; ++i) {
      const FaceSide x = *i;
      FaceSide* j = i;
      for (; j > first && (j - 1)->upper > x.upper; --j) *j = *(j - 1);
      *j = x;
    }
  }
}

}  // namespace detail

/// Builds all incidence tables in O(V + F) for meshes of bounded vertex degree (counting sorts;
/// a vertex of degree d adds O(d log d)).
/// \throws InvalidMeshError for indices out of range, faces repeating a vertex, non-finite
///         coordinates (see check_mesh).
template <TriangleMesh M>
MeshAdjacency build_adjacency(const M& mesh) {
  check_mesh(mesh, "build_adjacency");
  MeshAdjacency A;
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  A.num_vertices = nv;
  A.num_faces = nf;

  // Face sides in (smaller vertex, larger vertex, slot) order: equal (a, b) runs are one edge,
  // numbered in that order, so edges come out sorted lexicographically.
  std::vector<Index> row;
  std::vector<detail::FaceSide> sides;
  detail::sorted_face_sides(mesh, nv, row, sides);
  A.face_edges.resize(nf, 3);
  std::vector<std::array<Index, 2>> ends;
  ends.reserve(sides.size() / 2 + 1);
  A.edge_face_offsets.reserve(sides.size() / 2 + 2);
  A.edge_faces.reserve(sides.size());
  for (Index a = 0; a < nv; ++a)
    for (Index i = row[a]; i < row[a + 1]; ++i) {
      const detail::FaceSide& s = sides[static_cast<std::size_t>(i)];
      if (i == row[a] || s.upper != sides[static_cast<std::size_t>(i) - 1].upper) {
        ends.push_back({a, s.upper});
        A.edge_face_offsets.push_back(static_cast<Index>(A.edge_faces.size()));
      }
      A.face_edges(s.slot / 3, s.slot % 3) = static_cast<Index>(ends.size() - 1);
      A.edge_faces.push_back(s.slot / 3);
    }
  A.edge_face_offsets.push_back(static_cast<Index>(A.edge_faces.size()));
  const Index ne = static_cast<Index>(ends.size());
  A.edges.resize(ne, 2);
  for (Index e = 0; e < ne; ++e) {
    A.edges(e, 0) = ends[static_cast<std::size_t>(e)][0];
    A.edges(e, 1) = ends[static_cast<std::size_t>(e)][1];
  }

  // Vertex-vertex: each edge appears at both ends; edges are sorted by (a, b), so filling in
  // edge order keeps each vertex's neighbour list ascending for the "a" side; sort per vertex.
  A.vertex_offsets.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (Index e = 0; e < ne; ++e) {
    ++A.vertex_offsets[A.edges(e, 0) + 1];
    ++A.vertex_offsets[A.edges(e, 1) + 1];
  }
  for (Index v = 0; v < nv; ++v) A.vertex_offsets[v + 1] += A.vertex_offsets[v];
  A.vertex_neighbors.resize(static_cast<std::size_t>(2) * ne);
  A.vertex_edges.resize(static_cast<std::size_t>(2) * ne);
  {
    std::vector<Index> fill(A.vertex_offsets.begin(), A.vertex_offsets.end() - 1);
    // Pass 1: lower neighbours (edges where v is the larger end), in ascending order of a.
    for (Index e = 0; e < ne; ++e) {
      const Index a = A.edges(e, 0), b = A.edges(e, 1);
      A.vertex_neighbors[fill[b]] = a;
      A.vertex_edges[fill[b]++] = e;
    }
    // Pass 2: higher neighbours, ascending in b because edges are sorted.
    for (Index e = 0; e < ne; ++e) {
      const Index a = A.edges(e, 0), b = A.edges(e, 1);
      A.vertex_neighbors[fill[a]] = b;
      A.vertex_edges[fill[a]++] = e;
    }
  }
  // Pass 1 fills lower neighbours of b in order of (a, b): a ascending per b. Pass 2 appends
  // higher neighbours ascending. So every list is already sorted.

  A.vertex_face_offsets.assign(static_cast<std::size_t>(nv) + 1, 0);
  for (Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) ++A.vertex_face_offsets[face(mesh, f)[k] + 1];
  for (Index v = 0; v < nv; ++v) A.vertex_face_offsets[v + 1] += A.vertex_face_offsets[v];
  A.vertex_faces.resize(static_cast<std::size_t>(nf) * 3);
  {
    std::vector<Index> fill(A.vertex_face_offsets.begin(), A.vertex_face_offsets.end() - 1);
    for (Index f = 0; f < nf; ++f) {
      const auto t = face(mesh, f);
      for (int k = 0; k < 3; ++k) A.vertex_faces[fill[t[k]]++] = f;
    }
  }
  return A;
}

}  // namespace descry
