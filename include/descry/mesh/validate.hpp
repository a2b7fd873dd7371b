// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `validate(mesh)`: a complete report on what is wrong with a mesh, for any input (it never
/// throws on bad data), and `require(report, Requirements{...}, "who")`, with which algorithms
/// refuse meshes they cannot handle with an InvalidMeshError naming the reason.
///
/// \code
///   const MeshReport r = validate(mesh);
///   require(r, {.manifold = true, .closed = true}, "reeb_graph");   // throws if not
/// \endcode

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <tuple>
#include <type_traits>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/mesh/eigen_mesh.hpp"
#include "descry/mesh/topology.hpp"

namespace descry {

/// Options of validate().
struct ValidateOptions {
  /// A face is degenerate (zero area, needle or cap) when 2 * area / (longest edge)^2 is below
  /// this; the ratio is sqrt(3) for an equilateral triangle and scale free.
  double degenerate_tolerance = 1e-12;
  /// Skip the topology part (components, boundary, manifoldness, orientation) when false.
  bool topology = true;
};

/// What validate() found. Element lists hold indices into the input mesh; "later" duplicates are
/// listed (the first occurrence is kept by clean-up).
struct MeshReport {
  Index num_vertices = 0, num_faces = 0;
  /// Faces usable for topology: indices in range and not repeating (num_faces minus
  /// out_of_range_faces and repeated_index_faces). Edges, components and the Euler
  /// characteristic count these faces only.
  Index num_topology_faces = 0;
  /// Unique undirected edges among the topologically usable faces (valid, non-repeating).
  Index num_edges = 0;

  std::vector<Index> nonfinite_vertices;                 ///< NaN or Inf coordinate
  std::vector<Index> out_of_range_faces;                 ///< a vertex index outside [0, #V)
  std::vector<Index> repeated_index_faces;               ///< a face naming one vertex twice
  std::vector<Index> degenerate_faces;                   ///< repeated index, zero area, needle or cap
  std::vector<Index> duplicate_faces;                    ///< same vertex set as an earlier face (any order)
  std::vector<Index> duplicate_vertices;                 ///< same position as an earlier vertex (exact)
  std::vector<Index> unreferenced_vertices;              ///< no usable face uses them
  std::vector<std::array<Index, 2>> non_manifold_edges;  ///< (a, b), a < b, more than 2 faces
  std::vector<Index> non_manifold_vertices;              ///< faces form more than one fan
  std::vector<std::array<Index, 2>> misoriented_edges;   ///< two faces traverse (a, b) alike

  /// Per component (see ComponentTopology); empty if options.topology was false.
  std::vector<ComponentTopology> components;
  /// Per input face: its component, or -1 for faces left out (out of range, repeated index).
  std::vector<Index> face_component;
  /// Ordered vertex loops of the boundary.
  std::vector<std::vector<Index>> boundary_loops;
  /// V - E + F with F = num_topology_faces (the usable faces) and all vertices.
  Index euler_characteristic = 0;
  /// Sum of the genus of closed, manifold, orientable components.
  Index genus = 0;
  bool closed = false, manifold = false, consistently_oriented = false, orientable = false;

