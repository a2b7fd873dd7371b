// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Fast marching on triangulated surfaces (Kimmel & Sethian, PNAS 1998): the
/// `FastMarchingGeodesics` model of `GeodesicBackend`.
///
/// The front is advanced in increasing distance like Dijkstra, but a vertex C of a triangle ABC
/// whose A and B are both accepted is updated with the planar-wavefront solution through the
/// triangle (the quadratic in docs/algorithms.md, "Geodesics") instead of only along the edges CA, CB. That
/// removes the metrication error of edge-graph distances: the result converges to the surface
/// geodesic distance, at **first order** O(h) in the mesh size h (observed ~1 on icospheres, see
/// tests/geodesic/fast_marching.test.cpp), where Dijkstra keeps an O(1) relative bias on regular
/// meshes. Planar wavefronts are reproduced exactly.
///
/// Why fast marching as the "accurate" backend: it is exact for plane waves, needs no linear
/// solve (so no factorisation memory and no smoothing parameter t as in the heat method), is
/// monotone and deterministic, handles boundaries and non-closed meshes without special cases,
/// and costs O(N log N) per source like Dijkstra. Exact polyhedral methods (MMP) are O(N^2 log N)
/// in the worst case, which rules them out for 150-source integrals on 100K-vertex meshes.
///
/// Obtuse triangles: the update through a triangle is only causal when the angle at C is at most
/// 90 degrees. For each obtuse corner, preparation unfolds the neighbouring triangles across the
/// opposite edge into the plane of ABC (up to `Options::max_unfold_steps` triangles) until a
/// vertex D is found whose direction from C splits the angle into two acute angles; C is then
/// updated through the two virtual acute triangles (A, D) and (D, B) and along the unfolded
/// segment CD (Kimmel & Sethian §4). If no such D is found (a boundary, a non-manifold edge, or
/// the step bound), C falls back to edge updates in that triangle.
///
/// Degenerate (zero-area) triangles only contribute edge updates: no inf or NaN is produced.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/geodesic/detail/indexed_heap.hpp"
#include "descry/geodesic/geodesic_backend.hpp"
#include "descry/mesh/adjacency.hpp"

namespace descry {

/// Options of `FastMarchingGeodesics`.
struct FastMarchingOptions {
  /// How many triangles the unfolding of an obtuse corner may cross before giving up (then that
  /// corner uses edge updates only). 0 disables unfolding.
  int max_unfold_steps = 12;
};

namespace detail {

/// What the update of vertex C in a triangle (A, B, C) needs besides the arrival times: b = |CA|,
/// a = |CB|, the cosine at C, c2 = |AB|^2 by the law of cosines and sin = sin C; computed once per
/// triangle by fmm_triangle. c2 = 0 marks a triangle that never gives a planar update (a zero
/// side, or an angle of 0 or pi at C).
struct FmmTriangle {
  double b = 0, a = 0, cos = 1, c2 = 0, sin = 0;
};

inline FmmTriangle fmm_triangle(double b, double a, double cos_c) {
  const double sin2 = 1.0 - cos_c * cos_c;
  const double c2 = a * a + b * b - 2.0 * a * b * cos_c;
  const bool valid = sin2 > 0.0 && c2 > 0.0 && a > 0.0 && b > 0.0;
  return {b, a, cos_c, valid ? c2 : 0.0, valid ? std::sqrt(sin2) : 0.0};
}

/// Kimmel-Sethian update of vertex C in the triangle `k` (cosine at C must be >= 0) from the
/// arrival times `ta` at A and `tb` at B. Returns the planar-wavefront arrival time at C, or +inf
/// when the wavefront does not cross the triangle towards C (the caller then uses the edge
/// updates ta + b, tb + a).
inline double fmm_triangle_update(double ta, double tb, const FmmTriangle& k) {
  if (!(k.c2 > 0.0)) return infinity;
  double a = k.a, b = k.b;
  if (tb < ta) {
    std::swap(ta, tb);
    std::swap(a, b);
  }
  const double u = tb - ta;
  const double disc = k.c2 - u * u;  // |AB|^2 - (tb - ta)^2: a planar front needs |tb - ta| < |AB|
  if (!(disc > 0.0)) return infinity;
  // Larger root of c2 t^2 + 2 b u (a cos - b) t + b^2 (u^2 - a^2 sin^2) = 0; its discriminant
  // simplifies to 4 a^2 b^2 sin^2 (c2 - u^2).
  const double t = (b * u * (b - a * k.cos) + a * b * k.sin * std::sqrt(disc)) / k.c2;
  if (!(u < t)) return infinity;
  // Causality: the characteristic through C must enter the triangle between A and B:
  // a cos < b (t - u) / t < a / cos (written without dividing by cos, which may be 0).
  const double r = b * (t - u) / t;
  if (a * k.cos < r && r * k.cos < a) return ta + t;
  return infinity;
}

/// The same update from the triangle's b = |CA|, a = |CB| and `cos_c`, the cosine at C.
inline double fmm_triangle_update(double ta, double tb, double b, double a, double cos_c) {
  return fmm_triangle_update(ta, tb, fmm_triangle(b, a, cos_c));
}

}  // namespace detail

/// Fast-marching geodesics; models `GeodesicBackend`. First-order accurate surface distances.
///
/// Preparation: O(V + F) for the adjacency (counting sorts) plus the unfoldings of obtuse
/// corners; memory about 240 bytes per face. Each query: O(N log N); a `Workspace` holds 17
/// bytes per vertex.
class FastMarchingGeodesics {
 public:
  using Options = FastMarchingOptions;

