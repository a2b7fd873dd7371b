// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Clean-up of imperfect meshes: weld duplicate vertices (exactly or within a tolerance, by grid
/// hashing in O(V)), drop degenerate and duplicate faces, remove unreferenced vertices, keep the
/// largest connected component, and `clean_mesh` doing all of it in order. Every function
/// returns a new EigenMesh together with maps back to the input, so per-vertex data can follow.
///
/// \code
///   const CleanupResult c = clean_mesh(read_mesh("scan.stl"), {.weld_tolerance = 1e-6});
///   require(validate(c.mesh), {.manifold = true}, "my_algorithm");
/// \endcode

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/union_find.hpp"
#include "descry/mesh/eigen_mesh.hpp"
#include "descry/mesh/topology.hpp"

namespace descry {

/// Output of every clean-up function.
struct CleanupResult {
  EigenMesh mesh;
  /// Per input vertex: its index in `mesh`, or -1 if it was removed.
  std::vector<Index> vertex_map;
  /// Per output face: the input face it came from.
  std::vector<Index> face_map;
  Index removed_vertices = 0;  ///< input vertices without their own output vertex
  Index removed_faces = 0;     ///< input faces not in the output
};

namespace detail {

/// \throws InvalidMeshError for non-finite coordinates or indices out of range (repeated indices
/// are allowed: removing them is part of clean-up).
template <TriangleMesh M>
EigenMesh checked_copy(const M& mesh, const char* who) {
  EigenMesh m;
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  m.V.resize(nv, 3);
  m.F.resize(nf, 3);
  for (Index v = 0; v < nv; ++v) {
    const Vector3 p = position(mesh, v);
    if (!p.allFinite())
      throw InvalidMeshError(
          std::string(who) + ": vertex " + std::to_string(v) + " has a non-finite coordinate", {v});
    m.V.row(v) = p.transpose();
  }
  for (Index f = 0; f < nf; ++f) {
    const std::array<Index, 3> t = face(mesh, f);
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || t[k] >= nv)
        throw InvalidMeshError(std::string(who) + ": face " + std::to_string(f) + " has vertex index " +
                                   std::to_string(t[k]) + " outside [0, " + std::to_string(nv) + ")",
                               {f});
      m.F(f, k) = t[k];
    }
  }
  return m;
}

inline CleanupResult identity(EigenMesh m) {
  CleanupResult r;
  r.vertex_map.resize(static_cast<std::size_t>(m.V.rows()));
  for (Index v = 0; v < m.V.rows(); ++v) r.vertex_map[v] = v;
  r.face_map.resize(static_cast<std::size_t>(m.F.rows()));
  for (Index f = 0; f < m.F.rows(); ++f) r.face_map[f] = f;
  r.mesh = std::move(m);
  return r;
}

/// Keeps the faces with keep[f] (vertices untouched).
inline CleanupResult filter_faces(const EigenMesh& m, const std::vector<char>& keep) {
  CleanupResult r;
  r.vertex_map.resize(static_cast<std::size_t>(m.V.rows()));
  for (Index v = 0; v < m.V.rows(); ++v) r.vertex_map[v] = v;
  for (Index f = 0; f < m.F.rows(); ++f)
    if (keep[f]) r.face_map.push_back(f);
  r.mesh.V = m.V;
  r.mesh.F.resize(static_cast<Index>(r.face_map.size()), 3);
  for (std::size_t i = 0; i < r.face_map.size(); ++i)
    r.mesh.F.row(static_cast<Index>(i)) = m.F.row(r.face_map[i]);
  r.removed_faces = static_cast<Index>(m.F.rows()) - static_cast<Index>(r.face_map.size());
  return r;
}

