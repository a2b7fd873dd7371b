// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Distances between point sets (canonical forms), as policies:
/// - `HausdorffDistance`: the symmetric Hausdorff distance of eq. 8 of Huang et al.,
///   H(X, Y) = max(max_x min_y |x - y|, max_y min_x |x - y|), exact;
/// - `ChamferDistance`: the mean variant, (mean_x min_y |x - y| + mean_y min_x |x - y|) / 2, far
///   less sensitive to a single outlying point.
///
/// Both also compare points with a surface (the point-to-triangle distance through a BVH,
/// triangle_bvh.hpp), which is how BasicMds compares canonical surfaces.
///
/// Point sets use a k-d tree over each set (O(n log n) expected instead of O(n m) brute force). The
/// directed Hausdorff pass also stops a query as soon as a neighbour closer than the running
/// maximum is found (such a point cannot raise the maximum), and visits points in a shuffled
/// deterministic order so that the running maximum grows early; the result is still exact.
/// `HausdorffDistance::bounded` also gives up once the distance is known to reach a bound (the
/// best alignment candidate so far), and starts the second direction at the first one's maximum;
/// `ChamferDistance::bounded` gives up once its partial sums reach the bound.
/// Units: those of the points (metres for canonical forms).

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/mds/kd_tree.hpp"
#include "descry/mds/triangle_bvh.hpp"

