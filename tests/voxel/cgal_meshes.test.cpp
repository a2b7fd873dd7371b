// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>

#include <descry/io/read_mesh.hpp>
#include <descry/voxel/voxelize.hpp>

#include "support/meshes.hpp"

using namespace descry;

namespace {
double enclosed_volume(const EigenMesh& m) {
  double v = 0;
  for (Index f = 0; f < num_faces(m); ++f) {
    const Vector3 a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    v += a.dot(b.cross(c)) / 6.0;
  }
  return std::abs(v);
}
}  // namespace

TEST_SUITE("voxel") {
  TEST_CASE("closed CGAL meshes: voxel volume converges to the exact volume") {
    for (const char* name : {"meshes/elephant.off", "meshes/sphere.off", "meshes/double-torus-example.off",
                             "meshes/cube.off", "meshes/knot1.off"}) {
      CAPTURE(name);
      const EigenMesh m = read_mesh(test::cgal_mesh(name));
      REQUIRE(faces_form_cycle(m));
      const double exact = enclosed_volume(m);
      double prev = infinity;
      for (Index n : {24, 48, 96}) {
        VoxelGridOptions o;
        o.resolution = n;
        const auto v = voxelize(m, o);
        const double err = std::abs(v.volume() - exact) / exact;
        CAPTURE(n);
        CHECK(err < prev * 1.05 + 1e-3);
        prev = err;
      }
      CHECK(prev < 0.02);
    }
  }

  TEST_CASE("a CGAL mesh with holes: only the winding path accepts it") {
    const EigenMesh m = read_mesh(test::cgal_mesh("meshes/elephant-with-holes.off"));
    const EigenMesh full = read_mesh(test::cgal_mesh("meshes/elephant.off"));
    VoxelGridOptions o;
    o.resolution = 12;
    CHECK_THROWS_AS(voxelize(m, o), InvalidMeshError);
    const auto g = make_voxel_grid(full, o);
    const auto w = voxelize(m, g, {InsideTest::winding});
    const auto c = voxelize(full, g);
    CHECK(w.used_winding);
    // Same animal: the holes are bridged by the winding number.
    CHECK(double(w.occupied) == doctest::Approx(double(c.occupied)).epsilon(0.2));
  }
}
