// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/fast_marching.hpp>
#include <descry/geodesic/heat_method.hpp>
#include <descry/morse/height.hpp>
#include <descry/morse/integral_geodesic.hpp>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("morse") {
  TEST_CASE("integral geodesic: cover, normalisations, threads") {
    static_assert(MorseFunction<IntegralGeodesic<DijkstraGeodesics>>);
    const auto m = test::torus(32, 16);
    IntegralGeodesic<DijkstraGeodesics> mu;
    mu.options.threads = 1;
    const IntegralGeodesicResult r = mu.compute(m);
    const Scalar area = lumped_vertex_areas(m).sum();
    Scalar cells = 0;
    for (Scalar a : r.base_areas) cells += a;
    CHECK(cells == doctest::Approx(area).epsilon(1e-12));
    CHECK(r.radius == doctest::Approx(std::sqrt(0.005 * area)));
    CHECK(r.bases.size() > 20);
    CHECK(r.mu.minCoeff() == 0.0);
    CHECK(r.mu.maxCoeff() == doctest::Approx(1.0));
    // A rotationally symmetric torus: mu depends only on the distance to the axis, so the
    // outer equator is the maximum and the inner one the minimum (up to the cover's sampling).
    Index vmax = 0, vmin = 0;
    r.mu.maxCoeff(&vmax);
    r.mu.minCoeff(&vmin);
    CHECK(m.V.row(vmax).head<2>().norm() > 1.2);
    CHECK(m.V.row(vmin).head<2>().norm() < 0.8);
    mu.options.threads = 3;
    const IntegralGeodesicResult t = mu.compute(m);
    CHECK((t.mu_raw - r.mu_raw).cwiseAbs().maxCoeff() <= 1e-9 * r.mu_raw.maxCoeff());
    const VertexField h = IntegralGeodesic<DijkstraGeodesics>::normalize(r.mu_raw, MuNormalization::hilaga);
    CHECK(h.minCoeff() == 0.0);
    CHECK(h.maxCoeff() == doctest::Approx(1.0 - r.mu_raw.minCoeff() / r.mu_raw.maxCoeff()));
    mu.options.c = -1;
    CHECK_THROWS_AS(mu.compute(m), InvalidArgument);
  }

  TEST_CASE("mu_N is invariant to rigid motion and uniform scale") {
    const auto m = test::icosphere(2);
    EigenMesh b = m;
    b.V.col(0) *= 1.7;  // an ellipsoid, so mu is not constant
    EigenMesh moved = b;
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
    for (Index v = 0; v < b.V.rows(); ++v)
      moved.V.row(v) = (2.5 * R * Vector3(b.V.row(v).transpose()) + Vector3(3, -1, 4)).transpose();
    const IntegralGeodesic<DijkstraGeodesics> mu;
    const VertexField a = mu.values(b), c = mu.values(moved);
    CHECK((a - c).cwiseAbs().maxCoeff() < 1e-9);
    CHECK(a.maxCoeff() - a.minCoeff() == doctest::Approx(1.0));
  }

  TEST_CASE("integral geodesic on other backends agrees with Dijkstra's") {
    EigenMesh m = test::icosphere(3);
    m.V.col(0) *= 2.0;
    const VertexField d = IntegralGeodesic<DijkstraGeodesics>{}.values(m);
    const VertexField f = IntegralGeodesic<FastMarchingGeodesics>{}.values(m);
    const VertexField h = IntegralGeodesic<HeatMethod>{}.values(m);
    // Dijkstra over-estimates (metrication), so compare shapes: strong correlation, and the
    // maxima at the ends of the long axis for every backend.
    auto corr = [](const VertexField& a, const VertexField& b) {
      const Eigen::ArrayXd x = a.array() - a.mean(), y = b.array() - b.mean();
      return (x * y).sum() / std::sqrt((x * x).sum() * (y * y).sum());
    };
    CHECK(corr(d, f) > 0.97);
    CHECK(corr(d, h) > 0.97);
    CHECK(corr(f, h) > 0.97);
    for (const VertexField* x : {&d, &f, &h}) {
      Index v = 0;
      x->maxCoeff(&v);
      CHECK(std::abs(m.V(v, 0)) > 1.9);
    }
  }

  TEST_CASE("bad meshes") {
    auto m = test::tetrahedron();
    m.V(0, 0) = std::nan("");
    CHECK_THROWS_AS(IntegralGeodesic<DijkstraGeodesics>{}.values(m), InvalidMeshError);
    CHECK_THROWS_AS(HeightFunction{}.values(m), InvalidMeshError);
    CHECK_THROWS_AS(IntegralGeodesic<DijkstraGeodesics>{}.values(EigenMesh{}), InvalidMeshError);
  }
}
