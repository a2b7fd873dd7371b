// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The mesh concept every algorithm in descry is written against.
///
/// A type `M` models `TriangleMesh` when these free functions are found by argument-dependent
/// lookup (CGAL/BGL style, so no mesh has to inherit from anything):
///
/// | expression          | result                                  |
/// |---------------------|-----------------------------------------|
/// | `num_vertices(m)`   | number of vertices, convertible to Index |
/// | `num_faces(m)`      | number of triangles, convertible to Index |
/// | `position(m, v)`    | vertex v in metres, convertible to Eigen::Vector3d |
/// | `face(m, f)`        | the three vertex indices of triangle f, `std::array<Index, 3>` |
///
/// Faces are oriented counter-clockwise seen from outside. Models shipped: `EigenMesh` (owning),
/// `MeshView` (zero-copy over libigl-style V, F); examples/adapt_mesh shows a user's own type.

#include <array>
#include <concepts>

#include "descry/core/types.hpp"

namespace descry {

template <class M>
concept TriangleMesh = requires(const M& m, Index i) {
  { num_vertices(m) } -> std::convertible_to<Index>;
  { num_faces(m) } -> std::convertible_to<Index>;
  { position(m, i) } -> std::convertible_to<Vector3>;
  { face(m, i) } -> std::convertible_to<std::array<Index, 3>>;
};

}  // namespace descry
