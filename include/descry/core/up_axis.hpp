// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The vertical axis. descry measures in metres with +Z up by default (eq. 1 of Huang et al.);
/// every option struct that needs "up" takes a `Vector3 up` defaulting to `default_up()`.

#include <Eigen/Geometry>
#include <cmath>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry {

inline Vector3 default_up() { return Vector3::UnitZ(); }

/// A right-handed orthonormal frame (e1, e2, up) around a vertical axis: `e1` is the azimuth-zero
/// direction, `e2 = up x e1`. Deterministic: e1 is the world axis least aligned with `up`,
/// projected, so +Z up gives e1 = +X, e2 = +Y.
struct VerticalFrame {
  Vector3 e1, e2, up;
};

/// \throws InvalidArgument if `up` is zero or not finite.
inline VerticalFrame make_vertical_frame(const Vector3& up) {
  const double n = up.norm();
  if (!(n > 0.0) || !std::isfinite(n))
    throw InvalidArgument("vertical axis must be a finite non-zero vector");
  VerticalFrame fr;
  fr.up = up / n;
  Eigen::Index k = 0;
  fr.up.cwiseAbs().minCoeff(&k);
  Vector3 a = Vector3::Unit(k);
  fr.e1 = (a - a.dot(fr.up) * fr.up).normalized();
  fr.e2 = fr.up.cross(fr.e1);
  return fr;
}

}  // namespace descry