  /// Finite coordinates and all indices valid and non-repeating: safe for every algorithm's
  /// index arithmetic.
  bool well_formed() const {
    return nonfinite_vertices.empty() && out_of_range_faces.empty() && repeated_index_faces.empty();
  }
  /// Nothing to complain about at all.
  bool clean() const {
    return well_formed() && degenerate_faces.empty() && duplicate_faces.empty() &&
           duplicate_vertices.empty() && unreferenced_vertices.empty() && manifold && consistently_oriented;
  }
};

namespace detail {
inline std::array<Index, 2> edge_pair(const MeshAdjacency& A, Index e) {
  return {A.edges(e, 0), A.edges(e, 1)};
}
}  // namespace detail

/// Inspects a mesh and reports every problem found; O(F log F + V log V).
/// \param mesh any TriangleMesh, however broken
/// \param opts tolerances, see ValidateOptions
/// \returns the report; never throws on bad data (only std::bad_alloc)
template <TriangleMesh M>
MeshReport validate(const M& mesh, const ValidateOptions& opts = {}) {
  MeshReport R;
  const Index nv = std::max<Index>(0, static_cast<Index>(num_vertices(mesh)));
  const Index nf = std::max<Index>(0, static_cast<Index>(num_faces(mesh)));
  R.num_vertices = nv;
  R.num_faces = nf;

  // A sanitized copy: non-finite coordinates replaced so topology can still be analysed.
  EigenMesh clean;
  clean.V.resize(nv, 3);
  std::vector<char> finite(static_cast<std::size_t>(nv), 1);
  for (Index v = 0; v < nv; ++v) {
    const Vector3 p = position(mesh, v);
    if (!p.allFinite()) {
      R.nonfinite_vertices.push_back(v);
      finite[v] = 0;
      clean.V.row(v).setZero();
    } else {
      clean.V.row(v) = p.transpose();
    }
  }

  std::vector<Index> kept;  // input face ids usable for topology
  kept.reserve(static_cast<std::size_t>(nf));
  for (Index f = 0; f < nf; ++f) {
    const std::array<Index, 3> t = face(mesh, f);
    if (t[0] < 0 || t[0] >= nv || t[1] < 0 || t[1] >= nv || t[2] < 0 || t[2] >= nv) {
      R.out_of_range_faces.push_back(f);
      continue;
    }
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      R.repeated_index_faces.push_back(f);
      R.degenerate_faces.push_back(f);
      continue;
    }
    kept.push_back(f);
    if (finite[t[0]] && finite[t[1]] && finite[t[2]]) {
      const Vector3 a = clean.V.row(t[0]), b = clean.V.row(t[1]), c = clean.V.row(t[2]);
      const double l2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
      const double twice_area = (b - a).cross(c - a).norm();
      if (!(twice_area > opts.degenerate_tolerance * l2)) R.degenerate_faces.push_back(f);
    }
  }
  std::sort(R.degenerate_faces.begin(), R.degenerate_faces.end());
  R.num_topology_faces = static_cast<Index>(kept.size());

  clean.F.resize(static_cast<Index>(kept.size()), 3);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const auto t = face(mesh, kept[i]);
    clean.F.row(static_cast<Index>(i)) << t[0], t[1], t[2];
  }

  {  // duplicate faces: same sorted triple
    std::vector<std::pair<std::array<Index, 3>, Index>> keys(kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) {
      std::array<Index, 3> t{clean.F(static_cast<Index>(i), 0), clean.F(static_cast<Index>(i), 1),
                             clean.F(static_cast<Index>(i), 2)};
      std::sort(t.begin(), t.end());
      keys[i] = {t, kept[i]};
    }
    std::sort(keys.begin(), keys.end());
    for (std::size_t i = 1; i < keys.size(); ++i)
      if (keys[i].first == keys[i - 1].first) R.duplicate_faces.push_back(keys[i].second);
    std::sort(R.duplicate_faces.begin(), R.duplicate_faces.end());
  }
  {  // duplicate vertices: exact position (0.0 == -0.0)
    std::vector<Index> order;
    order.reserve(static_cast<std::size_t>(nv));
    for (Index v = 0; v < nv; ++v)
      if (finite[v]) order.push_back(v);
    auto key = [&](Index v) { return std::make_tuple(clean.V(v, 0), clean.V(v, 1), clean.V(v, 2), v); };
    std::sort(order.begin(), order.end(), [&](Index a, Index b) { return key(a) < key(b); });
    for (std::size_t i = 1; i < order.size(); ++i)
      if (clean.V.row(order[i]) == clean.V.row(order[i - 1])) R.duplicate_vertices.push_back(order[i]);
    std::sort(R.duplicate_vertices.begin(), R.duplicate_vertices.end());
  }

  if (!opts.topology) {
    std::vector<char> used(static_cast<std::size_t>(nv), 0);
    for (Index i = 0; i < clean.F.rows(); ++i)
      for (int k = 0; k < 3; ++k) used[clean.F(i, k)] = 1;
    for (Index v = 0; v < nv; ++v)
      if (!used[v]) R.unreferenced_vertices.push_back(v);
    return R;
  }

  const MeshTopology T = analyze_topology(clean);  // cannot throw: clean is well formed
  const MeshAdjacency& A = T.adjacency;
  R.num_edges = A.num_edges();
  R.unreferenced_vertices = T.unreferenced_vertices;
  for (const Index e : T.non_manifold_edges) R.non_manifold_edges.push_back(detail::edge_pair(A, e));
  R.non_manifold_vertices = T.non_manifold_vertices;
  for (const Index e : T.misoriented_edges) R.misoriented_edges.push_back(detail::edge_pair(A, e));
  R.components = T.per_component;
  R.face_component.assign(static_cast<std::size_t>(nf), -1);
  for (std::size_t i = 0; i < kept.size(); ++i) R.face_component[kept[i]] = T.components.face_label[i];
  R.boundary_loops = T.boundary.loops;
  R.euler_characteristic = T.euler_characteristic;
  R.genus = T.genus_of_closed_components;
  R.closed = T.closed;
  R.manifold = T.manifold;
  R.consistently_oriented = T.consistently_oriented;
  R.orientable = T.orientable;
  return R;
}

