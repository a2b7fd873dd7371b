// SPDX-License-Identifier: MPL-2.0
// Closest point on a triangle in each Voronoi region (corners, edges, face) and on degenerate
// triangles, and the BVH's closest point against brute force over every triangle.
#include <doctest/doctest.h>

#include <cmath>
#include <descry/mds/triangle_bvh.hpp>
#include <random>

#include "support/meshes.hpp"

using namespace descry;

namespace {
bool near(const Vector3& a, const Vector3& b) { return (a - b).norm() <= 1e-12; }
}  // namespace

TEST_SUITE("mds") {
  TEST_CASE("closest point on a triangle: corner, edge and face regions") {
    const Vector3 a(0, 0, 0), b(2, 0, 0), c(0, 2, 0);
    // Corners: beyond each vertex, outside both adjacent edges.
    CHECK(near(closest_point_on_triangle({-1, -1, 3}, a, b, c).point, a));
    CHECK(near(closest_point_on_triangle({3, -0.5, 1}, a, b, c).point, b));
    CHECK(near(closest_point_on_triangle({-0.5, 3, -1}, a, b, c).point, c));
    // Edges: AB below, AC left, BC on the hypotenuse side.
    CHECK(near(closest_point_on_triangle({1, -2, 0}, a, b, c).point, {1, 0, 0}));
    CHECK(near(closest_point_on_triangle({-2, 0.5, 1}, a, b, c).point, {0, 0.5, 0}));
    ClosestPoint h = closest_point_on_triangle({2, 2, 0}, a, b, c);
    CHECK(near(h.point, {1, 1, 0}));
    CHECK(h.dist2 == doctest::Approx(2.0));
    // Face: straight above an inner point.
    h = closest_point_on_triangle({0.5, 0.7, -3}, a, b, c);
    CHECK(near(h.point, {0.5, 0.7, 0}));
    CHECK(h.dist2 == doctest::Approx(9.0));
    // A point of the triangle is at distance 0; the corner order does not matter.
    CHECK(closest_point_on_triangle({0.3, 0.3, 0}, a, b, c).dist2 == doctest::Approx(0.0));
    CHECK(near(closest_point_on_triangle({0.5, 0.7, -3}, c, a, b).point, {0.5, 0.7, 0}));
  }

  TEST_CASE("closest point on degenerate triangles: collinear corners, a repeated corner, a point") {
    const Vector3 a(0, 0, 0), b(1, 0, 0), c(3, 0, 0);  // collinear: the segment [a, c]
    ClosestPoint h = closest_point_on_triangle({2, 1, 0}, a, b, c);
    CHECK(std::isfinite(h.dist2));
    CHECK(near(h.point, {2, 0, 0}));
    CHECK(h.dist2 == doctest::Approx(1.0));
    CHECK(near(closest_point_on_triangle({-1, 1, 0}, a, b, c).point, a));
    CHECK(near(closest_point_on_triangle({5, 0, 1}, a, b, c).point, c));
    h = closest_point_on_triangle({0.5, 2, 0}, a, a, b);  // a repeated corner: the segment [a, b]
    CHECK(near(h.point, {0.5, 0, 0}));
    h = closest_point_on_triangle({1, 2, 2}, b, b, b);  // all corners equal: the point itself
    CHECK(near(h.point, b));
    CHECK(h.dist2 == doctest::Approx(8.0));
    // Nearly collinear (area at rounding level): still a point of the triangle, never NaN.
    h = closest_point_on_triangle({1, 1, 0}, a, {1, 1e-17, 0}, c);
    CHECK(std::isfinite(h.dist2));
    CHECK(h.dist2 == doctest::Approx(1.0));
  }

  TEST_CASE("TriangleBvh: the closest point equals brute force; early exit and point sets") {
    const EigenMesh m = test::icosphere(3);
    const TriangleBvh bvh(m.V, m.F);
    CHECK(bvh.size() == m.F.rows());
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> U(-1.6, 1.6);
    for (int k = 0; k < 200; ++k) {
      const Vector3 q(U(rng), U(rng), U(rng));
      double best = infinity;
      for (Eigen::Index f = 0; f < m.F.rows(); ++f)
        best = std::min(
            best, closest_point_on_triangle(q, m.V.row(m.F(f, 0)).transpose(), m.V.row(m.F(f, 1)).transpose(),
                                            m.V.row(m.F(f, 2)).transpose())
                      .dist2);
      const TriangleBvh::Hit h = bvh.closest(q);
      CHECK(h.dist2 == doctest::Approx(best).epsilon(1e-12));
      CHECK((h.point - q).squaredNorm() == doctest::Approx(h.dist2).epsilon(1e-9));
      const TriangleBvh::Hit early = bvh.closest_below(q, 4 * best + 1);
      CHECK(early.dist2 < 4 * best + 1);
    }
    // Without triangles the surface is the vertex set.
    const TriangleBvh pts(m.V, FaceMatrix(0, 3));
    CHECK(pts.size() == m.V.rows());
    CHECK(pts.closest(m.V.row(7).transpose() * 2.0).triangle == 7);
    FaceMatrix bad = m.F;
    bad(3, 1) = static_cast<Index>(m.V.rows());
    CHECK_THROWS_AS(TriangleBvh(m.V, bad), InvalidArgument);
  }

  TEST_CASE("TriangleBvh: the bounded query never misreports, and a search run to the end is stop-free") {
    const EigenMesh m = test::icosphere(3);
    const TriangleBvh bvh(m.V, m.F);
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> U(-1.6, 1.6), S(0, 1.5);
    for (int k = 0; k < 500; ++k) {
      const Vector3 q(U(rng), U(rng), U(rng));
      const double full = bvh.closest(q).dist2;
      // Any positive stop: below it when the true distance is, else the same value as every
      // other positive stop at most the true distance (the directed Hausdorff relies on both).
      const double ref = bvh.closest_below(q, 1e-300).dist2;
      CHECK(ref == doctest::Approx(full).epsilon(1e-12));
      for (int j = 0; j < 5; ++j) {
        const double stop = S(rng) * S(rng);
        const TriangleBvh::Hit h = bvh.closest_below(q, stop);
        if (full < stop * (1 - 1e-9)) CHECK(h.dist2 < stop);
        if (h.dist2 >= stop) CHECK(h.dist2 == ref);
        if (ref >= stop) CHECK(h.dist2 == ref);
        CHECK(h.dist2 >= full * (1 - 1e-12));
      }
    }
  }
}
