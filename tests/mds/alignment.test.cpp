// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/mds/alignment.hpp>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "support/mds.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("mds") {
  TEST_CASE("alignment: rigid motion, reflection and re-ordering are removed") {
    std::mt19937 rng(3);
    const PointMatrix X = random_points(300, rng);
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(0.9, Vector3(1, 2, 3).normalized()) * Eigen::AngleAxisd(2.0, Vector3::UnitZ()))
            .toRotationMatrix();
    for (bool reflect : {false, true}) {
      PointMatrix Y = (X * R.transpose()).rowwise() + Eigen::RowVector3d(5, -3, 2);
      if (reflect) Y.col(1) = -Y.col(1);
      std::vector<Eigen::Index> perm(300);
      std::iota(perm.begin(), perm.end(), 0);
      std::shuffle(perm.begin(), perm.end(), rng);
      PointMatrix Yp(300, 3);
      for (int i = 0; i < 300; ++i) Yp.row(i) = Y.row(perm[i]);
      CHECK(aligned_distance(X, Yp).distance < 1e-9);
      AlignmentOptions icp;
      icp.method = AlignmentMethod::principal_axes_icp;
      CHECK(aligned_distance(X, Yp, icp).distance < 1e-9);
      AlignmentOptions none;
      none.method = AlignmentMethod::none;
      CHECK(aligned_distance(X, Yp, none).distance > 1.0);
      CHECK(aligned_distance(X, Yp, {}, ChamferDistance{}).distance < 1e-9);
    }
    const PrincipalFrame f = principal_frame(X);
    CHECK(f.variances[0] >= f.variances[1]);
    CHECK(f.variances[1] >= f.variances[2]);
    const PointMatrix A = to_principal_axes(X);
    CHECK(A.colwise().mean().norm() < 1e-12);
    const Eigen::Matrix3d cov = A.transpose() * A / 300.0;
    CHECK(std::abs(cov(0, 1)) < 1e-10);
    CHECK(std::abs(cov(0, 2)) < 1e-10);
    CHECK(std::abs(cov(1, 2)) < 1e-10);
  }

  TEST_CASE("ICP refines a misalignment the principal axes cannot resolve") {
    // Three copies of a random cluster rotated by 120 degrees about z: the x-y covariance is
    // isotropic, so the principal axes in that plane are arbitrary and the 8 flips cannot align
    // a rotated copy; ICP from the best flip can.
    std::mt19937 rng(4);
    std::normal_distribution<double> N(0, 0.3);
    PointMatrix C(60, 3);
    for (int i = 0; i < 60; ++i) C.row(i) << 1 + N(rng), N(rng), 0.5 * N(rng);
    PointMatrix X(180, 3);
    for (int k = 0; k < 3; ++k)
      X.middleRows(60 * k, 60) =
          C *
          Eigen::AngleAxisd(2 * k * std::numbers::pi / 3, Vector3::UnitZ()).toRotationMatrix().transpose();
    const PointMatrix Y = X * Eigen::AngleAxisd(0.3, Vector3::UnitZ()).toRotationMatrix().transpose();
    const double pca = aligned_distance(X, Y).distance;
    AlignmentOptions icp;
    icp.method = AlignmentMethod::principal_axes_icp;
    icp.icp_iterations = 100;
    const AlignedDistance r = aligned_distance(X, Y, icp);
    MESSAGE("principal axes only ", pca, ", with ICP ", r.distance, " after ", r.icp_iterations,
            " iterations");
    CHECK(r.icp_iterations > 1);
    CHECK(r.distance < 1e-6);
    CHECK(r.distance < 0.01 * pca);
  }

  TEST_CASE("aligned surface distance: two samplings of one surface are 0 apart, a moved copy too") {
    EigenMesh m = test::icosphere(3);
    m.V.col(0) *= 3.0;  // distinct principal variances: an ellipsoid 3 x 2 x 1
    m.V.col(1) *= 2.0;
    std::vector<Index> even, odd;
    for (Index v = 0; v < m.V.rows(); ++v) (v % 2 ? odd : even).push_back(v);
    const CanonicalSurface a(m.V, m.F, even), b(m.V, m.F, odd);
    CHECK(aligned_distance(a.sample_points(), b.sample_points()).distance > 0.05);  // the sampling floor
    CHECK(aligned_surface_distance(a, b).distance < 1e-12);
    CHECK(aligned_surface_distance(a, b, {}, ChamferDistance{}).distance < 1e-12);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Vector3(1, 2, 3).normalized()).toRotationMatrix();
    PointMatrix W = (m.V * R.transpose()).rowwise() + Eigen::RowVector3d(5, -3, 2);
    W.col(1) = -W.col(1);  // and a reflection
    const CanonicalSurface c(W, m.F, odd);
    const AlignedDistance ac = aligned_surface_distance(a, c);
    CHECK(ac.distance < 1e-9);
    // R, t map a's coordinates onto c's surface (the ellipsoid's symmetries allow several maps).
    AlignmentOptions none;
    none.method = AlignmentMethod::none;
    const CanonicalSurface mapped((m.V * ac.R).rowwise() + ac.t.transpose(), m.F, even);
    CHECK(aligned_surface_distance(mapped, c, none).distance < 1e-9);
    AlignmentOptions icp;
    icp.method = AlignmentMethod::principal_axes_icp;
    CHECK(aligned_surface_distance(a, c, icp).distance < 1e-9);
    // Another shape (a sphere of radius 2) is clearly apart; samples are the same set as points.
    const EigenMesh s = test::icosphere(3, 2.0);
    const CanonicalSurface d(s.V, s.F, even);
    CHECK(aligned_surface_distance(a, d).distance > 0.5);
    CHECK(aligned_surface_distance(a, a, none).distance == 0.0);
    CHECK_THROWS_AS(aligned_surface_distance(a, CanonicalSurface{}), InvalidArgument);
    CHECK_THROWS_AS(CanonicalSurface(m.V, m.F, {static_cast<Index>(m.V.rows())}), InvalidArgument);
  }

  TEST_CASE("aligned surface distance: giving up on hopeless candidates changes no bit") {
    // The policy without `bounded` measures every candidate in full: the reference.
    struct FullHausdorff {
      static constexpr const char* name() { return "hausdorff"; }
      double operator()(const PointMatrix& X, const TriangleBvh& sy, const PointMatrix& Y,
                        const TriangleBvh& sx) const {
        return HausdorffDistance{}(X, sy, Y, sx);
      }
    };
    struct FullChamfer {
      static constexpr const char* name() { return "chamfer"; }
      double operator()(const PointMatrix& X, const TriangleBvh& sy, const PointMatrix& Y,
                        const TriangleBvh& sx) const {
        return ChamferDistance{}(X, sy, Y, sx);
      }
    };
    std::mt19937 rng(21);
    std::normal_distribution<double> N(0, 1);
    auto surface = [&](Vector3 scale, double noise) {
      EigenMesh m = test::icosphere(3);
      for (Index v = 0; v < m.V.rows(); ++v)
        for (int k = 0; k < 3; ++k) m.V(v, k) = scale[k] * m.V(v, k) * (1 + noise * N(rng));
      const Eigen::Matrix3d R =
          Eigen::AngleAxisd(N(rng), Vector3(N(rng), N(rng), 1).normalized()).toRotationMatrix();
      m.V = (m.V * R).eval();
      std::vector<Index> s;
      for (Index v = 0; v < m.V.rows(); v += 1 + v % 3) s.push_back(v);
      return CanonicalSurface(m.V, m.F, s);
    };
    AlignmentOptions icp;
    icp.method = AlignmentMethod::principal_axes_icp;
#if defined(__SANITIZE_ADDRESS__)
    const int pairs = 3;  // ICP's full searches take minutes under the sanitizers; 3 cover each branch
#else
    const int pairs = 12;
#endif
    for (int k = 0; k < pairs; ++k) {
      CAPTURE(k);
      // k % 3 == 2: two nearly equal variances, so the coarse rotation search runs too.
      const Vector3 sa = k % 3 == 2 ? Vector3(2, 2.05, 1) : Vector3(3, 2, 1);
      const CanonicalSurface a = surface(sa, 0.05), b = surface(Vector3(3, 2.1, 0.9), 0.1 * (k % 4));
      for (const AlignmentOptions& o : {AlignmentOptions{}, icp}) {
        const AlignedDistance fast = aligned_surface_distance(a, b, o),
                              full = aligned_surface_distance(a, b, o, FullHausdorff{});
        CHECK(fast.distance == full.distance);
        CHECK(fast.flip == full.flip);
        CHECK(fast.R == full.R);
        CHECK(fast.t == full.t);
        CHECK(fast.icp_iterations == full.icp_iterations);
      }
      const AlignedDistance cf = aligned_surface_distance(a, b, {}, ChamferDistance{}),
                            cr = aligned_surface_distance(a, b, {}, FullChamfer{});
      CHECK(cf.distance == cr.distance);
      CHECK(cf.flip == cr.flip);
      CHECK(cf.R == cr.R);
    }
    const CanonicalSurface a = surface(Vector3(3, 2, 1), 0.0);
    CHECK(a.frame().variances == principal_frame(a.vertices()).variances);
    CHECK(aligned_surface_distance(a, a).distance ==
          aligned_surface_distance(a, a, {}, FullHausdorff{}).distance);
  }
}
