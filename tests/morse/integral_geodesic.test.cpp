// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/fast_marching.hpp>
#include <descry/geodesic/heat_method.hpp>
#include <descry/morse/height.hpp>
#include <descry/morse/integral_geodesic.hpp>
#include <limits>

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

  TEST_CASE("fixed normalisation: a reference shared by frames, scale-free, clamped") {
    using Mu = IntegralGeodesic<DijkstraGeodesics>;
    EigenMesh m = test::icosphere(2);
    m.V.col(0) *= 1.7;  // an ellipsoid, so mu is not constant
    Mu range;
    range.options.threads = 1;
    const IntegralGeodesicResult r = range.compute(m);
    CHECK(r.area == doctest::Approx(lumped_vertex_areas(m).sum()).epsilon(1e-14));
    const VertexField s = Mu::scale_free(r.mu_raw, r.area);
    CHECK((s - r.mu_raw / std::pow(r.area, 1.5)).cwiseAbs().maxCoeff() <= 1e-15 * s.maxCoeff());
    // The frame's own range as the reference: the same field as range (eq. 9), up to rounding.
    Mu fixed = range;
    fixed.options.normalization = MuNormalization::fixed;
    fixed.options.reference = {s.minCoeff(), s.maxCoeff()};
    const VertexField f = fixed.values(m);
    CHECK((f - r.mu).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(f.minCoeff() >= 0.0);
    CHECK(f.maxCoeff() <= 1.0);
    // Scale-free: the same reference gives the same field on the mesh scaled by 3 (range and
    // hilaga divide by the frame's own mu; fixed by A^{3/2}).
    EigenMesh big = m;
    big.V *= 3.0;
    CHECK((fixed.values(big) - f).cwiseAbs().maxCoeff() < 1e-9);
    // A narrower reference: linear inside it, clamped to 0 below and 1 above.
    const Scalar lo = s.minCoeff() + 0.25 * (s.maxCoeff() - s.minCoeff());
    const Scalar hi = s.minCoeff() + 0.5 * (s.maxCoeff() - s.minCoeff());
    fixed.options.reference = {lo, hi};
    const VertexField c = fixed.values(m);
    Index below = 0, above = 0;
    for (Index v = 0; v < c.size(); ++v) {
      CAPTURE(v);
      if (s[v] <= lo) {
        CHECK(c[v] == 0.0);
        ++below;
      } else if (s[v] >= hi) {
        CHECK(c[v] == 1.0);
        ++above;
      } else {
        CHECK(c[v] == doctest::Approx((s[v] - lo) / (hi - lo)).epsilon(1e-12));
      }
    }
    CHECK(below > 0);
    CHECK(above > 0);
    // A reference wider than the frame: the field uses part of [0, 1] only.
    fixed.options.reference = {s.minCoeff() - 1.0, s.maxCoeff() + 1.0};
    const VertexField w = fixed.values(m);
    CHECK(w.minCoeff() > 0.0);
    CHECK(w.maxCoeff() < 1.0);
    // The static normalisation agrees with compute().
    CHECK((Mu::normalize(r.mu_raw, fixed.options, r.area) - w).cwiseAbs().maxCoeff() == 0.0);
  }

  TEST_CASE("fixed normalisation refuses a bad reference") {
    using Mu = IntegralGeodesic<DijkstraGeodesics>;
    const auto m = test::icosphere(1);
    Mu mu;
    mu.options.normalization = MuNormalization::fixed;
    const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
    for (const MuReference ref :
         {MuReference{}, MuReference{0.5, 0.5}, MuReference{0.6, 0.5}, MuReference{nan, 1.0},
          MuReference{0.0, nan}, MuReference{-inf, 1.0}, MuReference{0.0, inf}}) {
      CAPTURE(ref.lo);
      CAPTURE(ref.hi);
      mu.options.reference = ref;
      CHECK_THROWS_AS(mu.values(m), InvalidArgument);
      CHECK_THROWS_AS(Mu::normalize(VertexField::Ones(3), mu.options, 1.0), InvalidArgument);
    }
    // The reference of another normalisation is not looked at.
    mu.options.normalization = MuNormalization::range;
    mu.options.reference = {1.0, 0.0};
    CHECK_NOTHROW(mu.values(m));
    // The two-argument normalize has no reference.
    CHECK_THROWS_AS(Mu::normalize(VertexField::Ones(3), MuNormalization::fixed), InvalidArgument);
    // A reference in the cache tag, with every digit.
    mu.options.normalization = MuNormalization::fixed;
    mu.options.reference = {0.1, 2.0 / 3.0};
    CHECK(fixed_reference_tag(mu.options) == ";mu_ref=0.10000000000000001,0.66666666666666663");
    mu.options.normalization = MuNormalization::hilaga;
    CHECK(fixed_reference_tag(mu.options).empty());
  }

  TEST_CASE("bad meshes") {
    auto m = test::tetrahedron();
    m.V(0, 0) = std::nan("");
    CHECK_THROWS_AS(IntegralGeodesic<DijkstraGeodesics>{}.values(m), InvalidMeshError);
    CHECK_THROWS_AS(HeightFunction{}.values(m), InvalidMeshError);
    CHECK_THROWS_AS(IntegralGeodesic<DijkstraGeodesics>{}.values(EigenMesh{}), InvalidMeshError);
  }
}