/// What an algorithm needs from its input; each true flag is checked by require().
struct Requirements {
  bool nonempty = true;         ///< at least one face
  bool well_formed = true;      ///< finite coordinates, valid non-repeating indices
  bool non_degenerate = false;  ///< no zero-area / needle faces
  bool no_duplicate_faces = false;
  bool no_unreferenced_vertices = false;
  bool manifold = false;          ///< no non-manifold edge or vertex
  bool oriented = false;          ///< consistently oriented
  bool closed = false;            ///< no boundary
  bool single_component = false;  ///< exactly one connected component
};

namespace detail {
template <class T>
std::string list_some(const std::vector<T>& items) {
  std::string s;
  const std::size_t n = std::min<std::size_t>(items.size(), 5);
  for (std::size_t i = 0; i < n; ++i) {
    if (i) s += ", ";
    if constexpr (std::is_same_v<T, std::array<Index, 2>>) {  // appended piecewise: GCC 12 warns falsely
                                                              // (-Wrestrict) on chained operator+
      s += '(';
      s += std::to_string(items[i][0]);
      s += ',';
      s += std::to_string(items[i][1]);
      s += ')';
    } else
      s += std::to_string(items[i]);
  }
  if (items.size() > n) s += ", ...";
  return s;
}
template <class T>
std::vector<std::int64_t> elements(const std::vector<T>& items) {
  std::vector<std::int64_t> out;
  for (const auto& x : items) {
    if constexpr (std::is_same_v<T, std::array<Index, 2>>) {
      out.push_back(x[0]);
      out.push_back(x[1]);
    } else {
      out.push_back(x);
    }
  }
  return out;
}
}  // namespace detail

/// Refuses a mesh that misses a requirement.
/// \param report the result of validate()
/// \param req    the flags to check
/// \param who    the caller's name, prefixed to the message
/// \throws InvalidMeshError with a message naming the first failed requirement, how many
///   elements fail it and the first few indices; `elements()` lists all of them (edges as
///   vertex pairs, flattened).
inline void require(const MeshReport& report, const Requirements& req, const std::string& who) {
  using detail::elements;
  using detail::list_some;
  auto fail_list = [&](const auto& items, const std::string& what) {
    if (items.empty()) return;
    throw InvalidMeshError(
        who + ": mesh has " + std::to_string(items.size()) + " " + what + " (" + list_some(items) + ")",
        elements(items));
  };
  if (req.well_formed) {
    fail_list(report.nonfinite_vertices, "vertices with NaN/Inf coordinates");
    fail_list(report.out_of_range_faces, "faces with vertex indices out of range");
    fail_list(report.repeated_index_faces, "faces repeating a vertex");
  }
  if (req.nonempty && report.num_faces == 0) throw InvalidMeshError(who + ": mesh is empty (no faces)");
  if (req.non_degenerate) fail_list(report.degenerate_faces, "degenerate (zero-area or needle) faces");
  if (req.no_duplicate_faces) fail_list(report.duplicate_faces, "duplicate faces");
  if (req.no_unreferenced_vertices) fail_list(report.unreferenced_vertices, "unreferenced vertices");
  if (req.manifold) {
    fail_list(report.non_manifold_edges, "non-manifold edges (more than two faces)");
    fail_list(report.non_manifold_vertices, "non-manifold vertices (more than one fan of faces)");
  }
  if (req.oriented) fail_list(report.misoriented_edges, "inconsistently oriented edges");
  if (req.closed && !report.closed) {
    std::size_t edges = 0;
    for (const auto& l : report.boundary_loops) edges += l.size();
    throw InvalidMeshError(who + ": mesh is not closed (" + std::to_string(report.boundary_loops.size()) +
                           " boundary loops, " + std::to_string(edges) + " boundary edges)");
  }
  if (req.single_component && report.components.size() != 1)
    throw InvalidMeshError(who + ": mesh has " + std::to_string(report.components.size()) +
                           " connected components, one is required (see keep_largest_component)");
}

/// validate() then require() in one call. \throws InvalidMeshError as require().
template <TriangleMesh M>
MeshReport require_valid(const M& mesh, const Requirements& req, const std::string& who) {
  ValidateOptions opts;
  opts.topology = req.manifold || req.oriented || req.closed || req.single_component;
  MeshReport r = validate(mesh, opts);
  require(r, req, who);
  return r;
}

}  // namespace descry
