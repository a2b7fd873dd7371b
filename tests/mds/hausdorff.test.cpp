// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

#include <descry/mds/alignment.hpp>
#include <descry/mds/hausdorff.hpp>
#include <descry/mds/kd_tree.hpp>

using namespace descry;

namespace {

PointMatrix random_points(int n, std::mt19937& rng, double scale = 1.0) {
  std::normal_distribution<double> N(0, scale);
  PointMatrix P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << N(rng), 0.5 * N(rng), 0.25 * N(rng);
  return P;
}

double brute_directed(const PointMatrix& X, const PointMatrix& Y, bool mean) {
  double acc = 0;
  for (Eigen::Index i = 0; i < X.rows(); ++i) {
    double m = INFINITY;
    for (Eigen::Index j = 0; j < Y.rows(); ++j) m = std::min(m, (X.row(i) - Y.row(j)).norm());
    acc = mean ? acc + m : std::max(acc, m);
  }
  return mean ? acc / X.rows() : acc;
}

}  // namespace

TEST_SUITE("mds") {
  TEST_CASE("k-d tree nearest neighbour is exact") {
    std::mt19937 rng(1);
    for (int n : {1, 2, 9, 100, 1000}) {
      const PointMatrix P = random_points(n, rng);
      const KdTree3 t(P);
      for (int q = 0; q < 50; ++q) {
        const Vector3 x = random_points(1, rng, 2.0).row(0).transpose();
        double best = INFINITY;
        for (int i = 0; i < n; ++i) best = std::min(best, (P.row(i).transpose() - x).squaredNorm());
        const auto h = t.nearest(x);
        CHECK(h.dist2 == best);
        CHECK((P.row(h.index).transpose() - x).squaredNorm() == best);
      }
    }
    // duplicates and collinear points
    PointMatrix D = PointMatrix::Zero(40, 3);
    for (int i = 0; i < 40; ++i) D(i, 0) = i / 4;
    const KdTree3 td(D);
    CHECK(td.nearest(Vector3(3.2, 0, 0)).dist2 == doctest::Approx(0.04));
    CHECK_THROWS_AS(KdTree3(PointMatrix::Constant(2, 3, NAN)), InvalidArgument);
  }

  TEST_CASE("Hausdorff and Chamfer distances equal brute force on random sets") {
    std::mt19937 rng(2);
    for (auto [n, m] : {std::pair{1, 1}, {1, 50}, {37, 5}, {300, 400}}) {
      CAPTURE(n);
      CAPTURE(m);
      const PointMatrix X = random_points(n, rng), Y = random_points(m, rng, 1.3);
      const double h = std::max(brute_directed(X, Y, false), brute_directed(Y, X, false));
      const double c = 0.5 * (brute_directed(X, Y, true) + brute_directed(Y, X, true));
      CHECK(hausdorff_distance(X, Y) == doctest::Approx(h).epsilon(1e-14));
      CHECK(hausdorff_distance(Y, X) == doctest::Approx(h).epsilon(1e-14));
      CHECK(chamfer_distance(X, Y) == doctest::Approx(c).epsilon(1e-12));
      CHECK(directed_hausdorff(X, KdTree3(Y)) == doctest::Approx(brute_directed(X, Y, false)).epsilon(1e-14));
    }
    const PointMatrix X = random_points(20, rng);
    CHECK(hausdorff_distance(X, X) == 0.0);
    CHECK(chamfer_distance(X, X) == 0.0);
    // one far outlier: Hausdorff sees it fully, Chamfer only by 1/n
    PointMatrix Y = X;
    Y(7, 0) += 100;
    CHECK(hausdorff_distance(X, Y) > 90);
    CHECK(chamfer_distance(X, Y) < 100.0 / 20);
    CHECK_THROWS_AS(hausdorff_distance(PointMatrix(0, 3), X), InvalidArgument);
    CHECK_THROWS_AS(chamfer_distance(X, PointMatrix::Constant(3, 3, INFINITY)), InvalidArgument);
  }

  TEST_CASE("alignment: rigid motion, reflection and re-ordering are removed") {
    std::mt19937 rng(3);
    const PointMatrix X = random_points(300, rng);
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(0.9, Vector3(1, 2, 3).normalized()) * Eigen::AngleAxisd(2.0, Vector3::UnitZ())).toRotationMatrix();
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
      X.middleRows(60 * k, 60) = C * Eigen::AngleAxisd(2 * k * std::numbers::pi / 3, Vector3::UnitZ()).toRotationMatrix().transpose();
    const PointMatrix Y = X * Eigen::AngleAxisd(0.3, Vector3::UnitZ()).toRotationMatrix().transpose();
    const double pca = aligned_distance(X, Y).distance;
    AlignmentOptions icp;
    icp.method = AlignmentMethod::principal_axes_icp;
    icp.icp_iterations = 100;
    const AlignedDistance r = aligned_distance(X, Y, icp);
    MESSAGE("principal axes only ", pca, ", with ICP ", r.distance, " after ", r.icp_iterations, " iterations");
    CHECK(r.icp_iterations > 1);
    CHECK(r.distance < 1e-6);
    CHECK(r.distance < 0.01 * pca);
  }
}
