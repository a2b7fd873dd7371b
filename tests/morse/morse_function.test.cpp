// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/morse/morse_function.hpp>
#include <limits>
#include <string>

#include "support/meshes.hpp"

using namespace descry;

namespace {
struct Named {
  static const char* name() { return "named-v1"; }
  VertexField values(const EigenMesh& m) const { return VertexField::Zero(m.V.rows()); }
};
struct NoValues {};
}  // namespace

TEST_SUITE("morse") {
  TEST_CASE("MorseFunction: anything with values(mesh) -> VertexField") {
    static_assert(MorseFunction<FieldFunction>);
    static_assert(MorseFunction<Named>);
    static_assert(MorseFunction<Normalized<Named>>);
    static_assert(!MorseFunction<NoValues>);
    CHECK(morse_tag(Named{}) == "named-v1");
    CHECK(!morse_tag(FieldFunction{}).empty());  // the C++ type name when there is no name()
    CHECK(morse_tag(FieldFunction{}) == morse_tag(FieldFunction{{VertexField::Ones(3)}}));
  }

  TEST_CASE("check_vertex_field: one finite value per vertex, else InvalidArgument naming it") {
    VertexField f(3);
    f << 0, 1, 2;
    CHECK_NOTHROW(check_vertex_field(f, 3, "t"));
    CHECK_THROWS_WITH_AS(check_vertex_field(f, 4, "t"), "t: 3 values for a mesh of 4 vertices",
                         InvalidArgument);
    f(1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH_AS(check_vertex_field(f, 3, "t"), "t: value of vertex 1 is not finite",
                         InvalidArgument);
    f(1) = -std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(check_vertex_field(f, 3, "t"), InvalidArgument);
  }

  TEST_CASE("normalize_to_unit_range: (x - min) / (max - min); constant -> zeros; empty stays empty") {
    VertexField x(4);
    x << 3, -1, 7, 1;
    const VertexField n = normalize_to_unit_range(x);
    CHECK(n(0) == 0.5);
    CHECK(n(1) == 0.0);
    CHECK(n(2) == 1.0);
    CHECK(n(3) == 0.25);
    CHECK(normalize_to_unit_range(VertexField::Constant(5, 2.5)) == VertexField::Zero(5));
    CHECK(normalize_to_unit_range(VertexField()).size() == 0);
    x(2) = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(normalize_to_unit_range(x), InvalidArgument);
  }

  TEST_CASE("FieldFunction gives its field back on a mesh of that size; Normalized rescales any function") {
    const EigenMesh m = test::tetrahedron();
    VertexField f(4);
    f << 2, 4, 6, 10;
    CHECK(FieldFunction{f}.values(m) == f);
    const VertexField n = Normalized<FieldFunction>{{f}}.values(m);
    CHECK(n(0) == 0.0);
    CHECK(n(1) == 0.25);
    CHECK(n(3) == 1.0);
    CHECK_THROWS_AS(FieldFunction{VertexField::Ones(3)}.values(m), InvalidArgument);
  }
}
