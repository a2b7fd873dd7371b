// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/mesh/eigen_mesh.hpp>
#include <type_traits>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("mesh") {
  TEST_CASE("EigenMesh: the TriangleMesh functions read V and F") {
    const EigenMesh m = test::tetrahedron();
    CHECK(num_vertices(m) == 4);
    CHECK(num_faces(m) == 4);
    CHECK(position(m, 3) == Vector3(-1, -1, 1));
    CHECK(face(m, 1) == std::array<Index, 3>{0, 3, 1});
    // to_eigen_mesh of an EigenMesh is the mesh itself, not a copy.
    CHECK(&to_eigen_mesh(m) == &m);
  }

  TEST_CASE("MeshView over libigl-style float V and long F: same mesh, no copy, converted on access") {
    const EigenMesh ref = test::icosphere(1);
    const Eigen::MatrixXf V = ref.V.cast<float>();
    using LongF = Eigen::Matrix<long, Eigen::Dynamic, Eigen::Dynamic>;
    const LongF F = ref.F.cast<long>();
    const MeshView<Eigen::MatrixXf, LongF> view(V, F);
    static_assert(TriangleMesh<MeshView<Eigen::MatrixXf, LongF>>);
    CHECK(&view.V() == &V);
    CHECK(&view.F() == &F);
    CHECK(num_vertices(view) == num_vertices(ref));
    CHECK(num_faces(view) == num_faces(ref));
    CHECK(position(view, 7) == V.row(7).cast<double>().transpose());
    CHECK(face(view, 11) == face(ref, 11));
    const EigenMesh copy = to_eigen_mesh(view);
    CHECK(copy.F == ref.F);
    CHECK(copy.V == V.cast<double>());
    CHECK((copy.V - ref.V).cwiseAbs().maxCoeff() < 1e-6);  // float rounding only
  }
}
