// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The default mesh types: `EigenMesh` owns a #V by 3 double matrix and a #F by 3 index matrix
/// (libigl's V, F); `MeshView` refers to a caller's V and F without copying. Both model
/// `TriangleMesh`. `to_eigen_mesh(m)` copies any model into an `EigenMesh`.

#include <array>

#include "descry/core/assert.hpp"
#include "descry/core/concepts.hpp"
#include "descry/core/types.hpp"

namespace descry {

/// Owning triangle mesh. V: #V by 3 positions in metres; F: #F by 3 vertex indices, CCW.
struct EigenMesh {
  VertexMatrix V;
  FaceMatrix F;
};

inline Index num_vertices(const EigenMesh& m) { return static_cast<Index>(m.V.rows()); }
inline Index num_faces(const EigenMesh& m) { return static_cast<Index>(m.F.rows()); }
inline Vector3 position(const EigenMesh& m, Index v) {
  DESCRY_ASSERT(v >= 0 && v < m.V.rows());
  return m.V.row(v).transpose();
}
inline std::array<Index, 3> face(const EigenMesh& m, Index f) {
  DESCRY_ASSERT(f >= 0 && f < m.F.rows());
  return {m.F(f, 0), m.F(f, 1), m.F(f, 2)};
}

/// Zero-copy view over any Eigen V (#V by 3, floating) and F (#F by 3, integral) that outlive it,
/// e.g. the `Eigen::MatrixXd V; Eigen::MatrixXi F;` of libigl code.
template <class DerivedV, class DerivedF>
class MeshView {
 public:
  MeshView(const Eigen::MatrixBase<DerivedV>& V, const Eigen::MatrixBase<DerivedF>& F)
      : V_(V.derived()), F_(F.derived()) {
    DESCRY_ASSERT(V.cols() == 3 && F.cols() == 3);
  }
  const DerivedV& V() const { return V_; }
  const DerivedF& F() const { return F_; }

 private:
  const DerivedV& V_;
  const DerivedF& F_;
};

template <class DV, class DF>
Index num_vertices(const MeshView<DV, DF>& m) {
  return static_cast<Index>(m.V().rows());
}
template <class DV, class DF>
Index num_faces(const MeshView<DV, DF>& m) {
  return static_cast<Index>(m.F().rows());
}
template <class DV, class DF>
Vector3 position(const MeshView<DV, DF>& m, Index v) {
  return Vector3(static_cast<double>(m.V()(v, 0)), static_cast<double>(m.V()(v, 1)),
                 static_cast<double>(m.V()(v, 2)));
}
template <class DV, class DF>
std::array<Index, 3> face(const MeshView<DV, DF>& m, Index f) {
  return {static_cast<Index>(m.F()(f, 0)), static_cast<Index>(m.F()(f, 1)), static_cast<Index>(m.F()(f, 2))};
}

static_assert(TriangleMesh<EigenMesh>);
static_assert(TriangleMesh<MeshView<Eigen::MatrixXd, Eigen::MatrixXi>>);

/// Copies any TriangleMesh into contiguous arrays (what most algorithms iterate over).
template <TriangleMesh M>
EigenMesh to_eigen_mesh(const M& m) {
  EigenMesh out;
  const Index nv = num_vertices(m), nf = num_faces(m);
  out.V.resize(nv, 3);
  out.F.resize(nf, 3);
  for (Index v = 0; v < nv; ++v) out.V.row(v) = Vector3(position(m, v)).transpose();
  for (Index f = 0; f < nf; ++f) {
    const std::array<Index, 3> t = face(m, f);
    out.F.row(f) << t[0], t[1], t[2];
  }
  return out;
}

/// Overload that avoids the copy when the input already is an EigenMesh.
inline const EigenMesh& to_eigen_mesh(const EigenMesh& m) { return m; }

}  // namespace descry
