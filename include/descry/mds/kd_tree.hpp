// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// A static 3D k-d tree for exact nearest-neighbour queries on point sets (canonical forms): the
/// spatial index behind the Hausdorff/Chamfer distances and ICP. Built in O(n log n) by median
/// splits on the widest box side; a query visits the near child first and prunes a far child by
/// the distance to its splitting plane, so it returns the exact nearest point.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry {

/// n by 3 points in metres (a canonical form, a vertex subset).
using PointMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3>;

namespace detail {
/// True when every coordinate is finite. (Eigen's allFinite() computes x - x, which raises the
/// floating-point "invalid" exception on inf: fatal under the debug FPE traps.)
inline bool all_finite(const PointMatrix& P) {
  for (Eigen::Index i = 0; i < P.size(); ++i)
    if (!std::isfinite(P.data()[i])) return false;
  return true;
}
}  // namespace detail

class KdTree3 {
 public:
  /// Result of a nearest query: the index into the point set and the squared distance.
  struct Hit {
    Index index = -1;
    double dist2 = std::numeric_limits<double>::infinity();
  };

  KdTree3() = default;
  /// Builds the tree over a copy of `points` (rows).
  /// \throws InvalidArgument if a coordinate is not finite.
  explicit KdTree3(const PointMatrix& points) : P_(points) {
    if (!detail::all_finite(P_)) throw InvalidArgument("KdTree3: point set has a non-finite coordinate");
    const auto n = static_cast<Index>(P_.rows());
    perm_.resize(static_cast<std::size_t>(n));
    std::iota(perm_.begin(), perm_.end(), 0);
    nodes_.reserve(static_cast<std::size_t>(2 * (n / kLeaf + 1)));
    if (n > 0) build(0, n);
  }

  Index size() const { return static_cast<Index>(P_.rows()); }
  const PointMatrix& points() const { return P_; }

  /// Exact nearest point to `q`. \pre size() > 0.
  Hit nearest(const Vector3& q) const { return nearest_below(q, -1.0); }

  /// Exact nearest point to `q`, except that the search may stop as soon as any point closer than
  /// sqrt(stop_dist2) is found (then `dist2 < stop_dist2` but the hit need not be the nearest).
  /// Used by the directed Hausdorff distance: a point whose nearest neighbour is closer than the
  /// current maximum cannot change the maximum. A negative `stop_dist2` never stops early.
  Hit nearest_below(const Vector3& q, double stop_dist2) const {
    Hit h;
    if (!nodes_.empty()) search(0, q, h, stop_dist2);
    return h;
  }

 private:
  static constexpr Index kLeaf = 8;
  struct Node {
    Index begin, end;  // range in perm_
    Index left = -1;   // children (right = left + 1 is not guaranteed: stored explicitly)
    Index right = -1;
    int axis = 0;
    double split = 0;
  };

  Index build(Index b, Index e) {
    const auto id = static_cast<Index>(nodes_.size());
    nodes_.push_back(Node{b, e});
    if (e - b <= kLeaf) return id;
    Vector3 lo = Vector3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (Index i = b; i < e; ++i) {
      lo = lo.cwiseMin(P_.row(perm_[i]).transpose());
      hi = hi.cwiseMax(P_.row(perm_[i]).transpose());
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const Index mid = b + (e - b) / 2;
    std::nth_element(perm_.begin() + b, perm_.begin() + mid, perm_.begin() + e,
                     [&](Index x, Index y) { return P_(x, axis) < P_(y, axis); });
    const double split = P_(perm_[mid], axis);
    const Index l = build(b, mid);
    const Index r = build(mid, e);
    Node& n = nodes_[id];
    n.axis = axis;
    n.split = split;
    n.left = l;
    n.right = r;
    return id;
  }

  // Returns true when the search may stop (a hit below stop_dist2 was found).
  bool search(Index ni, const Vector3& q, Hit& h, double stop2) const {
    const Node& n = nodes_[ni];
    if (n.left < 0) {
      for (Index i = n.begin; i < n.end; ++i) {
        const Index p = perm_[i];
        const double d2 = (P_.row(p).transpose() - q).squaredNorm();
        if (d2 < h.dist2) {
          h.dist2 = d2;
          h.index = p;
          if (d2 < stop2) return true;
        }
      }
      return false;
    }
    const double diff = q[n.axis] - n.split;
    const Index near = diff < 0 ? n.left : n.right, far = diff < 0 ? n.right : n.left;
    if (search(near, q, h, stop2)) return true;
    if (diff * diff < h.dist2) return search(far, q, h, stop2);
    return false;
  }

  PointMatrix P_;
  std::vector<Index> perm_;
  std::vector<Node> nodes_;
};

}  // namespace descry
