// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Splits one planar-ish polygon into triangles, as every mesh reader does for faces with more
/// than three corners: ear clipping in the polygon's best-fit (Newell) plane, falling back to a
/// fan when the polygon is degenerate (collinear or zero area) or no ear can be found
/// (self-intersecting outline), or the work bound is reached. Triangles keep the polygon's
/// winding. Cost: O(n) for n > max_ear_clipping_corners, else at most O(n^2).

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include "descry/core/types.hpp"

namespace descry {

/// Polygons with more corners than this are fanned: ear clipping is quadratic (each ear test
/// scans the ring) and a hostile file must not be able to make a reader hang. Below it, the
/// clipping itself is bounded by 16 n^2 point tests, so a file of many 256-corner polygons is
/// read in time linear in its size.
inline constexpr std::size_t max_ear_clipping_corners = 256;

/// Appends the triangles of `polygon` to `out` as flat index triples (n - 2 triangles for n
/// corners). `pos(i)` returns the position (Vector3, metres) of vertex index `i`.
/// \param polygon vertex indices in order, at least 3 (fewer produces nothing)
/// \param pos     callable Index -> Vector3
/// \param out     receives 3 * (polygon.size() - 2) indices
/// Never throws on geometry: degenerate polygons are fanned so the output is always complete.
template <class PositionFn>
void triangulate_polygon(std::span<const Index> polygon, PositionFn&& pos, std::vector<Index>& out) {
  const std::size_t n = polygon.size();
  if (n < 3) return;
  auto fan = [&](const std::vector<std::size_t>& ring) {
    for (std::size_t i = 1; i + 1 < ring.size(); ++i) {
      out.push_back(polygon[ring[0]]);
      out.push_back(polygon[ring[i]]);
      out.push_back(polygon[ring[i + 1]]);
    }
  };
  std::vector<std::size_t> ring(n);
  for (std::size_t i = 0; i < n; ++i) ring[i] = i;
  if (n == 3 || n > max_ear_clipping_corners) return fan(ring);

  std::vector<Vector3> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = pos(polygon[i]);
  // Newell's normal: robust for non-planar and non-convex outlines.
  Vector3 normal = Vector3::Zero();
  Vector3 lo = p[0], hi = p[0];
  for (std::size_t i = 0; i < n; ++i) {
    const Vector3& a = p[i];
    const Vector3& b = p[(i + 1) % n];
    normal.x() += (a.y() - b.y()) * (a.z() + b.z());
    normal.y() += (a.z() - b.z()) * (a.x() + b.x());
    normal.z() += (a.x() - b.x()) * (a.y() + b.y());
    lo = lo.cwiseMin(a);
    hi = hi.cwiseMax(a);
  }
  const double diag2 = (hi - lo).squaredNorm();
  const double nn = normal.norm();
  if (!std::isfinite(nn) || !(nn > 1e-12 * diag2)) return fan(ring);
  normal /= nn;
  // Orthonormal basis (u, v) of the plane with u x v = normal, so the outline is CCW in 2D.
  const Vector3 helper = std::abs(normal.x()) < 0.9 ? Vector3::UnitX() : Vector3::UnitY();
  const Vector3 u = normal.cross(helper).normalized();
  const Vector3 v = normal.cross(u);
  std::vector<Vector2> q(n);
  for (std::size_t i = 0; i < n; ++i) q[i] = Vector2((p[i] - lo).dot(u), (p[i] - lo).dot(v));

  const double eps = 1e-14 * diag2;
  auto cross2 = [](const Vector2& a, const Vector2& b, const Vector2& c) {
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  };
  // The ring as a circular doubly linked list over corner positions 0..n-1.
  std::vector<std::size_t> next(n), prev(n);
  for (std::size_t i = 0; i < n; ++i) {
    next[i] = (i + 1) % n;
    prev[i] = (i + n - 1) % n;
  }
  std::size_t left = n;
  // Work bound: ear tests cost O(left) each; past 16 n^2 point tests the outline is treated as
  // self-intersecting and the rest is fanned, so a reader's time stays linear in its file size.
  std::size_t budget = 16 * n * n;
  bool out_of_budget = false;
  auto is_ear = [&](std::size_t ib) {
    const std::size_t ia = prev[ib], ic = next[ib];
    const Vector2 &a = q[ia], &b = q[ib], &c = q[ic];
    if (!(cross2(a, b, c) > eps)) return false;  // reflex or flat corner
    for (std::size_t k = next[ic]; k != ia; k = next[k]) {
      if (budget == 0) {
        out_of_budget = true;
        return false;
      }
      --budget;
      if (q[k] == a || q[k] == b || q[k] == c) continue;  // duplicated corner positions
      if (cross2(a, b, q[k]) >= -eps && cross2(b, c, q[k]) >= -eps && cross2(c, a, q[k]) >= -eps)
        return false;
    }
    return true;
  };
  // Walk the ring; after a clip go back one corner (its neighbours are the ones that changed).
  // A full turn without an ear (self-intersecting outline) ends in a fan: still a complete cover.
  std::size_t at = 0, since_clip = 0;
  while (left > 3 && since_clip < left && !out_of_budget) {
    if (is_ear(at)) {
      const std::size_t ia = prev[at], ic = next[at];
      out.push_back(polygon[ia]);
      out.push_back(polygon[at]);
      out.push_back(polygon[ic]);
      next[ia] = ic;
      prev[ic] = ia;
      --left;
      at = ia;
      since_clip = 0;
    } else {
      at = next[at];
      ++since_clip;
    }
  }
  std::vector<std::size_t> rest;
  rest.reserve(left);
  for (std::size_t k = 0, i = at; k < left; ++k, i = next[i]) rest.push_back(i);
  fan(rest);
}

}  // namespace descry