  /// Per-thread scratch (arrival times, vertex states, heap); reusable across queries.
  class Workspace {
   public:
    Workspace() = default;

   private:
    friend class FastMarchingGeodesics;
    std::vector<double> t_;
    std::vector<std::uint8_t> frozen_;
    detail::IndexedQuaternaryHeap heap_;
  };

  /// Prepares `mesh` (lengths, angles, unfoldings).
  /// \tparam M a model of TriangleMesh.
  /// \throws InvalidMeshError for non-finite coordinates or bad face indices (check_mesh);
  ///         InvalidArgument if `opts.max_unfold_steps < 0`.
  template <TriangleMesh M>
  explicit FastMarchingGeodesics(const M& mesh, Options opts = {}) : opts_(opts) {
    if (opts_.max_unfold_steps < 0)
      throw InvalidArgument("FastMarchingGeodesics: max_unfold_steps must be >= 0");
    const MeshAdjacency adj = build_adjacency(mesh);
    nv_ = adj.num_vertices;
    const Index nf = adj.num_faces;
    P_.resize(static_cast<std::size_t>(nv_));
    for (Index v = 0; v < nv_; ++v) P_[v] = Vector3(position(mesh, v));
    F_.resize(static_cast<std::size_t>(nf));
    for (Index f = 0; f < nf; ++f) F_[f] = face(mesh, f);
    // Corners 3f + k, corner k at vertex F(f, k); its two others follow in the face's order.
    corners_.resize(3 * static_cast<std::size_t>(nf));
    for (Index f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        Corner& cr = corners_[3 * static_cast<std::size_t>(f) + k];
        cr.w = F_[f][k];
        cr.A = F_[f][(k + 1) % 3];
        cr.B = F_[f][(k + 2) % 3];
        const Vector3 &C = P_[cr.w], &A = P_[cr.A], &B = P_[cr.B];
        const double b = (A - C).norm(), a = (B - C).norm();
        cr.tri = detail::fmm_triangle(
            b, a, (a > 0 && b > 0) ? std::clamp((A - C).dot(B - C) / (a * b), -1.0, 1.0) : 1.0);
      }
    vf_offsets_ = adj.vertex_face_offsets;
    vf_others_.resize(2 * adj.vertex_faces.size());
    for (Index v = 0; v < nv_; ++v)
      for (Index j = vf_offsets_[v]; j < vf_offsets_[v + 1]; ++j) {
        const Index f = adj.vertex_faces[j];
        const int k = F_[f][0] == v ? 0 : (F_[f][1] == v ? 1 : 2);
        for (int o = 0; o < 2; ++o) {
          const Index c = 3 * f + (k + 1 + o) % 3;
          vf_others_[2 * static_cast<std::size_t>(j) + o] = {c, corners_[c].w};
        }
      }
    if (opts_.max_unfold_steps > 0) build_unfoldings(adj);
  }

