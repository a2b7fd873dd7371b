// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// From an implicit solid to a mesh with a chosen vertex count: marching tetrahedra on a grid
/// fine enough for the topology (and a few times denser than the target), the largest
/// component, edge-collapse decimation to the exact target, then a few passes of tangential
/// relaxation with projection back onto the implicit surface (even triangles, vertices on the
/// true surface). The result of a genus-0 solid is a closed 2-manifold sphere.

#include <algorithm>
#include <cmath>

#include "descry/mesh/adjacency.hpp"
#include "descry/synth/decimate.hpp"
#include "descry/synth/implicit.hpp"
#include "descry/synth/polygonize.hpp"
#include "descry/synth/topology.hpp"

namespace descry::synth {

struct SurfaceMeshOptions {
  Index target_vertices = 1000;  ///< vertices of the result (0: no decimation)
  /// Coarsest grid spacing, metres: must resolve the thinnest part (about half its radius).
  double max_cell = 0.012;
  /// Marching output is aimed at this many times the target before decimation.
  double oversampling = 4.0;
  int relax_iterations = 4;               ///< tangential smoothing + projection passes
  double relax_step = 0.5;                ///< fraction of the move to the neighbour centroid
  Vector3 grid_offset = Vector3::Zero();  ///< grid jitter in cells (different connectivity per call)
  long long max_grid_points = 200'000'000;
  DecimateOptions decimation{};  ///< target_vertices is overwritten
};

/// Pulls p onto the zero set of s by Newton steps along the gradient.
inline Vector3 project_to_surface(const ImplicitSurface& s, Vector3 p, int steps = 2) {
  for (int i = 0; i < steps; ++i) {
    const double f = s.value(p);
    const Vector3 g = s.gradient(p);
    const double g2 = g.squaredNorm();
    if (!(g2 > 1e-12)) break;
    p -= (f / g2) * g;
  }
  return p;
}

/// Tangential Laplacian relaxation with projection (connectivity unchanged). A vertex move that
/// would flip an incident triangle is undone.
inline void relax_on_surface(EigenMesh& m, const ImplicitSurface& s, int iterations, double step) {
  if (iterations <= 0 || num_faces(m) == 0) return;
  const MeshAdjacency A = build_adjacency(m);
  const Index nv = num_vertices(m);
  for (int it = 0; it < iterations; ++it) {
    VertexMatrix next = m.V;
    for (Index v = 0; v < nv; ++v) {
      const auto nb = A.neighbors(v);
      if (nb.empty()) continue;
      Vector3 c = Vector3::Zero();
      for (Index w : nb) c += m.V.row(w).transpose();
      c /= static_cast<double>(nb.size());
      const Vector3 p = m.V.row(v).transpose();
      const Vector3 g = s.gradient(p);
      const double g2 = g.squaredNorm();
      Vector3 d = c - p;
      if (g2 > 1e-12) d -= (d.dot(g) / g2) * g;
      Vector3 q = p + step * d;
      // One Newton step back to the surface with the gradient just computed.
      if (g2 > 1e-12) q -= (s.value(q) / g2) * g;
      next.row(v) = q.transpose();
    }
    // Undo moves around triangles that flipped.
    for (Index f = 0; f < num_faces(m); ++f) {
      const Vector3 a0 = m.V.row(m.F(f, 0)), b0 = m.V.row(m.F(f, 1)), c0 = m.V.row(m.F(f, 2));
      const Vector3 a1 = next.row(m.F(f, 0)), b1 = next.row(m.F(f, 1)), c1 = next.row(m.F(f, 2));
      if ((b0 - a0).cross(c0 - a0).dot((b1 - a1).cross(c1 - a1)) <= 0)
        for (int k = 0; k < 3; ++k) next.row(m.F(f, k)) = m.V.row(m.F(f, k));
    }
    m.V = next;
  }
}

/// The mesh of an implicit solid with `target_vertices` vertices (fewer if the marching output
/// at `max_cell` cannot be refined within `max_grid_points`).
/// \throws InvalidArgument for bad options or an empty solid; ResourceError for a huge grid;
///         NumericalError if the polygonisation is empty (the solid has no interior).
inline EigenMesh surface_mesh(const ImplicitSurface& s, const SurfaceMeshOptions& opt = {}) {
  if (opt.target_vertices != 0 && opt.target_vertices < 4)
    throw InvalidArgument("surface_mesh: target_vertices must be 0 or at least 4");
  if (!(opt.max_cell > 0)) throw InvalidArgument("surface_mesh: max_cell must be positive");
  PolygonizeOptions po;
  po.cell = opt.max_cell;
  po.offset = opt.grid_offset;
  po.max_grid_points = opt.max_grid_points;
  EigenMesh m = largest_component(polygonize(s, po));
  if (num_faces(m) == 0) throw NumericalError("surface_mesh: the implicit solid produced no surface");
  if (opt.target_vertices > 0) {
    const double want = opt.oversampling * static_cast<double>(opt.target_vertices);
    if (num_vertices(m) < want) {
      // Vertex count grows like 1/cell^2.
      po.cell = opt.max_cell * std::sqrt(static_cast<double>(num_vertices(m)) / want);
      m = largest_component(polygonize(s, po));
    }
    DecimateOptions d = opt.decimation;
    d.target_vertices = opt.target_vertices;
    m = decimate(m, d);
  }
  relax_on_surface(m, s, opt.relax_iterations, opt.relax_step);
  // Decimation places vertices at quadric optima, slightly off the true surface: pull them on.
  for (Index v = 0; v < num_vertices(m); ++v)
    m.V.row(v) = project_to_surface(s, m.V.row(v).transpose()).transpose();
  return m;
}

}  // namespace descry::synth
