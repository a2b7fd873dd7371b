// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Global measures of a triangle mesh: surface area, signed enclosed volume (divergence
/// theorem) and the axis-aligned bounding box.

#include <Eigen/Geometry>

#include "descry/core/concepts.hpp"
#include "descry/core/types.hpp"

namespace descry {

/// Area of triangle f in square metres (half the norm of the edge cross product).
template <TriangleMesh M>
Scalar face_area(const M& mesh, Index f) {
  const auto t = face(mesh, f);
  const Vector3 a = position(mesh, t[0]), b = position(mesh, t[1]), c = position(mesh, t[2]);
  return 0.5 * (b - a).cross(c - a).norm();
}

/// Total surface area in square metres. Indices must be valid (see check_mesh).
template <TriangleMesh M>
Scalar surface_area(const M& mesh) {
  Scalar sum = 0;
  const Index nf = num_faces(mesh);
  for (Index f = 0; f < nf; ++f) sum += face_area(mesh, f);
  return sum;
}

/// Signed volume in cubic metres, sum over faces of a . (b x c) / 6. Positive for a closed mesh
/// oriented counter-clockwise seen from outside; for an open mesh it depends on the origin and is
/// only a number, not a volume. Indices must be valid (see check_mesh).
template <TriangleMesh M>
Scalar signed_volume(const M& mesh) {
  Scalar sum = 0;
  const Index nf = num_faces(mesh);
  // Centring on a vertex keeps the sum accurate for meshes far from the origin; the result is
  // translation invariant for closed meshes.
  const Vector3 o = num_vertices(mesh) > 0 ? Vector3(position(mesh, 0)) : Vector3::Zero();
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    const Vector3 a = Vector3(position(mesh, t[0])) - o, b = Vector3(position(mesh, t[1])) - o,
                  c = Vector3(position(mesh, t[2])) - o;
    sum += a.dot(b.cross(c));
  }
  return sum / 6.0;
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