  Index num_vertices() const { return nv_; }
  const Options& options() const { return opts_; }
  /// Number of obtuse corners for which the unfolding found a splitting vertex / did not.
  Index num_unfolded_corners() const { return static_cast<Index>(splits_.size()); }
  Index num_obtuse_corners() const { return num_obtuse_; }

  /// Arrival times (metres) of the front started at all `sources` at once; +inf where unreachable.
  /// \throws InvalidArgument for an empty source list or a source outside [0, #V).
  VertexField distance(std::span<const Index> sources) const { return distance(sources, infinity); }

  /// Same, stopping the front at `radius`: vertices farther are +inf, those within get the values
  /// of the unbounded query. \throws InvalidArgument as above, or for a negative/NaN radius.
  VertexField distance(std::span<const Index> sources, double radius) const {
    Workspace ws;
    return distance(sources, radius, ws);
  }

  VertexField distance(std::span<const Index> sources, double radius, Workspace& ws) const {
    VertexField out(nv_);
    distance_into(sources, radius, ws, std::span<double>(out.data(), static_cast<std::size_t>(nv_)));
    return out;
  }

  /// Writes the #V values into `out`. \throws InvalidArgument as `distance`, or if out.size() != #V.
  void distance_into(std::span<const Index> sources, double radius, Workspace& ws,
                     std::span<double> out) const {
    check_sources(sources, nv_, "FastMarchingGeodesics");
    if (std::isnan(radius) || radius < 0)
      throw InvalidArgument("FastMarchingGeodesics: radius must be >= 0 (got " + std::to_string(radius) +
                            ")");
    if (out.size() != static_cast<std::size_t>(nv_))
      throw InvalidArgument("FastMarchingGeodesics::distance_into: output has " + std::to_string(out.size()) +
                            " entries, the mesh " + std::to_string(nv_) + " vertices");
    march(sources, radius, ws);
    for (Index v = 0; v < nv_; ++v) out[v] = ws.frozen_[v] ? ws.t_[v] : infinity;
  }

 private:
  // One corner of a face, everything its update reads in one place (no index arithmetic per
  // relaxation): its vertex w, the other two A and B, the triangle's constants at w (b = |wA|,
  // a = |wB|) and the unfolding (index into splits_, or -1).
  struct Corner {
    Index w = 0, A = 0, B = 0, split = -1;
    detail::FmmTriangle tri;
  };

  struct Split {
    Index d;                  // the vertex reached by unfolding
    double len_cd;            // |CD| in the unfolding (a path on the surface)
    detail::FmmTriangle acd;  // the virtual triangle (A, D) at C: b = |CA|, a = |CD|
    detail::FmmTriangle dcb;  // and (D, B): b = |CD|, a = |CB|
  };

