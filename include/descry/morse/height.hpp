// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `HeightFunction`: f(v) = <p_v, axis> / |axis|, the height along an axis in metres. The
/// classic Morse function of Reeb-graph textbooks: on an upright torus it has one minimum, two
/// saddles and one maximum. Not invariant to rotation; tilt the axis slightly to avoid the
/// degenerate (non-generic) symmetric cases.

#include <Eigen/Geometry>  // core/up_axis.hpp uses cross() without including it
#include <cmath>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/up_axis.hpp"
#include "descry/mesh/check.hpp"
#include "descry/morse/morse_function.hpp"

namespace descry {

/// Height along `axis` (default up, +Z), metres.
struct HeightFunction {
  Vector3 axis = default_up();

  /// \throws InvalidArgument if the axis is zero or not finite; InvalidMeshError for NaN
  ///         coordinates or bad indices (check_mesh).
  template <TriangleMesh M>
  VertexField values(const M& mesh) const {
    const Scalar n = axis.norm();
    if (!(n > 0.0) || !std::isfinite(n))
      throw InvalidArgument("HeightFunction: axis must be a finite non-zero vector");
    check_mesh(mesh, "HeightFunction");
    const Vector3 a = axis / n;
    const Index nv = num_vertices(mesh);
    VertexField f(nv);
    for (Index v = 0; v < nv; ++v) f[v] = Vector3(position(mesh, v)).dot(a);
    return f;
  }
};

static_assert(MorseFunction<HeightFunction>);

}  // namespace descry
