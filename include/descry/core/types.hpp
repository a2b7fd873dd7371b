// SPDX-License-Identifier: MPL-2.0
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>

static_assert(EIGEN_VERSION_AT_LEAST(3, 4, 0), "descry needs Eigen 3.4 or newer");

namespace descry {

/// Index of a vertex, face or edge. 32-bit like libigl's `F`: meshes up to 2^31-1 elements.
using Index = std::int32_t;

/// Working precision of all geometry. Coordinates are in metres.
using Scalar = double;

using Vector3 = Eigen::Vector3d;
using Vector2 = Eigen::Vector2d;
/// #V by 3 vertex positions (libigl convention).
using VertexMatrix = Eigen::Matrix<Scalar, Eigen::Dynamic, 3>;
/// #F by 3 vertex indices per face, counter-clockwise seen from outside.
using FaceMatrix = Eigen::Matrix<Index, Eigen::Dynamic, 3>;
/// One scalar per vertex (a Morse function, a distance field, an eigenvector).
using VertexField = Eigen::VectorXd;

inline constexpr Scalar infinity = std::numeric_limits<Scalar>::infinity();

}  // namespace descry