/// Keeps the vertices with keep[v], renumbering faces (which must only use kept vertices).
inline CleanupResult filter_vertices(const EigenMesh& m, const std::vector<char>& keep) {
  CleanupResult r;
  r.vertex_map.assign(static_cast<std::size_t>(m.V.rows()), -1);
  Index n = 0;
  for (Index v = 0; v < m.V.rows(); ++v)
    if (keep[v]) r.vertex_map[v] = n++;
  r.mesh.V.resize(n, 3);
  for (Index v = 0; v < m.V.rows(); ++v)
    if (keep[v]) r.mesh.V.row(r.vertex_map[v]) = m.V.row(v);
  r.mesh.F.resize(m.F.rows(), 3);
  for (Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) r.mesh.F(f, k) = r.vertex_map[m.F(f, k)];
  r.face_map.resize(static_cast<std::size_t>(m.F.rows()));
  for (Index f = 0; f < m.F.rows(); ++f) r.face_map[f] = f;
  r.removed_vertices = static_cast<Index>(m.V.rows()) - n;
  return r;
}

/// Applies `step` (computed on first.mesh) after `first`, composing the maps.
inline CleanupResult compose(const CleanupResult& first, CleanupResult step) {
  CleanupResult r;
  r.vertex_map.resize(first.vertex_map.size());
  for (std::size_t i = 0; i < first.vertex_map.size(); ++i)
    r.vertex_map[i] = first.vertex_map[i] < 0 ? -1 : step.vertex_map[first.vertex_map[i]];
  r.face_map.resize(step.face_map.size());
  for (std::size_t j = 0; j < step.face_map.size(); ++j) r.face_map[j] = first.face_map[step.face_map[j]];
  r.removed_vertices = first.removed_vertices + step.removed_vertices;
  r.removed_faces = first.removed_faces + step.removed_faces;
  r.mesh = std::move(step.mesh);
  return r;
}

struct CellHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (const std::int64_t c : k) h = (h ^ static_cast<std::uint64_t>(c)) * 0x100000001b3ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

}  // namespace detail

/// Options of weld_vertices().
struct WeldOptions {
  /// Vertices closer than this (metres, Euclidean) are merged; 0 merges exact duplicates only.
  double tolerance = 0.0;
};

/// Merges duplicate vertices. Greedy in vertex order: each vertex joins the first earlier kept
/// vertex within `tolerance` (nearest, found through a hash grid of cell size 2 * tolerance),
/// else is kept;
/// kept vertices keep their position. Faces are renumbered, never removed, so faces may come out
/// degenerate (follow with drop_degenerate_faces, or use clean_mesh). Expected O(V).
/// \throws InvalidMeshError for non-finite coordinates or out-of-range indices;
///         InvalidArgument for a negative or NaN tolerance, or one so small relative to the
///         coordinates that grid cells cannot be indexed.
template <TriangleMesh M>
CleanupResult weld_vertices(const M& mesh, const WeldOptions& opts = {}) {
  if (!(opts.tolerance >= 0) || !std::isfinite(opts.tolerance))
    throw InvalidArgument("weld_vertices: tolerance must be finite and >= 0");
  const EigenMesh m = detail::checked_copy(mesh, "weld_vertices");
  const Index nv = static_cast<Index>(m.V.rows());
  std::vector<char> keep(static_cast<std::size_t>(nv), 0);
  std::vector<Index> rep(static_cast<std::size_t>(nv));  // input vertex -> kept input vertex
  using Cell = std::array<std::int64_t, 3>;
  // Cell -> first kept vertex in it; further kept vertices of the cell chain through `next`.
  std::unordered_map<Cell, Index, detail::CellHash> grid;
  grid.reserve(static_cast<std::size_t>(nv));
  std::vector<Index> next(static_cast<std::size_t>(nv), -1);
  const double tol = opts.tolerance;
  // Cells are 2 * tol wide: a point's tol-ball then overlaps at most 2 cells per axis, the one
  // it is in and the neighbour on the side of the half it sits in, so 8 cells are searched.
  const double cell = 2 * tol;
  if (tol > 0) {
    const double max_abs = m.V.rows() ? m.V.cwiseAbs().maxCoeff() : 0.0;
    if (max_abs / cell > 1e15)
      throw InvalidArgument("weld_vertices: tolerance too small for the coordinate range");
  }
  for (Index v = 0; v < nv; ++v) {
    const Vector3 p = m.V.row(v).transpose();
    if (tol == 0) {
      // Exact: the cell key is the bit pattern (with -0.0 folded onto 0.0).
      const Cell key{std::bit_cast<std::int64_t>(p.x() + 0.0), std::bit_cast<std::int64_t>(p.y() + 0.0),
                     std::bit_cast<std::int64_t>(p.z() + 0.0)};
      const auto [it, inserted] = grid.try_emplace(key, v);
      keep[v] = inserted;
      rep[v] = it->second;
      continue;
    }
    Cell c;
    std::array<std::int64_t, 3> side;
    for (int k = 0; k < 3; ++k) {
      const double q = p[k] / cell, f = std::floor(q);
      c[k] = static_cast<std::int64_t>(f);
      side[k] = q - f < 0.5 ? -1 : 1;
    }
    Index found = -1;
    double best = tol * tol;
    for (int corner = 0; corner < 8; ++corner) {
      const Cell n{c[0] + ((corner & 1) ? side[0] : 0), c[1] + ((corner & 2) ? side[1] : 0),
                   c[2] + ((corner & 4) ? side[2] : 0)};
      const auto it = grid.find(n);
      if (it == grid.end()) continue;
      for (Index w = it->second; w >= 0; w = next[w]) {
        const double d2 = (m.V.row(w).transpose() - p).squaredNorm();
        if (d2 <= best && (found < 0 || d2 < best || w < found)) {
          best = d2;
          found = w;
        }
      }
    }
    if (found < 0) {
      const auto [it, inserted] = grid.try_emplace(c, v);
      if (!inserted) {  // prepend to the cell's chain
        next[v] = it->second;
        it->second = v;
      }
      keep[v] = 1;
      rep[v] = v;
    } else {
      rep[v] = found;
    }
  }
  CleanupResult r = detail::filter_vertices(m, keep);  // faces still name merged vertices
  for (Index v = 0; v < nv; ++v) r.vertex_map[v] = r.vertex_map[rep[v]];
  for (Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) r.mesh.F(f, k) = r.vertex_map[m.F(f, k)];
  return r;
}

