// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/synth/body.hpp>
#include <descry/synth/remesh.hpp>

using namespace descry;
using namespace descry::synth;

namespace {
ImplicitSurface ball(double r) {
  ImplicitSurface s;
  s.primitives.push_back(ellipsoid(Vector3(0.1, -0.2, 0.3), Vector3::Constant(r), Attachment::rigid(0), 0.0));
  return s;
}
// A closed ring of capsules: a solid torus, genus 1.
ImplicitSurface ring(double R, double r, int n) {
  ImplicitSurface s;
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * M_PI * i / n, a1 = 2 * M_PI * (i + 1) / n;
    s.primitives.push_back(round_cone(Vector3(R * std::cos(a0), R * std::sin(a0), 0),
                                      Vector3(R * std::cos(a1), R * std::sin(a1), 0), r, r,
                                      Attachment::rigid(0), Attachment::rigid(0), 0.01));
  }
  return s;
}
}  // namespace

TEST_SUITE("synth") {
  TEST_CASE("primitive distances are exact where they should be") {
    // Round cone: capsule of radius 0.1 from the origin to (0,0,1).
    CHECK(round_cone_distance(Vector3(0.3, 0, 0.5), Vector3::Zero(), Vector3::UnitZ(), 0.1, 0.1) ==
          doctest::Approx(0.2));
    CHECK(round_cone_distance(Vector3(0, 0, -0.5), Vector3::Zero(), Vector3::UnitZ(), 0.1, 0.1) ==
          doctest::Approx(0.4));
    CHECK(round_cone_distance(Vector3(0, 0, 0.5), Vector3::Zero(), Vector3::UnitZ(), 0.2, 0.1) ==
          doctest::Approx(-0.15).epsilon(0.01));
    // Capped cone (a cylinder here): flat end and side.
    CHECK(capped_cone_distance(Vector3(0, 0, 1.3), Vector3::Zero(), Vector3::UnitZ(), 0.2, 0.2, 0.0) ==
          doctest::Approx(0.3));
    CHECK(capped_cone_distance(Vector3(0.5, 0, 0.5), Vector3::Zero(), Vector3::UnitZ(), 0.2, 0.2, 0.0) ==
          doctest::Approx(0.3));
    CHECK(capped_cone_distance(Vector3(0.1, 0, 0.5), Vector3::Zero(), Vector3::UnitZ(), 0.2, 0.2, 0.0) ==
          doctest::Approx(-0.1));
    // Ellipsoid: exact on the surface and for spheres.
    CHECK(ellipsoid_distance(Vector3(0.5, 0, 0), Vector3::Zero(), Vector3(0.5, 0.2, 0.1),
                             Eigen::Matrix3d::Identity()) == doctest::Approx(0.0));
    CHECK(ellipsoid_distance(Vector3(0, 0.7, 0), Vector3::Zero(), Vector3::Constant(0.5),
                             Eigen::Matrix3d::Identity()) == doctest::Approx(0.2));
    CHECK(smooth_min(1.0, 2.0, 0.5) == 1.0);
    CHECK(smooth_min(1.0, 1.0, 0.4) == doctest::Approx(0.9));
  }

  TEST_CASE("marching tetrahedra of a ball: closed sphere on the surface, outward faces") {
    const double r = 0.25;
    PolygonizeOptions po;
    po.cell = 0.04;
    const EigenMesh m = polygonize(ball(r), po);
    const SurfaceTopology t = surface_topology(m);
    CHECK(t.is_sphere());
    CHECK(t.genus() == 0);
    CHECK(t.edges * 2 == t.faces * 3);
    double max_err = 0, volume = 0;
    const Vector3 c(0.1, -0.2, 0.3);
    for (Index v = 0; v < num_vertices(m); ++v)
      max_err = std::max(max_err, std::abs((position(m, v) - c).norm() - r));
    for (Index f = 0; f < num_faces(m); ++f)
      volume +=
          (position(m, m.F(f, 0)) - c).dot((position(m, m.F(f, 1)) - c).cross(position(m, m.F(f, 2)) - c)) /
          6;
    CHECK(max_err < 0.25 * po.cell);  // linear interpolation error of a curved level set
    CHECK(volume > 0);                // counter-clockwise seen from outside
    CHECK(volume == doctest::Approx(4.0 / 3.0 * M_PI * r * r * r).epsilon(0.08));
  }

  TEST_CASE("a ring of capsules polygonises to a torus: genus 1 is detected") {
    PolygonizeOptions po;
    po.cell = 0.03;
    const SurfaceTopology t = surface_topology(polygonize(ring(0.4, 0.1, 12), po));
    CHECK(t.closed_manifold());
    CHECK(t.components == 1);
    CHECK(t.euler == 0);
    CHECK(t.genus() == 1);
    CHECK_FALSE(t.is_sphere());
  }

  TEST_CASE("two separate balls: two components, largest_component keeps one") {
    ImplicitSurface s = ball(0.2);
    s.primitives.push_back(ellipsoid(Vector3(1.0, 0, 0), Vector3::Constant(0.1), Attachment::rigid(0), 0.0));
    PolygonizeOptions po;
    po.cell = 0.04;
    const EigenMesh m = polygonize(s, po);
    CHECK(surface_topology(m).components == 2);
    const EigenMesh big = largest_component(m);
    const SurfaceTopology t = surface_topology(big);
    CHECK(t.is_sphere());
    CHECK(big.V.col(0).maxCoeff() < 0.5);  // the big ball at x = 0.1
  }

  TEST_CASE("decimation reaches the exact target and keeps the topology") {
    PolygonizeOptions po;
#if defined(__SANITIZE_ADDRESS__)
    po.cell = 0.03;  // still ~2K vertices to decimate, at a third of the cost under ASan
#else
    po.cell = 0.02;
#endif
    const EigenMesh m = polygonize(ring(0.4, 0.12, 16), po);
    DecimateOptions d;
    d.target_vertices = 300;
    const EigenMesh r = decimate(m, d);
    CHECK(num_vertices(r) == 300);
    const SurfaceTopology t = surface_topology(r);
    CHECK(t.closed_manifold());
    CHECK(t.genus() == 1);
    CHECK_THROWS_AS(decimate(m, DecimateOptions{.target_vertices = 3}), InvalidArgument);
  }

  TEST_CASE("bad polygonisation requests are refused") {
    PolygonizeOptions po;
    po.cell = 0.0;
    CHECK_THROWS_AS(polygonize(ball(0.2), po), InvalidArgument);
    po.cell = 1e-4;
    po.max_grid_points = 1000;
    CHECK_THROWS_AS(polygonize(ball(0.2), po), ResourceError);
    CHECK_THROWS_AS(polygonize(ImplicitSurface{}, PolygonizeOptions{}), InvalidArgument);
  }
}
