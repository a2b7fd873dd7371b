// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Global measures of a triangle mesh: surface area, signed enclosed volume (divergence
/// theorem) and the axis-aligned bounding box.

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry {

namespace detail {
/// 2^e with e chosen so that `m * 2^e` lies in [0.5, 1) (frexp's exponent; 0 for m == 0 or non-finite m).
inline int binary_exponent(Scalar m) {
  int e = 0;
  if (m > 0 && std::isfinite(m)) std::frexp(m, &e);
  return e;
}
/// Largest |component| of u and v.
inline Scalar max_abs(const Vector3& u, const Vector3& v) {
  return std::max(u.cwiseAbs().maxCoeff(), v.cwiseAbs().maxCoeff());
}
}  // namespace detail

/// Twice the area of the triangle with edge vectors u = b - a, v = c - a: |u x v|. When the
/// squared norm over- or underflows although the result need not (edges beyond ~1e154 m or
/// below ~1e-145 m), the edges are rescaled by a power of two, which is exact, so the result
/// equals the unscaled one wherever that does not overflow. +inf only if |u x v| > ~1.8e308.
inline Scalar twice_triangle_area(const Vector3& u, const Vector3& v) {
  // Below this squared norm (or for a zero one with edges this short) the products may have
  // underflowed: recompute rescaled.
  constexpr Scalar tiny_square = 1e-290, short_edge = 1e-140;
  const Scalar sq = u.cross(v).squaredNorm();
  if (std::isfinite(sq) && (sq >= tiny_square || (sq == 0 && !(detail::max_abs(u, v) < short_edge))))
    return std::sqrt(sq);
  const int e = detail::binary_exponent(detail::max_abs(u, v));
  const Vector3 us = u.unaryExpr([e](Scalar x) { return std::ldexp(x, -e); });
  const Vector3 vs = v.unaryExpr([e](Scalar x) { return std::ldexp(x, -e); });
  return std::ldexp(std::sqrt(us.cross(vs).squaredNorm()), 2 * e);
}

/// Area of triangle f in square metres (half the norm of the edge cross product; see
/// twice_triangle_area for extreme scales). Indices must be valid.
template <TriangleMesh M>
Scalar face_area(const M& mesh, Index f) {
  const auto t = face(mesh, f);
  const Vector3 a = position(mesh, t[0]), b = position(mesh, t[1]), c = position(mesh, t[2]);
  const Scalar area = 0.5 * twice_triangle_area(b - a, c - a);
  if (std::isfinite(area) || !(a.allFinite() && b.allFinite() && c.allFinite())) return area;
  // An edge difference overflowed (coordinates of opposite sign near 1e308): halve first.
  return 2 * twice_triangle_area(0.5 * b - 0.5 * a, 0.5 * c - 0.5 * a);
}

/// Total surface area in square metres; +inf if it exceeds the double range (about 1.8e308
/// m^2). O(#F). Indices must be valid (see check_mesh).
template <TriangleMesh M>
Scalar surface_area(const M& mesh) {
  Scalar sum = 0;
  const Index nf = num_faces(mesh);
  for (Index f = 0; f < nf; ++f) sum += face_area(mesh, f);
  return sum;
}

/// Total area (m^2) and area-weighted centroid (m) of a surface, in one pass over the faces.
struct SurfaceMoments {
  Scalar area = 0;
  Vector3 centroid = Vector3::Zero();  ///< the origin for a surface of zero area
};

/// The surface's area and area-weighted centroid (each triangle weighs its area, at its corners'
/// mean). O(#F). Indices must be valid (see check_mesh).
template <TriangleMesh M>
SurfaceMoments surface_moments(const M& mesh) {
  Vector3 c = Vector3::Zero();
  Scalar area = 0;
  for (Index f = 0; f < num_faces(mesh); ++f) {
    const auto t = face(mesh, f);
    const Vector3 a = position(mesh, t[0]), b = position(mesh, t[1]), d = position(mesh, t[2]);
    const Scalar w = 0.5 * (b - a).cross(d - a).norm();
    c += w * (a + b + d) / 3.0;
    area += w;
  }
  return {area, area > 0 ? Vector3(c / area) : Vector3::Zero()};
}

/// Area-weighted centroid of a surface, m. \throws InvalidMeshError for a mesh of zero area.
template <TriangleMesh M>
Vector3 surface_centroid(const M& mesh) {
  const SurfaceMoments m = surface_moments(mesh);
  if (!(m.area > 0)) throw InvalidMeshError("surface_centroid: the mesh has zero area");
  return m.centroid;
}

namespace detail {
/// Sum over faces of a . (b x c) with positions multiplied by 2^-e (exact) before they are
/// taken relative to `o`, so no difference overflows; the caller scales the sum back by 2^(3e).
template <TriangleMesh M>
Scalar scaled_triple_products(const M& mesh, const Vector3& o, int e) {
  Scalar sum = 0;
  const Index nf = num_faces(mesh);
  auto scaled = [e](const Vector3& p) {
    return Vector3(p.unaryExpr([e](Scalar x) { return std::ldexp(x, -e); }));
  };
  const Vector3 os = scaled(o);
  auto rel = [&](Index v) { return Vector3(scaled(position(mesh, v)) - os); };
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    const Vector3 a = rel(t[0]), b = rel(t[1]), c = rel(t[2]);
    sum += a.dot(b.cross(c));
  }
  return sum;
}
}  // namespace detail

