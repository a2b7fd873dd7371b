// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Distances from points to a triangle surface (canonical surfaces, mds_descriptor.hpp):
/// - `closest_point_on_triangle(p, a, b, c)`: the closest point of a triangle, by Ericson's
///   Voronoi regions (3 vertices, 3 edges, the face); exact up to rounding, and robust for
///   degenerate triangles (collinear or coincident corners: the closest point of the three
///   segments);
/// - `TriangleBvh`: a static bounding-volume hierarchy of axis-aligned boxes over a triangle set,
///   for the exact closest point of the whole surface (with an optional early exit).
/// Units: those of the points (metres).

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/mds/kd_tree.hpp"

namespace descry {

/// A closest point and its squared distance.
struct ClosestPoint {
  Vector3 point = Vector3::Zero();
  double dist2 = std::numeric_limits<double>::infinity();
};

/// Closest point of segment [a, b] to p (a when a == b).
inline Vector3 closest_point_on_segment(const Vector3& p, const Vector3& a, const Vector3& b) {
  const Vector3 ab = b - a;
  const double t = ab.dot(p - a), len2 = ab.squaredNorm();
  if (t <= 0 || !(len2 > 0)) return a;
  if (t >= len2) return b;
  return a + (t / len2) * ab;
}

namespace detail {
inline ClosestPoint closest_of_edges(const Vector3& p, const Vector3& a, const Vector3& b, const Vector3& c) {
  ClosestPoint best;
  for (const Vector3& q : {closest_point_on_segment(p, a, b), closest_point_on_segment(p, b, c),
                           closest_point_on_segment(p, c, a)}) {
    const double d2 = (q - p).squaredNorm();
    if (d2 < best.dist2) best = {q, d2};
  }
  return best;
}
inline ClosestPoint closest_at(const Vector3& p, const Vector3& q) { return {q, (q - p).squaredNorm()}; }
}  // namespace detail

/// Closest point of triangle (a, b, c) to p, found by the Voronoi region of p (Ericson,
/// "Real-Time Collision Detection", 2005, §5.1.5): a corner, an edge or the face. A degenerate
/// triangle (zero area) is the union of its edges. O(1); no allocation, never NaN for finite input.
inline ClosestPoint closest_point_on_triangle(const Vector3& p, const Vector3& a, const Vector3& b,
                                              const Vector3& c) {
  const Vector3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return detail::closest_at(p, a);
  const Vector3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return detail::closest_at(p, b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) return detail::closest_at(p, a + (d1 / (d1 - d3)) * ab);
  const Vector3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return detail::closest_at(p, c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) return detail::closest_at(p, a + (d2 / (d2 - d6)) * ac);
  const double va = d3 * d6 - d5 * d4;
  const double e = d4 - d3, f = d5 - d6;
  if (va <= 0 && e >= 0 && f >= 0 && e + f > 0) return detail::closest_at(p, b + (e / (e + f)) * (c - b));
  const double s = va + vb + vc;
  // The face: va, vb, vc are the scaled barycentrics. A zero or rounding-ruined area (a
  // degenerate triangle) falls back to the edges, where the closest point then lies.
  if (!(s > 0) || va < 0 || vb < 0 || vc < 0) return detail::closest_of_edges(p, a, b, c);
  return detail::closest_at(p, a + (vb / s) * ab + (vc / s) * ac);
}

/// A static BVH over the triangles of (V, F), for exact point-to-surface queries. Built in
/// O(F log F) by median splits of triangle centroids on the widest axis (leaves of at most 4
/// triangles); a query visits the nearer child box first and skips boxes farther than the best
/// triangle so far. With no triangles (F empty), every vertex is a degenerate triangle: the
/// distance is then to the point set.
class TriangleBvh {
 public:
  /// Result of a query: the triangle (row of F, or vertex with no triangles), its closest point
  /// and the squared distance.
  struct Hit {
    Index triangle = -1;
    Vector3 point = Vector3::Zero();
    double dist2 = std::numeric_limits<double>::infinity();
  };

  TriangleBvh() = default;
  /// \throws InvalidArgument for a non-finite vertex or a corner index outside [0, #V).
  TriangleBvh(const PointMatrix& V, const FaceMatrix& F) {
    if (!detail::all_finite(V)) throw InvalidArgument("TriangleBvh: a vertex has a non-finite coordinate");
    const auto nv = static_cast<Index>(V.rows());
    const Index nt = F.rows() > 0 ? static_cast<Index>(F.rows()) : nv;
    corners_.resize(static_cast<std::size_t>(nt));
    for (Index t = 0; t < nt; ++t) {
      for (int k = 0; k < 3; ++k) {
        const Index v = F.rows() > 0 ? F(t, k) : t;
        if (v < 0 || v >= nv)
          throw InvalidArgument("TriangleBvh: triangle " + std::to_string(t) + " names vertex " +
                                std::to_string(v) + ", outside [0, " + std::to_string(nv) + ")");
        corners_[static_cast<std::size_t>(t)][k] = V.row(v).transpose();
      }
    }
    if (F.rows() > 0) vertices_ = KdTree3(V);
    order_.resize(static_cast<std::size_t>(nt));
    for (Index t = 0; t < nt; ++t) order_[static_cast<std::size_t>(t)] = t;
    if (nt > 0) build(0, nt);
  }

