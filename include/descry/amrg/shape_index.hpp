// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Per-vertex discrete curvatures and Koenderink's shape index, for the curvature histogram of
/// Tung and Schmitt's aMRG (their code: "local gaussian curvature + 10 x diffusion").
///
/// - Gaussian curvature K_i = (2 pi - sum of corner angles at i) / A_i (angle defect; pi instead
///   of 2 pi on boundary vertices), A_i = one third of the incident triangle areas, 1/m^2.
/// - Mean curvature H_i = 1/2 (Kn_i . n_i), with the mean-curvature normal
///   Kn_i = (1/A_i) sum_j 1/2 (cot a_ij + cot b_ij) (x_i - x_j) (Meyer et al. 2003) and n_i the
///   area-weighted vertex normal; positive on convex parts of an outward-oriented surface, 1/m.
/// - `diffusion_passes` rounds of area-weighted one-ring averaging smooth H and K (noise of
///   polygonised or scanned meshes), each x_i <- (A_i x_i + sum_j A_j x_j) / (A_i + sum_j A_j).
/// - Principal curvatures k1,2 = H +- sqrt(max(H^2 - K, 0)), shape index
///   s = (2/pi) atan2(k1 + k2, k1 - k2) in [-1, 1]: +1 convex cap, 0.5 ridge, 0 saddle (and flat),
///   -0.5 rut, -1 concave cup. Scale invariant (a ratio of curvatures), rigid-motion invariant.

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/mesh/adjacency.hpp"
#include "descry/mesh/check.hpp"

namespace descry {

/// Options of vertex_curvatures().
struct CurvatureOptions {
  /// Rounds of one-ring area-weighted averaging of H and K (>= 0).
  Index diffusion_passes = 10;
};

/// Per-vertex curvatures.
struct VertexCurvatures {
  VertexField mean;         ///< H, 1/m
  VertexField gaussian;     ///< K, 1/m^2
  VertexField shape_index;  ///< s in [-1, 1]
};

/// Koenderink's shape index of one (H, K) pair; 0 for a flat point.
inline Scalar shape_index(Scalar H, Scalar K) {
  const Scalar d = std::sqrt(std::max(H * H - K, Scalar{0}));
  const Scalar k1 = H + d, k2 = H - d;
  if (k1 + k2 == 0 && k1 - k2 == 0) return 0;
  return 2.0 / std::numbers::pi * std::atan2(k1 + k2, k1 - k2);
}

/// Curvatures of every vertex (see the file comment). Vertices in no face get 0.
/// \throws InvalidMeshError as check_mesh; InvalidArgument for negative diffusion_passes.
template <TriangleMesh M>
VertexCurvatures vertex_curvatures(const M& mesh, const CurvatureOptions& opts = {}) {
  check_mesh(mesh, "vertex_curvatures");
  if (opts.diffusion_passes < 0) throw InvalidArgument("vertex_curvatures: diffusion_passes must be >= 0");
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  std::vector<Vector3> P(static_cast<std::size_t>(nv));
  for (Index v = 0; v < nv; ++v) P[v] = position(mesh, v);
  VertexField area = VertexField::Zero(nv), angle = VertexField::Zero(nv);
  std::vector<Vector3> kn(static_cast<std::size_t>(nv), Vector3::Zero()),
      normal(static_cast<std::size_t>(nv), Vector3::Zero());
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    const Vector3 cr = (P[t[1]] - P[t[0]]).cross(P[t[2]] - P[t[0]]);
    const Scalar A = 0.5 * cr.norm();
    for (int k = 0; k < 3; ++k) {
      const Index i = t[k], j = t[(k + 1) % 3], l = t[(k + 2) % 3];
      area[i] += A / 3.0;
      normal[i] += cr;  // |cr| = 2A: area weighting
      const Vector3 u = P[j] - P[i], w = P[l] - P[i];
      const Scalar nu = u.norm(), nw = w.norm();
      if (nu > 0 && nw > 0) angle[i] += std::acos(std::clamp(u.dot(w) / (nu * nw), -1.0, 1.0));
      // Corner i is opposite edge (j, l): it contributes cot(i) / 2 to that edge's weight.
      const Scalar s = u.cross(w).norm();
      if (s > 0) {
        const Scalar cot = u.dot(w) / s;
        kn[j] += 0.5 * cot * (P[j] - P[l]);
        kn[l] += 0.5 * cot * (P[l] - P[j]);
      }
    }
  }
  const MeshAdjacency adj = build_adjacency(mesh);
  std::vector<char> on_boundary(static_cast<std::size_t>(nv), 0);
  for (Index e = 0; e < adj.num_edges(); ++e)
    if (adj.faces_of_edge(e).size() == 1) on_boundary[adj.edges(e, 0)] = on_boundary[adj.edges(e, 1)] = 1;
  VertexCurvatures out;
  out.mean = VertexField::Zero(nv);
  out.gaussian = VertexField::Zero(nv);
  for (Index v = 0; v < nv; ++v) {
    if (!(area[v] > 0)) continue;
    const Scalar full = on_boundary[v] ? std::numbers::pi : 2 * std::numbers::pi;
    out.gaussian[v] = (full - angle[v]) / area[v];
    const Scalar nn = normal[v].norm();
    out.mean[v] = nn > 0 ? 0.5 * kn[v].dot(normal[v] / nn) / area[v] : 0.0;
  }
  for (Index pass = 0; pass < opts.diffusion_passes; ++pass) {
    VertexField H = out.mean, K = out.gaussian;
    for (Index v = 0; v < nv; ++v) {
      Scalar w = area[v], h = area[v] * out.mean[v], g = area[v] * out.gaussian[v];
      for (Index u : adj.neighbors(v)) {
        w += area[u];
        h += area[u] * out.mean[u];
        g += area[u] * out.gaussian[u];
      }
      if (w > 0) {
        H[v] = h / w;
        K[v] = g / w;
      }
    }
    out.mean.swap(H);
    out.gaussian.swap(K);
  }
  out.shape_index.resize(nv);
  for (Index v = 0; v < nv; ++v) out.shape_index[v] = shape_index(out.mean[v], out.gaussian[v]);
  return out;
}

}  // namespace descry