/// Drops faces that repeat a vertex or whose 2 * area / (longest edge)^2 is below `tolerance`
/// (zero-area, needle and cap faces; the criterion of validate()). Vertices are kept.
/// \throws InvalidMeshError for non-finite coordinates or out-of-range indices.
template <TriangleMesh M>
CleanupResult drop_degenerate_faces(const M& mesh, double tolerance = 1e-12) {
  const EigenMesh m = detail::checked_copy(mesh, "drop_degenerate_faces");
  std::vector<char> keep(static_cast<std::size_t>(m.F.rows()), 1);
  for (Index f = 0; f < m.F.rows(); ++f) {
    const Index a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    if (a == b || b == c || a == c) {
      keep[f] = 0;
      continue;
    }
    const Vector3 pa = m.V.row(a), pb = m.V.row(b), pc = m.V.row(c);
    const double l2 = std::max({(pb - pa).squaredNorm(), (pc - pb).squaredNorm(), (pa - pc).squaredNorm()});
    if (!((pb - pa).cross(pc - pa).norm() > tolerance * l2)) keep[f] = 0;
  }
  return detail::filter_faces(m, keep);
}

/// Drops faces with the same vertex set as an earlier face (whatever their orientation); the
/// first occurrence is kept. Vertices are kept.
/// \throws InvalidMeshError for non-finite coordinates or out-of-range indices.
template <TriangleMesh M>
CleanupResult drop_duplicate_faces(const M& mesh) {
  const EigenMesh m = detail::checked_copy(mesh, "drop_duplicate_faces");
  const Index nf = static_cast<Index>(m.F.rows());
  std::vector<std::pair<std::array<Index, 3>, Index>> keys(static_cast<std::size_t>(nf));
  for (Index f = 0; f < nf; ++f) {
    std::array<Index, 3> t{m.F(f, 0), m.F(f, 1), m.F(f, 2)};
    std::sort(t.begin(), t.end());
    keys[f] = {t, f};
  }
  std::sort(keys.begin(), keys.end());
  std::vector<char> keep(static_cast<std::size_t>(nf), 1);
  for (std::size_t i = 1; i < keys.size(); ++i)
    if (keys[i].first == keys[i - 1].first) keep[keys[i].second] = 0;
  return detail::filter_faces(m, keep);
}