  /// Number of triangles (primitives).
  Index size() const { return static_cast<Index>(corners_.size()); }

  /// Exact closest point of the surface to `q`. \pre size() > 0.
  Hit closest(const Vector3& q) const { return closest_below(q, -1.0); }

  /// As closest(), but the search may stop as soon as a point closer than sqrt(stop_dist2) is
  /// found (then `dist2 < stop_dist2` but the hit need not be the closest, and may be a vertex,
  /// `triangle` -1): the directed Hausdorff distance needs only to know that a point cannot raise
  /// its maximum.
  Hit closest_below(const Vector3& q, double stop_dist2) const {
    Hit h;
    if (nodes_.empty()) return h;
    // A vertex closer than the stop distance settles the query without the boxes (the usual
    // case in a directed Hausdorff pass); its hit names no triangle (-1).
    if (stop_dist2 > 0 && vertices_.size() > 0) {
      const KdTree3::Hit v = vertices_.nearest_below(q, stop_dist2);
      h = {-1, vertices_.points().row(v.index).transpose(), v.dist2};  // an upper bound: prunes boxes
      if (v.dist2 < stop_dist2) return h;
    }
    // Explicit stack of (node, box distance); the nearer child is pushed last.
    Index stack[128];
    double box[128];
    int top = 0;
    stack[top] = 0;
    box[top++] = nodes_[0].box_dist2(q);
    while (top > 0) {
      --top;
      if (box[top] >= h.dist2) continue;
      const Node& n = nodes_[static_cast<std::size_t>(stack[top])];
      if (n.left < 0) {
        for (Index i = n.begin; i < n.end; ++i) {
          const auto& t = corners_[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])];
          const ClosestPoint c = closest_point_on_triangle(q, t[0], t[1], t[2]);
          if (c.dist2 < h.dist2) {
            h = {order_[static_cast<std::size_t>(i)], c.point, c.dist2};
            if (c.dist2 < stop_dist2) return h;
          }
        }
        continue;
      }
      const double dl = nodes_[static_cast<std::size_t>(n.left)].box_dist2(q);
      const double dr = nodes_[static_cast<std::size_t>(n.left + 1)].box_dist2(q);
      const bool left_first = dl <= dr;
      stack[top] = left_first ? n.left + 1 : n.left;
      box[top++] = left_first ? dr : dl;
      stack[top] = left_first ? n.left : n.left + 1;
      box[top++] = left_first ? dl : dr;
    }
    return h;
  }

 private:
  static constexpr Index kLeaf = 4;
  struct Node {
    Vector3 lo = Vector3::Zero(), hi = Vector3::Zero();
    Index begin = 0, end = 0;
    Index left = -1;  // children left and left + 1; -1 for a leaf
    double box_dist2(const Vector3& q) const { return (lo - q).cwiseMax(q - hi).cwiseMax(0.0).squaredNorm(); }
  };

  // Depth is at most log2(F / kLeaf) + 1 (median splits), far below the stack size for any Index.
  void build(Index b, Index e) {
    std::vector<std::pair<Index, Index>> todo{{b, e}};
    nodes_.push_back(Node{});
    std::vector<Index> ids{0};
    while (!todo.empty()) {
      const auto [lo_i, hi_i] = todo.back();
      const Index id = ids.back();
      todo.pop_back();
      ids.pop_back();
      Vector3 lo = Vector3::Constant(infinity), hi = -lo, clo = lo, chi = hi;
      for (Index i = lo_i; i < hi_i; ++i) {
        const auto& t = corners_[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])];
        for (const Vector3& v : t) {
          lo = lo.cwiseMin(v);
          hi = hi.cwiseMax(v);
        }
        const Vector3 c = centroid(order_[static_cast<std::size_t>(i)]);
        clo = clo.cwiseMin(c);
        chi = chi.cwiseMax(c);
      }
      Node& n = nodes_[static_cast<std::size_t>(id)];
      n.lo = lo;
      n.hi = hi;
      n.begin = lo_i;
      n.end = hi_i;
      if (hi_i - lo_i <= kLeaf) continue;
      int axis = 0;
      (chi - clo).maxCoeff(&axis);
      const Index mid = lo_i + (hi_i - lo_i) / 2;
      std::nth_element(order_.begin() + lo_i, order_.begin() + mid, order_.begin() + hi_i,
                       [&](Index x, Index y) { return centroid(x)[axis] < centroid(y)[axis]; });
      const auto left = static_cast<Index>(nodes_.size());
      nodes_[static_cast<std::size_t>(id)].left = left;
      nodes_.push_back(Node{});
      nodes_.push_back(Node{});
      todo.emplace_back(lo_i, mid);
      ids.push_back(left);
      todo.emplace_back(mid, hi_i);
      ids.push_back(left + 1);
    }
  }
  Vector3 centroid(Index t) const {
    const auto& c = corners_[static_cast<std::size_t>(t)];
    return (c[0] + c[1] + c[2]) / 3.0;
  }

  std::vector<std::array<Vector3, 3>> corners_;
  KdTree3 vertices_;  // for the early exit of closest_below (empty without triangles)
  std::vector<Index> order_;
  std::vector<Node> nodes_;
};

}  // namespace descry