  // For every obtuse corner, walk the strip of triangles across the opposite edge, unfolded into
  // the plane of the corner's triangle, until a vertex falls in the cone of directions that split
  // the angle into two acute ones.
  void build_unfoldings(const MeshAdjacency& adj) {
    const auto nf = static_cast<Index>(F_.size());
    using P2 = Eigen::Vector2d;
    auto edge_id = [&](Index f, Index x, Index y) -> Index {
      for (int k = 0; k < 3; ++k) {
        const Index p = F_[f][k], q = F_[f][(k + 1) % 3];
        if ((p == x && q == y) || (p == y && q == x)) return adj.face_edges(f, k);
      }
      return -1;
    };
    for (Index f = 0; f < nf; ++f)
      for (int k = 0; k < 3; ++k) {
        const std::size_t c = 3 * static_cast<std::size_t>(f) + k;
        const double cos_c = corners_[c].tri.cos;
        if (!(cos_c < 0.0)) continue;
        ++num_obtuse_;
        const double a = corners_[c].tri.a, b = corners_[c].tri.b;
        const double theta = std::acos(cos_c);
        const double lo = theta - std::numbers::pi / 2, hi = std::numbers::pi / 2;
        const double margin = 1e-9;
        // C at the origin, CA along +x, B in the upper half plane.
        Index p1 = F_[f][(k + 1) % 3], p2 = F_[f][(k + 2) % 3];
        P2 q1(b, 0.0), q2(a * cos_c, a * std::sin(theta));
        P2 behind(0.0, 0.0);  // third vertex of the current triangle, on the near side of p1p2
        Index cur = f;
        for (int step = 0; step < opts_.max_unfold_steps; ++step) {
          const Index e = edge_id(cur, p1, p2);
          if (e < 0) break;
          const auto fs = adj.faces_of_edge(e);
          if (fs.size() != 2) break;  // boundary or non-manifold edge: stop
          const Index g = fs[0] == cur ? fs[1] : fs[0];
          Index qv = -1;
          for (int j = 0; j < 3; ++j)
            if (F_[g][j] != p1 && F_[g][j] != p2) qv = F_[g][j];
          if (qv < 0) break;
          // Place qv by its distances to p1, p2, on the far side of line q1 q2 from `behind`.
          const double r1 = (P_[qv] - P_[p1]).norm(), r2 = (P_[qv] - P_[p2]).norm();
          const P2 ev = q2 - q1;
          const double L = ev.norm();
          if (!(L > 0)) break;
          const P2 ex = ev / L;
          P2 ey(-ex.y(), ex.x());
          if ((behind - q1).dot(ey) > 0) ey = -ey;
          const double x = (r1 * r1 - r2 * r2 + L * L) / (2 * L);
          const double y2 = r1 * r1 - x * x;
          if (!(y2 > 0)) break;  // degenerate neighbour
          const P2 qq = q1 + x * ex + std::sqrt(y2) * ey;
          // Directions reachable beyond the edge span less than pi around the cone, which lies
          // in (0, pi/2): unwrap atan2 so angles past pi do not come out negative.
          double phi = std::atan2(qq.y(), qq.x());
          if (phi < -std::numbers::pi / 2) phi += 2 * std::numbers::pi;
          if (phi > lo + margin && phi < hi - margin) {
            const double len = qq.norm();
            Split s;
            s.d = qv;
            s.len_cd = len;
            s.acd = detail::fmm_triangle(b, len, std::cos(phi));
            s.dcb = detail::fmm_triangle(len, a, std::cos(theta - phi));
            corners_[c].split = static_cast<Index>(splits_.size());
            splits_.push_back(s);
            break;
          }
          // The cone stays between the directions of the new edge's end points.
          behind = (phi >= hi - margin) ? q2 : q1;
          if (phi >= hi - margin) {
            p2 = qv;
            q2 = qq;
          } else {
            p1 = qv;
            q1 = qq;
          }
          cur = g;
        }
      }
    // Reverse index: which corners use a vertex as their split vertex (revisited when it freezes).
    split_user_offsets_.assign(static_cast<std::size_t>(nv_) + 1, 0);
    for (const Corner& cr : corners_)
      if (cr.split >= 0) ++split_user_offsets_[splits_[cr.split].d + 1];
    for (Index v = 0; v < nv_; ++v) split_user_offsets_[v + 1] += split_user_offsets_[v];
    split_users_.resize(splits_.size());
    std::vector<Index> fill(split_user_offsets_.begin(), split_user_offsets_.end() - 1);
    for (std::size_t c = 0; c < corners_.size(); ++c)
      if (corners_[c].split >= 0) split_users_[fill[splits_[corners_[c].split].d]++] = static_cast<Index>(c);
  }