namespace descry {

namespace detail {
inline void check_point_sets(const PointMatrix& X, const PointMatrix& Y, const char* who) {
  if (X.rows() == 0 || Y.rows() == 0) throw InvalidArgument(std::string(who) + ": empty point set");
  if (!detail::all_finite(X) || !detail::all_finite(Y))
    throw InvalidArgument(std::string(who) + ": non-finite coordinate");
}
// The inputs of a bounded surface distance (HausdorffDistance / ChamferDistance::bounded).
inline void check_bounded_inputs(const PointMatrix& X, const TriangleBvh& sy, const PointMatrix& Y,
                                 const TriangleBvh& sx, double bound, const char* who) {
  if (X.rows() == 0 || Y.rows() == 0 || sx.size() == 0 || sy.size() == 0)
    throw InvalidArgument(std::string(who) + ": empty point set or surface");
  if (!detail::all_finite(X) || !detail::all_finite(Y))
    throw InvalidArgument(std::string(who) + ": non-finite coordinate");
  if (!(bound >= 0)) throw InvalidArgument(std::string(who) + ": the bound must be >= 0 (or +inf)");
}
}  // namespace detail

namespace detail {
/// The squared directed maximum M2 = max over the rows x of X of near(x, stop2), where near returns
/// the squared distance to the other set, or any value below stop2 once it knows the true one is
/// below (early exit). Returns max(floor2, M2) bit for bit, unless M2 >= give_up2: then some value
/// >= give_up2 as soon as one row proves it (the caller only needs to know the maximum is that
/// large). A floor (the other direction's maximum, for a symmetric max) lets more rows stop early.
/// Rows are visited in the order i * stride mod n (stride coprime to n): a fixed pseudo-random
/// order, so that a large nearest distance is met early and later queries stop early. Until a
/// positive distance is found rows are queried with stop2 = 0 (as without a floor), so that each
/// row's distance is computed on the same path, whatever floor2 is: the value is identical.
template <class Near>
double directed_max2(const PointMatrix& X, Near&& near, double floor2, double give_up2) {
  const auto n = static_cast<std::uint64_t>(X.rows());
  std::uint64_t stride = 2654435761u % n;
  if (stride == 0) stride = 1;
  while (std::gcd(stride, n) != 1) ++stride;
  double cmax2 = 0;  // the exact maximum of this direction's rows so far
  std::uint64_t i = 0;
  for (std::uint64_t k = 0; k < n; ++k, i = (i + stride) % n) {
    const double stop2 = cmax2 > 0 ? std::max(cmax2, floor2) : 0.0;
    const double d2 = near(X.row(static_cast<Eigen::Index>(i)).transpose(), stop2);
    if (d2 >= stop2 && d2 > cmax2) {  // only when the search ran to the end: d2 is exact
      cmax2 = d2;
      if (cmax2 >= give_up2) return cmax2;
    }
  }
  return std::max(cmax2, floor2);
}

/// max over the rows x of X of sqrt(near(x, stop2)) (see directed_max2), exact.
template <class Near>
double directed_max(const PointMatrix& X, Near&& near) {
  return std::sqrt(directed_max2(X, std::forward<Near>(near), 0.0, infinity));
}

/// A squared value g2 with sqrt(g2) >= bound (bound >= 0 or +inf), about bound^2: a squared
/// maximum m2 >= g2 proves sqrt(m2) >= bound, since sqrt is correctly rounded, hence monotone.
inline double squared_give_up(double bound) {
  double g2 = bound * bound;
  while (std::sqrt(g2) < bound) g2 = std::nextafter(g2, infinity);  // after rounding or underflow
  return g2;
}

/// The symmetric Hausdorff distance from the points of X to the surface sy and of Y to sx, if it is
/// below `bound` (metres; bit for bit max(directed_hausdorff(X, sy), directed_hausdorff(Y, sx)));
/// otherwise some value >= bound, returned as soon as one point proves it. Inputs unchecked.
inline double bounded_surface_hausdorff(const PointMatrix& X, const TriangleBvh& sy, const PointMatrix& Y,
                                        const TriangleBvh& sx, double bound) {
  const double give_up2 = squared_give_up(bound);
  if (give_up2 <= 0) return 0.0;  // bound 0: every distance is >= it
  auto to = [](const TriangleBvh& s) {
    return [&s](const Vector3& q, double stop2) { return s.closest_below(q, stop2).dist2; };
  };
  const double a2 = directed_max2(X, to(sy), 0.0, give_up2);
  if (a2 >= give_up2) return std::sqrt(a2);
  // sqrt(max(a2, b2)) == max(sqrt(a2), sqrt(b2)) by the monotony of sqrt.
  return std::sqrt(directed_max2(Y, to(sx), a2, give_up2));
}
}  // namespace detail

/// max over x in X of the distance from x to its nearest point of `tree` (exact).
/// \throws InvalidArgument for an empty X or tree, or non-finite coordinates.
inline double directed_hausdorff(const PointMatrix& X, const KdTree3& tree) {
  if (X.rows() == 0 || tree.size() == 0) throw InvalidArgument("directed_hausdorff: empty point set");
  if (!detail::all_finite(X)) throw InvalidArgument("directed_hausdorff: non-finite coordinate");
  return detail::directed_max(
      X, [&](const Vector3& q, double stop2) { return tree.nearest_below(q, stop2).dist2; });
}

/// max over x in X of the distance from x to the surface `surface` (point to triangle, exact):
/// the directed Hausdorff distance from a point set to a surface. O(|X| log F) expected.
/// \throws InvalidArgument for an empty X or surface, or non-finite coordinates.
inline double directed_hausdorff(const PointMatrix& X, const TriangleBvh& surface) {
  if (X.rows() == 0 || surface.size() == 0)
    throw InvalidArgument("directed_hausdorff: empty point set or surface");
  if (!detail::all_finite(X)) throw InvalidArgument("directed_hausdorff: non-finite coordinate");
  return detail::directed_max(
      X, [&](const Vector3& q, double stop2) { return surface.closest_below(q, stop2).dist2; });
}

/// mean over x in X of the distance from x to the surface (point to triangle, exact).
/// \throws InvalidArgument for an empty X or surface, or non-finite coordinates.
inline double mean_surface_distance(const PointMatrix& X, const TriangleBvh& surface) {
  if (X.rows() == 0 || surface.size() == 0)
    throw InvalidArgument("mean_surface_distance: empty point set or surface");
  if (!detail::all_finite(X)) throw InvalidArgument("mean_surface_distance: non-finite coordinate");
  double s = 0;
  for (Eigen::Index i = 0; i < X.rows(); ++i) s += std::sqrt(surface.closest(X.row(i).transpose()).dist2);
  return s / static_cast<double>(X.rows());
}

/// Symmetric Hausdorff distance (eq. 8). \throws InvalidArgument for empty or non-finite sets.
inline double hausdorff_distance(const PointMatrix& X, const PointMatrix& Y) {
  detail::check_point_sets(X, Y, "hausdorff_distance");
  return std::max(directed_hausdorff(X, KdTree3(Y)), directed_hausdorff(Y, KdTree3(X)));
}

/// mean over x in X of the distance to the nearest point of `tree`.
inline double mean_nearest_distance(const PointMatrix& X, const KdTree3& tree) {
  if (X.rows() == 0 || tree.size() == 0) throw InvalidArgument("mean_nearest_distance: empty point set");
  double s = 0;
  for (Eigen::Index i = 0; i < X.rows(); ++i) s += std::sqrt(tree.nearest(X.row(i).transpose()).dist2);
  return s / static_cast<double>(X.rows());
}

/// Symmetric mean (Chamfer) distance. \throws InvalidArgument for empty or non-finite sets.
inline double chamfer_distance(const PointMatrix& X, const PointMatrix& Y) {
  detail::check_point_sets(X, Y, "chamfer_distance");
  return 0.5 * (mean_nearest_distance(X, KdTree3(Y)) + mean_nearest_distance(Y, KdTree3(X)));
}

/// A point-set distance policy (aligned_distance, BasicMds): `S::name()` for parameter strings
/// and `s(X, tree_of_X, Y, tree_of_Y)`, >= 0 and symmetric, from the sets and their k-d trees.
template <class S>
concept PointSetDistance = std::copyable<S> && requires(const S& s, const PointMatrix& X, const KdTree3& t) {
  { S::name() } -> std::convertible_to<std::string>;
  { s(X, t, X, t) } -> std::convertible_to<double>;
};

/// A point-to-surface distance policy (BasicMds' default comparison): `S::name()` and
/// `s(QX, surface_of_Y, QY, surface_of_X)`, >= 0 and symmetric, from each form's query points
/// placed in the other's frame and the other's surface.
template <class S>
concept SurfaceDistance = std::copyable<S> &&
    requires(const S& s, const PointMatrix& X, const TriangleBvh& t) {
  { S::name() } -> std::convertible_to<std::string>;
  { s(X, t, X, t) } -> std::convertible_to<double>;
};

/// Policy: symmetric Hausdorff distance (between point sets, or from points to surfaces).
struct HausdorffDistance {
  static constexpr const char* name() { return "hausdorff"; }
  double operator()(const PointMatrix& X, const PointMatrix& Y) const { return hausdorff_distance(X, Y); }
  /// Same against a prepared tree of Y (both directions need both trees).
  double operator()(const PointMatrix& X, const KdTree3& tx, const PointMatrix& Y, const KdTree3& ty) const {
    return std::max(directed_hausdorff(X, ty), directed_hausdorff(Y, tx));
  }
  /// Points of X to the surface of Y and points of Y to the surface of X, the larger.
  double operator()(const PointMatrix& X, const TriangleBvh& sy, const PointMatrix& Y,
                    const TriangleBvh& sx) const {
    return std::max(directed_hausdorff(X, sy), directed_hausdorff(Y, sx));
  }
  /// As the previous, bit for bit, when that distance is below `bound` (metres, >= 0 or +inf);
  /// otherwise some value >= bound. Stops as soon as one point is at least `bound` from the other
  /// surface (so the minimum over alignment candidates skips the hopeless ones early), and the
  /// second direction's points stop at the first one's maximum. Cost: as the previous at most.
  /// \throws InvalidArgument for an empty X, Y or surface, a non-finite coordinate or a negative
  /// or NaN bound.
  double bounded(const PointMatrix& X, const TriangleBvh& sy, const PointMatrix& Y, const TriangleBvh& sx,
                 double bound) const {
    detail::check_bounded_inputs(X, sy, Y, sx, bound, "hausdorff");
    return detail::bounded_surface_hausdorff(X, sy, Y, sx, bound);
  }
};

/// Policy: symmetric mean (Chamfer) distance (between point sets, or from points to surfaces).
struct ChamferDistance {
  static constexpr const char* name() { return "chamfer"; }
  double operator()(const PointMatrix& X, const PointMatrix& Y) const { return chamfer_distance(X, Y); }
  double operator()(const PointMatrix& X, const KdTree3& tx, const PointMatrix& Y, const KdTree3& ty) const {
    return 0.5 * (mean_nearest_distance(X, ty) + mean_nearest_distance(Y, tx));
  }
  /// Mean distance of the points of X to the surface of Y and of Y to X, averaged.
  double operator()(const PointMatrix& X, const TriangleBvh& sy, const PointMatrix& Y,
                    const TriangleBvh& sx) const {
    return 0.5 * (mean_surface_distance(X, sy) + mean_surface_distance(Y, sx));
  }
  /// As the previous, bit for bit, when that distance is below `bound` (metres, >= 0 or +inf);
  /// otherwise some value >= bound, as soon as the partial sums prove it (a sum of non-negative
  /// terms only grows, and every step of the mean is monotone). Cost: as the previous at most.
  /// \throws InvalidArgument for an empty X, Y or surface, a non-finite coordinate or a negative
  /// or NaN bound.
  double bounded(const PointMatrix& X, const TriangleBvh& sy, const PointMatrix& Y, const TriangleBvh& sx,
                 double bound) const {
    detail::check_bounded_inputs(X, sy, Y, sx, bound, "chamfer");
    const auto nx = static_cast<double>(X.rows()), ny = static_cast<double>(Y.rows());
    double sa = 0, sb = 0;  // summed in mean_surface_distance's order
    auto value = [&] { return 0.5 * (sa / nx + sb / ny); };
    for (Eigen::Index i = 0; i < X.rows(); ++i) {
      sa += std::sqrt(sy.closest(X.row(i).transpose()).dist2);
      if (value() >= bound) return value();
    }
    for (Eigen::Index i = 0; i < Y.rows(); ++i) {
      sb += std::sqrt(sx.closest(Y.row(i).transpose()).dist2);
      if (value() >= bound) return value();
    }
    return value();
  }
};

static_assert(PointSetDistance<HausdorffDistance> && PointSetDistance<ChamferDistance>);
static_assert(SurfaceDistance<HausdorffDistance> && SurfaceDistance<ChamferDistance>);

}  // namespace descry
