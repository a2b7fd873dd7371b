// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Splits one planar-ish polygon into triangles, as every mesh reader does for faces with more
/// than three corners: ear clipping in the polygon's best-fit (Newell) plane, falling back to a
/// fan when the polygon is degenerate (collinear or zero area) or no ear can be found
/// (self-intersecting outline). Triangles keep the polygon's winding.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "descry/core/types.hpp"

namespace descry {

/// Polygons with more corners than this are fanned: ear clipping is O(n^3) in the worst case and
/// a hostile file must not be able to make a reader hang.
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
  auto is_ear = [&](std::size_t ia, std::size_t ib, std::size_t ic) {
    const Vector2 &a = q[ia], &b = q[ib], &c = q[ic];
    if (!(cross2(a, b, c) > eps)) return false;  // reflex or flat corner
    for (std::size_t k : ring) {
      if (k == ia || k == ib || k == ic) continue;
      if (q[k] == a || q[k] == b || q[k] == c) continue;  // duplicated corner positions
      if (cross2(a, b, q[k]) >= -eps && cross2(b, c, q[k]) >= -eps && cross2(c, a, q[k]) >= -eps) return false;
    }
    return true;
  };
  while (ring.size() > 3) {
    bool clipped = false;
    const std::size_t m = ring.size();
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t ia = ring[(i + m - 1) % m], ib = ring[i], ic = ring[(i + 1) % m];
      if (is_ear(ia, ib, ic)) {
        out.push_back(polygon[ia]);
        out.push_back(polygon[ib]);
        out.push_back(polygon[ic]);
        ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(i));
        clipped = true;
        break;
      }
    }
    if (!clipped) return fan(ring);  // self-intersecting outline: still a complete cover
  }
  fan(ring);
}

}  // namespace descry
