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
}