  // Best arrival time at the vertex of corner `cr` from the frozen vertices of its triangle.
  double update_corner(const Corner& cr, const double* t, const std::uint8_t* frozen) const {
    const Index A = cr.A, B = cr.B;
    const bool fa = frozen[A], fb = frozen[B];
    double best = infinity;
    if (fa) best = std::min(best, t[A] + cr.tri.b);
    if (fb) best = std::min(best, t[B] + cr.tri.a);
    if (cr.split >= 0) {
      const Split& s = splits_[cr.split];
      if (frozen[s.d]) {
        best = std::min(best, t[s.d] + s.len_cd);
        if (fa) best = std::min(best, detail::fmm_triangle_update(t[A], t[s.d], s.acd));
        if (fb) best = std::min(best, detail::fmm_triangle_update(t[s.d], t[B], s.dcb));
      }
    } else if (fa && fb && cr.tri.cos >= 0.0) {
      best = std::min(best, detail::fmm_triangle_update(t[A], t[B], cr.tri));
    }
    return best;
  }

  void march(std::span<const Index> sources, double radius, Workspace& ws) const {
    const auto n = static_cast<std::size_t>(nv_);
    ws.t_.assign(n, infinity);
    ws.frozen_.assign(n, 0);
    ws.heap_.reset(nv_);
    double* t = ws.t_.data();
    std::uint8_t* frozen = ws.frozen_.data();
    for (Index s : sources) {
      t[s] = 0.0;
      ws.heap_.push_or_decrease(s, 0.0);
    }
    auto relax = [&](Index c, Index w) {
      if (frozen[w]) return;
      const double cand = update_corner(corners_[c], t, frozen);
      if (cand < t[w]) {
        t[w] = cand;
        ws.heap_.push_or_decrease(w, cand);
      }
    };
    while (!ws.heap_.empty()) {
      if (ws.heap_.top().key > radius) break;
      const Index v = ws.heap_.pop().v;
      frozen[v] = 1;
      const auto end = 2 * static_cast<std::size_t>(vf_offsets_[v + 1]);
      for (auto j = 2 * static_cast<std::size_t>(vf_offsets_[v]); j < end; ++j)
        relax(vf_others_[j].c, vf_others_[j].w);
      if (!split_users_.empty())
        for (Index j = split_user_offsets_[v]; j < split_user_offsets_[v + 1]; ++j)
          relax(split_users_[j], corners_[split_users_[j]].w);
    }
  }

  Options opts_;
  Index nv_ = 0;
  Index num_obtuse_ = 0;
  std::vector<Vector3> P_;
  std::vector<std::array<Index, 3>> F_;
  std::vector<Corner> corners_;  // 3 per face, corner 3f + k at vertex F(f, k)
  std::vector<Split> splits_;
  std::vector<Index> split_user_offsets_, split_users_;
  std::vector<Index> vf_offsets_;
  // Per vertex-face incidence j, entries 2j and 2j + 1: the face's other two corners and their vertices.
  struct Relaxation {
    Index c, w;
  };
  std::vector<Relaxation> vf_others_;
};

static_assert(GeodesicBackend<FastMarchingGeodesics>);

/// One-shot: fast-marching distances from `sources` on `mesh` (see FastMarchingGeodesics).
/// \throws InvalidMeshError, InvalidArgument as FastMarchingGeodesics and its `distance`.
template <TriangleMesh M>
VertexField fast_marching_distance(const M& mesh, std::span<const Index> sources, double radius = infinity,
                                   FastMarchingOptions opts = {}) {
  return FastMarchingGeodesics(mesh, opts).distance(sources, radius);
}

}  // namespace descry
