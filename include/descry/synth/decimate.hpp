// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Edge-collapse decimation of a closed 2-manifold to an exact vertex count, with quadric error
/// metrics (Garland & Heckbert 1997) plus an edge-length term that keeps triangles of similar
/// size. Topology is preserved: a collapse is only done when the link condition holds (the two
/// end vertices share exactly the two opposite vertices of the edge's faces), so a closed
/// genus-g manifold stays a closed genus-g manifold. Collapses that flip or badly squash an
/// adjacent triangle are refused.
///
/// Cost O(E log E); deterministic (ties broken by vertex ids).

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <queue>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry::synth {

struct DecimateOptions {
  Index target_vertices = 1000;  ///< stop at this many vertices (>= 4)
  /// Weight of the squared edge length against the quadric error (both m^2); larger values give
  /// more uniform triangles, 0 pure QEM.
  double length_weight = 0.05;
  /// Smallest allowed triangle quality 4*sqrt(3)*area / sum of squared edges (1 = equilateral).
  double min_quality = 0.08;
  /// Largest allowed normal rotation of an adjacent triangle, as a cosine.
  double min_normal_cos = 0.3;
};

namespace detail {

// Garland-Heckbert quadrics: per vertex, the area-weighted sum of its faces' plane quadrics.
inline std::vector<Eigen::Matrix4d> vertex_quadrics(const std::vector<Vector3>& P,
                                                    const std::vector<std::array<Index, 3>>& F) {
  std::vector<Eigen::Matrix4d> Q(P.size(), Eigen::Matrix4d::Zero());
  for (std::size_t f = 0; f < F.size(); ++f) {
    const Vector3 n2 = (P[F[f][1]] - P[F[f][0]]).cross(P[F[f][2]] - P[F[f][0]]);
    const double len = n2.norm();
    if (len <= 0) continue;
    const Vector3 n = n2 / len;
    Eigen::Vector4d pl(n.x(), n.y(), n.z(), -n.dot(P[F[f][0]]));
    const Eigen::Matrix4d K = 0.5 * len * pl * pl.transpose();  // area-weighted
    for (Index v : F[f]) Q[v] += K;
  }
  return Q;
}

// The quadric's squared distance at x (clamped at 0 against rounding).
inline double quadric_error(const Eigen::Matrix4d& q, const Vector3& x) {
  const Eigen::Vector4d h(x.x(), x.y(), x.z(), 1.0);
  return std::max(0.0, h.dot(q * h));
}

// Triangle quality in [0, 1]: 1 for equilateral, 0 for degenerate.
inline double triangle_quality(const Vector3& a, const Vector3& b, const Vector3& c) {
  const double s = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return s > 0 ? 2.0 * std::sqrt(3.0) * (b - a).cross(c - a).norm() / s : 0.0;
}

// Whether moving u and v to `target` keeps every surviving face of theirs unflipped (normal
// turned by less than acos(min_normal_cos)) and not worse than min_quality (unless it already was).
inline bool collapse_keeps_shape(const std::vector<Vector3>& P, const std::vector<std::array<Index, 3>>& F,
                                 const std::vector<std::vector<Index>>& vf, Index u, Index v,
                                 const std::array<Index, 2>& shared, const Vector3& target,
                                 double min_quality, double min_normal_cos) {
  for (Index x : {u, v})
    for (Index f : vf[x]) {
      if (f == shared[0] || f == shared[1]) continue;
      std::array<Vector3, 3> before, after;
      for (int k = 0; k < 3; ++k) {
        before[k] = P[F[f][k]];
        after[k] = (F[f][k] == u || F[f][k] == v) ? target : P[F[f][k]];
      }
      const Vector3 n0 = (before[1] - before[0]).cross(before[2] - before[0]);
      const Vector3 n1 = (after[1] - after[0]).cross(after[2] - after[0]);
      const double l0 = n0.norm(), l1 = n1.norm();
      if (!(l1 > 0) || (l0 > 0 && n0.dot(n1) < min_normal_cos * l0 * l1)) return false;
      const double q1 = triangle_quality(after[0], after[1], after[2]);
      if (q1 < min_quality && q1 < triangle_quality(before[0], before[1], before[2])) return false;
    }
  return true;
}

// The vertices sharing a face with x, sorted, into `out`.
inline void vertex_neighbours(const std::vector<std::array<Index, 3>>& F,
                              const std::vector<std::vector<Index>>& vf, Index x, std::vector<Index>& out) {
  out.clear();
  for (Index f : vf[x])
    for (Index w : F[f])
      if (w != x) out.push_back(w);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

// The surviving vertices (in their original order) and faces as a mesh.
inline EigenMesh compact_mesh(const std::vector<Vector3>& P, const std::vector<std::array<Index, 3>>& F,
                              const std::vector<char>& vert_alive, const std::vector<char>& face_alive,
                              const std::vector<std::vector<Index>>& vf) {
  const Index nv = static_cast<Index>(P.size()), nf = static_cast<Index>(F.size());
  std::vector<Index> remap(static_cast<std::size_t>(nv), -1);
  Index n = 0;
  for (Index v = 0; v < nv; ++v)
    if (vert_alive[v] && !vf[v].empty()) remap[v] = n++;
  EigenMesh out;
  out.V.resize(n, 3);
  for (Index v = 0; v < nv; ++v)
    if (remap[v] >= 0) out.V.row(remap[v]) = P[v].transpose();
  Index m = 0;
  for (Index f = 0; f < nf; ++f) m += face_alive[f];
  out.F.resize(m, 3);
  Index g = 0;
  for (Index f = 0; f < nf; ++f)
    if (face_alive[f]) {
      for (int k = 0; k < 3; ++k) out.F(g, k) = remap[F[f][k]];
      ++g;
    }
  return out;
}

/// Best position `best` and cost of collapsing edge (pu, pv) with summed quadric `q`: the
/// quadric's optimum when it is well conditioned and stays within an edge length of the edge's
/// midpoint, else the cheapest of the midpoint and the two ends; plus `length_weight` times the
/// squared edge length (which favours short edges on flat regions).
inline double collapse_optimum(const Eigen::Matrix4d& q, const Vector3& pu, const Vector3& pv,
                               double length_weight, Vector3& best) {
  const Eigen::Matrix3d A = q.topLeftCorner<3, 3>();
  const Vector3 b = q.topRightCorner<3, 1>();
  best = 0.5 * (pu + pv);
  double best_cost = quadric_error(q, best);
  Eigen::Matrix3d inv;
  double det = 0;
  bool invertible = false;
  const double tr = A.trace();
  A.computeInverseAndDetWithCheck(inv, det, invertible, 1e-9 * tr * tr * tr + 1e-300);
  if (invertible) {
    const Vector3 x = -inv * b;
    const double elen = (pu - pv).norm();
    if (std::isfinite(x.x()) && (x - 0.5 * (pu + pv)).norm() < elen) {
      const double c = quadric_error(q, x);
      if (c < best_cost) {
        best_cost = c;
        best = x;
      }
    }
  }
  for (const Vector3& x : {pu, pv}) {
    const double c = quadric_error(q, x);
    if (c < best_cost) {
      best_cost = c;
      best = x;
    }
  }
  return best_cost + length_weight * (pu - pv).squaredNorm();
}

/// The link condition of edge (u, v): exactly two faces share it (returned in `shared`) and the
/// two ends' common neighbours are exactly those faces' opposite vertices, so the collapse keeps
/// the surface a manifold. `nu`, `nv`, `common` are scratch buffers.
inline bool collapse_keeps_topology(const std::vector<std::array<Index, 3>>& F,
                                    const std::vector<std::vector<Index>>& vf, Index u, Index v,
                                    std::array<Index, 2>& shared, std::vector<Index>& nu,
                                    std::vector<Index>& nv, std::vector<Index>& common) {
  int ns = 0;
  for (Index f : vf[u])
    if (F[f][0] == v || F[f][1] == v || F[f][2] == v) {
      if (ns < 2) shared[ns] = f;
      ++ns;
    }
  if (ns != 2) return false;
  vertex_neighbours(F, vf, u, nu);
  vertex_neighbours(F, vf, v, nv);
  common.clear();
  std::set_intersection(nu.begin(), nu.end(), nv.begin(), nv.end(), std::back_inserter(common));
  auto opposite = [&](Index f) {
    for (Index w : F[f])
      if (w != u && w != v) return w;
    return Index{-1};
  };
  const Index o0 = opposite(shared[0]), o1 = opposite(shared[1]);
  return common.size() == 2 && ((common[0] == o0 && common[1] == o1) || (common[0] == o1 && common[1] == o0));
}

/// Collapses v into u: the two `shared` faces die and leave their vertices' face lists, v's faces
/// are renamed to u and move to u's list.
inline void collapse_edge(std::vector<std::array<Index, 3>>& F, std::vector<std::vector<Index>>& vf,
                          std::vector<char>& face_alive, Index u, Index v,
                          const std::array<Index, 2>& shared) {
  for (Index f : shared) {
    face_alive[f] = 0;
    for (Index w : F[f]) {
      auto& L = vf[w];
      L.erase(std::remove(L.begin(), L.end(), f), L.end());
    }
  }
  for (Index f : vf[v]) {
    for (Index& w : F[f])
      if (w == v) w = u;
    vf[u].push_back(f);
  }
  vf[v].clear();
}

}  // namespace detail

/// Collapses edges of a closed manifold mesh until `target_vertices` remain (or no legal
/// collapse is left). Vertices are renumbered in their original order.
/// \throws InvalidArgument if target_vertices < 4.
inline EigenMesh decimate(const EigenMesh& in, const DecimateOptions& opt = {}) {
  if (opt.target_vertices < 4) throw InvalidArgument("decimate: target_vertices must be at least 4");
  const Index nv = num_vertices(in), nf = num_faces(in);
  if (nv <= opt.target_vertices) return in;
  std::vector<Vector3> P(static_cast<std::size_t>(nv));
  for (Index v = 0; v < nv; ++v) P[v] = in.V.row(v).transpose();
  std::vector<std::array<Index, 3>> F(static_cast<std::size_t>(nf));
  for (Index f = 0; f < nf; ++f) F[f] = {in.F(f, 0), in.F(f, 1), in.F(f, 2)};
  std::vector<char> face_alive(static_cast<std::size_t>(nf), 1), vert_alive(static_cast<std::size_t>(nv), 1);
  std::vector<std::vector<Index>> vf(static_cast<std::size_t>(nv));
  for (Index f = 0; f < nf; ++f)
    for (Index v : F[f]) vf[v].push_back(f);
  std::vector<Eigen::Matrix4d> Q = detail::vertex_quadrics(P, F);
  std::vector<std::uint32_t> stamp(static_cast<std::size_t>(nv), 0);

  struct Cand {
    double cost;
    Index u, v;
    std::uint32_t su, sv;  // stamps: the entry is stale once either end changed
  };
  struct Worse {
    bool operator()(const Cand& a, const Cand& b) const {
      if (a.cost != b.cost) return a.cost > b.cost;
      if (a.u != b.u) return a.u > b.u;
      return a.v > b.v;
    }
  };
  std::priority_queue<Cand, std::vector<Cand>, Worse> heap;
  auto optimum = [&](Index u, Index v, Vector3& best) {
    return detail::collapse_optimum(Q[u] + Q[v], P[u], P[v], opt.length_weight, best);
  };
  auto evaluate = [&](Index u, Index v) {
    Vector3 x;
    const double cost = optimum(u, v, x);
    return Cand{cost, std::min(u, v), std::max(u, v), stamp[std::min(u, v)], stamp[std::max(u, v)]};
  };
  for (Index f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const Index a = F[f][k], b = F[f][(k + 1) % 3];
      if (a < b) heap.push(evaluate(a, b));  // each interior edge once (the a<b half-edge)
    }
  std::vector<Index> nu, nvv;
  Index alive = nv;
  std::vector<Index> common;
  double min_quality = opt.min_quality, min_normal_cos = opt.min_normal_cos;
  // Refused collapses leave the queue; when it runs dry the checks are relaxed and every edge is
  // queued again (a few rounds), so slivers of the marching output cannot stall the reduction.
  for (int round = 0; round < 4 && alive > opt.target_vertices; ++round) {
    if (round > 0) {
      min_quality *= 0.3;
      min_normal_cos = round == 3 ? 0.0 : min_normal_cos * 0.5;
      for (Index f = 0; f < nf; ++f)
        if (face_alive[f])
          for (int k = 0; k < 3; ++k) {
            const Index a = F[f][k], b = F[f][(k + 1) % 3];
            if (a < b) heap.push(evaluate(a, b));
          }
    }
    while (alive > opt.target_vertices && !heap.empty()) {
      const Cand c = heap.top();
      heap.pop();
      const Index u = c.u, v = c.v;
      if (!vert_alive[u] || !vert_alive[v] || stamp[u] != c.su || stamp[v] != c.sv) continue;
      Vector3 target;
      optimum(u, v, target);
      // Faces on the edge and the link condition.
      std::array<Index, 2> shared{-1, -1};
      if (!detail::collapse_keeps_topology(F, vf, u, v, shared, nu, nvv, common)) continue;
      // Geometric checks on the triangles that survive.
      if (!detail::collapse_keeps_shape(P, F, vf, u, v, shared, target, min_quality, min_normal_cos))
        continue;
      // Collapse v into u.
      detail::collapse_edge(F, vf, face_alive, u, v, shared);
      vert_alive[v] = 0;
      --alive;
      P[u] = target;
      Q[u] += Q[v];
      ++stamp[u];
      detail::vertex_neighbours(F, vf, u, nu);
      for (Index w : nu) heap.push(evaluate(u, w));
    }
  }
  return detail::compact_mesh(P, F, vert_alive, face_alive, vf);
}

}  // namespace descry::synth
