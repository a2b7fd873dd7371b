// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/mesh/check.hpp>
#include <descry/mesh/eigen_mesh.hpp>
#include <limits>
#include <string>

#include "support/meshes.hpp"

using namespace descry;

namespace {
// The message and elements() of the InvalidMeshError `f` throws.
template <class F>
std::pair<std::string, std::vector<std::int64_t>> mesh_error_of(F&& f) {
  try {
    f();
  } catch (const InvalidMeshError& e) {
    return {e.what(), e.elements()};
  }
  FAIL("no InvalidMeshError");
  return {};
}
}  // namespace

TEST_SUITE("mesh") {
  TEST_CASE("check_mesh: a clean mesh passes; NaN, out-of-range and repeated indices name the element") {
    CHECK_NOTHROW(check_mesh(test::box()));
    CHECK_NOTHROW(check_mesh(EigenMesh{}));  // empty is well formed (check_nonempty rejects it)

    EigenMesh nan = test::box();
    nan.V(5, 1) = std::numeric_limits<double>::quiet_NaN();
    auto [m1, e1] = mesh_error_of([&] { check_mesh(nan, "shape_histogram"); });
    CHECK(m1 == "shape_histogram: vertex 5 has a non-finite coordinate");
    CHECK(e1 == std::vector<std::int64_t>{5});

    EigenMesh range = test::box();
    range.F(3, 2) = 8;
    auto [m2, e2] = mesh_error_of([&] { check_mesh(range); });
    CHECK(m2 == "mesh: face 3 has vertex index 8 outside [0, 8)");
    CHECK(e2 == std::vector<std::int64_t>{3});
    range.F(3, 2) = -1;
    CHECK_THROWS_AS(check_mesh(range), InvalidMeshError);

    EigenMesh rep = test::box();
    rep.F.row(11) << 4, 2, 4;
    auto [m3, e3] = mesh_error_of([&] { check_mesh(rep); });
    CHECK(m3.find("face 11 repeats a vertex") != std::string::npos);
    CHECK(e3 == std::vector<std::int64_t>{11});
  }

  TEST_CASE("check_nonempty: no faces or no vertices is an InvalidMeshError") {
    CHECK_NOTHROW(check_nonempty(test::tetrahedron()));
    CHECK_THROWS_AS(check_nonempty(EigenMesh{}), InvalidMeshError);
    EigenMesh points = test::tetrahedron();
    points.F.resize(0, 3);
    auto [msg, el] = mesh_error_of([&] { check_nonempty(points, "reeb"); });
    CHECK(msg == "reeb: mesh is empty (no faces)");
  }
}
