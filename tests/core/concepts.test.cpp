// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <array>
#include <descry/core/concepts.hpp>
#include <vector>

namespace concepts_test {
// A user's own mesh type: found by ADL, inherits from nothing.
struct Soup {
  std::vector<descry::Vector3> points;
  std::vector<std::array<descry::Index, 3>> tris;
};
descry::Index num_vertices(const Soup& s) { return static_cast<descry::Index>(s.points.size()); }
descry::Index num_faces(const Soup& s) { return static_cast<descry::Index>(s.tris.size()); }
descry::Vector3 position(const Soup& s, descry::Index v) { return s.points[v]; }
std::array<descry::Index, 3> face(const Soup& s, descry::Index f) { return s.tris[f]; }

// The same without face(): not a mesh.
struct PointCloud {
  std::vector<descry::Vector3> points;
};
descry::Index num_vertices(const PointCloud& s) { return static_cast<descry::Index>(s.points.size()); }
descry::Index num_faces(const PointCloud&) { return 0; }
descry::Vector3 position(const PointCloud& s, descry::Index v) { return s.points[v]; }

// position() returning something not convertible to Vector3: not a mesh.
struct FlatSoup {};
descry::Index num_vertices(const FlatSoup&) { return 0; }
descry::Index num_faces(const FlatSoup&) { return 0; }
int position(const FlatSoup&, descry::Index) { return 0; }
std::array<descry::Index, 3> face(const FlatSoup&, descry::Index) { return {0, 0, 0}; }
}  // namespace concepts_test

TEST_SUITE("core") {
  TEST_CASE("TriangleMesh: a user type with the four ADL functions models it, others do not") {
    static_assert(descry::TriangleMesh<concepts_test::Soup>);
    static_assert(!descry::TriangleMesh<concepts_test::PointCloud>);
    static_assert(!descry::TriangleMesh<concepts_test::FlatSoup>);
    static_assert(!descry::TriangleMesh<int>);
    concepts_test::Soup s{{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}}};
    CHECK(num_vertices(s) == 3);
    CHECK(num_faces(s) == 1);
    CHECK(face(s, 0)[2] == 2);
  }
}
