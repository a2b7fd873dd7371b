// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The lumped mass matrix R = diag(a_i) of a triangle mesh (eq. 2 of Mohamed & Ben Hamza), with
/// a_i the area (m^2) of the region of vertex i:
///
/// - `MassType::voronoi` (default): the *mixed* Voronoi areas of Meyer, Desbrun, Schroeder &
///   Barr (2003). A non-obtuse face gives each corner its Voronoi share,
///   (|e_ij|^2 cot(angle k) + |e_ik|^2 cot(angle j)) / 8; an obtuse face gives area/2 to the
///   obtuse corner and area/4 to the two others. The a_i tile the surface: sum a_i = area.
/// - `MassType::barycentric`: area/3 to each corner.
///
/// Faces with |u x v| below the floor of cotan_laplacian.hpp (zero-area, needle) use the
/// barycentric split, so no cotangent is ever divided by a vanishing area.
///
/// Every a_i must be > 0 for R to be positive definite. A vertex in no face (or only in
/// zero-area faces) has a_i = 0: by default that throws InvalidMeshError naming the vertices;
/// with `min_vertex_area > 0` such areas are raised to `min_vertex_area * mean(a)` instead
/// (documented tiny area; the vertex then forms its own component in spectral/heat code).

#include <Eigen/SparseCore>
#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/linalg/cotan_laplacian.hpp"
#include "descry/mesh/check.hpp"

namespace descry {

/// Which lumped vertex areas to use.
enum class MassType {
  voronoi,     ///< mixed Voronoi areas (Meyer et al. 2003)
  barycentric  ///< one third of each incident face
};

/// Options of vertex_areas() and mass_matrix().
struct MassMatrixOptions {
  MassType type = MassType::voronoi;
  /// Relative floor on |u x v| below which a face is split barycentrically (as in cotan_laplacian).
  double area_floor = 1e-10;
  /// 0: a vertex with zero area throws. > 0: zero/tiny areas are raised to this fraction of the
  /// mean vertex area (dimensionless, must be in [0, 1]).
  double min_vertex_area = 0.0;
};

/// The #V lumped vertex areas a_i in m^2.
/// \tparam M a model of TriangleMesh.
/// \throws InvalidMeshError for an empty mesh, bad coordinates or indices, or (when
///         `min_vertex_area == 0`) vertices with a_i <= 0; elements() lists those vertices.
/// \throws InvalidArgument for options outside their domain.
template <TriangleMesh M>
VertexField vertex_areas(const M& mesh, const MassMatrixOptions& opts = {}) {
  if (!(opts.area_floor >= 0.0 && opts.area_floor <= 0.1))
    throw InvalidArgument("mass_matrix: area_floor must be in [0, 0.1]");
  if (!(opts.min_vertex_area >= 0.0 && opts.min_vertex_area <= 1.0))
    throw InvalidArgument("mass_matrix: min_vertex_area must be in [0, 1]");
  check_nonempty(mesh, "mass_matrix");
  check_mesh(mesh, "mass_matrix");
  const Index nv = num_vertices(mesh), nf = num_faces(mesh);
  VertexField a = VertexField::Zero(nv);
  for (Index f = 0; f < nf; ++f) {
    const auto t = face(mesh, f);
    const Vector3 p[3] = {position(mesh, t[0]), position(mesh, t[1]), position(mesh, t[2])};
    const double area = 0.5 * (p[1] - p[0]).cross(p[2] - p[0]).norm();
    if (opts.type == MassType::barycentric) {
      for (int k = 0; k < 3; ++k) a[t[k]] += area / 3.0;
      continue;
    }
    bool clamped = false;
    const auto cot = face_cotangents(p[0], p[1], p[2], opts.area_floor, &clamped);
    if (clamped) {
      for (int k = 0; k < 3; ++k) a[t[k]] += area / 3.0;
      continue;
    }
    int obtuse = -1;
    for (int k = 0; k < 3; ++k)
      if ((p[(k + 1) % 3] - p[k]).dot(p[(k + 2) % 3] - p[k]) < 0.0) obtuse = k;
    if (obtuse >= 0) {
      for (int k = 0; k < 3; ++k) a[t[k]] += k == obtuse ? area / 2.0 : area / 4.0;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const int j = (k + 1) % 3, l = (k + 2) % 3;
      // Edge k-j is opposite corner l, edge k-l opposite corner j.
      a[t[k]] += ((p[j] - p[k]).squaredNorm() * cot[l] + (p[l] - p[k]).squaredNorm() * cot[j]) / 8.0;
    }
  }
  std::vector<std::int64_t> bad;
  double sum = 0.0;
  Index positive = 0;
  for (Index v = 0; v < nv; ++v) {
    if (a[v] > 0.0) {
      sum += a[v];
      ++positive;
    } else {
      bad.push_back(v);
    }
  }
  if (opts.min_vertex_area > 0.0 && positive > 0) {
    const double floor = opts.min_vertex_area * sum / positive;
    for (Index v = 0; v < nv; ++v) a[v] = std::max(a[v], floor);
    return a;
  }
  if (!bad.empty()) {
    std::string list;
    for (std::size_t i = 0; i < bad.size() && i < 8; ++i) list += (i ? ", " : "") + std::to_string(bad[i]);
    if (bad.size() > 8) list += ", ...";
    // The message is built before `bad` is moved into the exception (argument order is unspecified).
    std::string message = "mass_matrix: " + std::to_string(bad.size()) +
                          " vertices have zero area (in no face or only in degenerate faces): " + list +
                          " (remove unreferenced vertices or set min_vertex_area)";
    throw InvalidMeshError(std::move(message), std::move(bad));
  }
  return a;
}

/// R = diag(vertex_areas(mesh, opts)) as a #V by #V sparse diagonal matrix (m^2).
/// \throws as vertex_areas().
template <TriangleMesh M>
Eigen::SparseMatrix<double> mass_matrix(const M& mesh, const MassMatrixOptions& opts = {}) {
  const VertexField a = vertex_areas(mesh, opts);
  Eigen::SparseMatrix<double> R(a.size(), a.size());
  R.reserve(Eigen::VectorXi::Constant(a.size(), 1));
  for (Eigen::Index i = 0; i < a.size(); ++i) R.insert(i, i) = a[i];
  R.makeCompressed();
  return R;
}

}  // namespace descry