/// Removes vertices no face references and renumbers the faces.
/// \throws InvalidMeshError for non-finite coordinates or out-of-range indices.
template <TriangleMesh M>
CleanupResult remove_unreferenced_vertices(const M& mesh) {
  const EigenMesh m = detail::checked_copy(mesh, "remove_unreferenced_vertices");
  std::vector<char> used(static_cast<std::size_t>(m.V.rows()), 0);
  for (Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) used[m.F(f, k)] = 1;
  return detail::filter_vertices(m, used);
}

/// How keep_largest_component() measures a component.
enum class ComponentMeasure { area, face_count };

/// Keeps the largest connected component (faces joined through shared vertices) by total area
/// or by face count, ties going to the component of the lowest vertex index; removes the other
/// components' faces and every vertex not used by the kept faces.
/// \throws InvalidMeshError for non-finite coordinates or out-of-range indices.
template <TriangleMesh M>
CleanupResult keep_largest_component(const M& mesh, ComponentMeasure by = ComponentMeasure::area) {
  const EigenMesh m = detail::checked_copy(mesh, "keep_largest_component");
  const Index nv = static_cast<Index>(m.V.rows()), nf = static_cast<Index>(m.F.rows());
  if (nf == 0) return remove_unreferenced_vertices(m);
  UnionFind uf(nv);
  for (Index f = 0; f < nf; ++f) {
    uf.unite(m.F(f, 0), m.F(f, 1));
    uf.unite(m.F(f, 1), m.F(f, 2));
  }
  std::vector<double> size(static_cast<std::size_t>(nv), 0.0);
  std::vector<char> has_face(static_cast<std::size_t>(nv), 0);
  for (Index f = 0; f < nf; ++f) {
    const Vector3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    const Index root = uf.find(m.F(f, 0));
    size[root] += by == ComponentMeasure::area ? 0.5 * (b - a).cross(c - a).norm() : 1.0;
    has_face[root] = 1;
  }
  Index best = -1;
  for (Index v = 0; v < nv; ++v)  // roots are the smallest vertex of their set, so ties pick the lowest
    if (has_face[v] && uf.find(v) == v && (best < 0 || size[v] > size[best])) best = v;
  std::vector<char> keep(static_cast<std::size_t>(nf), 0);
  for (Index f = 0; f < nf; ++f) keep[f] = uf.find(m.F(f, 0)) == best;
  const CleanupResult faces = detail::filter_faces(m, keep);
  return detail::compose(faces, remove_unreferenced_vertices(faces.mesh));
}

/// Options of clean_mesh(); each step can be switched off.
struct CleanOptions {
  bool weld = true;
  double weld_tolerance = 0.0;  ///< metres; 0 = exact duplicates
  bool drop_degenerate = true;
  double degenerate_tolerance = 1e-12;
  bool drop_duplicates = true;
  bool remove_unreferenced = true;
  bool keep_largest = false;
  ComponentMeasure largest_by = ComponentMeasure::area;
};

/// Weld, drop degenerate faces, drop duplicate faces, (keep the largest component,) remove
/// unreferenced vertices, in this order, with maps composed back to the input.
/// \throws as the individual steps.
template <TriangleMesh M>
CleanupResult clean_mesh(const M& mesh, const CleanOptions& opts = {}) {
  CleanupResult r = detail::identity(detail::checked_copy(mesh, "clean_mesh"));
  if (opts.weld) r = detail::compose(r, weld_vertices(r.mesh, {.tolerance = opts.weld_tolerance}));
  if (opts.drop_degenerate) r = detail::compose(r, drop_degenerate_faces(r.mesh, opts.degenerate_tolerance));
  if (opts.drop_duplicates) r = detail::compose(r, drop_duplicate_faces(r.mesh));
  if (opts.keep_largest) r = detail::compose(r, keep_largest_component(r.mesh, opts.largest_by));
  if (opts.remove_unreferenced) r = detail::compose(r, remove_unreferenced_vertices(r.mesh));
  return r;
}

}  // namespace descry