/// Signed volume in cubic metres, sum over faces of a . (b x c) / 6. Positive for a closed mesh
/// oriented counter-clockwise seen from outside; for an open mesh it depends on the origin and is
/// only a number, not a volume. Positions are taken relative to vertex 0 (accurate far from the
/// origin; translation invariant for closed meshes). When the sum over- or underflows at the
/// mesh's scale it is recomputed with positions rescaled by a power of two; +inf or -inf only if
/// the volume itself exceeds the double range. O(#F). Indices must be valid (see check_mesh).
template <TriangleMesh M>
Scalar signed_volume(const M& mesh) {
  const Vector3 o = num_vertices(mesh) > 0 ? Vector3(position(mesh, 0)) : Vector3::Zero();
  Scalar sum = 0;
  const Index nf = num_faces(mesh);
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    const Vector3 a = Vector3(position(mesh, t[0])) - o, b = Vector3(position(mesh, t[1])) - o,
                  c = Vector3(position(mesh, t[2])) - o;
    sum += a.dot(b.cross(c));
  }
  if (std::isfinite(sum) && (sum == 0 || std::abs(sum) >= 1e-290)) return sum / 6.0;
  Scalar extent = 0;  // largest |coordinate - o|, in halves to stay finite
  for (Index v = 0; v < num_vertices(mesh); ++v)
    extent = std::max(extent, (0.5 * Vector3(position(mesh, v)) - 0.5 * o).cwiseAbs().maxCoeff());
  const int e = detail::binary_exponent(extent) + 1;
  if (e == 1 && extent == 0) return sum / 6.0;
  return std::ldexp(detail::scaled_triple_products(mesh, o, e) / 6.0, 3 * e);
}

/// Axis-aligned box, in metres. `empty()` when the mesh has no vertices.
struct BoundingBox {
  Vector3 min = Vector3::Constant(infinity);
  Vector3 max = Vector3::Constant(-infinity);
  bool empty() const { return !(min.array() <= max.array()).all(); }
  Vector3 diagonal() const { return empty() ? Vector3::Zero() : Vector3(max - min); }
};

/// Bounding box of all vertices (referenced or not). Non-finite coordinates are skipped.
template <TriangleMesh M>
BoundingBox bounding_box(const M& mesh) {
  BoundingBox box;
  const Index nv = num_vertices(mesh);
  for (Index v = 0; v < nv; ++v) {
    const Vector3 p = position(mesh, v);
    if (!p.allFinite()) continue;
    box.min = box.min.cwiseMin(p);
    box.max = box.max.cwiseMax(p);
  }
  return box;
}

}  // namespace descry
