// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/distance_matrix.hpp>
#include <descry/mds/classical_mds.hpp>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "support/mds.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("mds") {
  TEST_CASE("classical MDS recovers a Euclidean configuration (dense and Lanczos paths agree)") {
    const PointMatrix P = random_points_mds(150, 1);
    const DistanceMatrix D = euclidean(P);
    ClassicalMdsOptions lanczos;
    lanczos.dense_limit = 20;
    for (const ClassicalMdsOptions& o : {ClassicalMdsOptions{}, lanczos}) {
      const MdsResult r = classical_mds(D, o);
      REQUIRE(r.points.rows() == 150);
      CHECK((euclidean(r.points) - D).cwiseAbs().maxCoeff() < 1e-9);
      CHECK(r.stress < 1e-10);
      CHECK(r.strain < 1e-7);
      CHECK(r.non_euclidean < 1e-10);
      CHECK(r.eigenvalues[0] >= r.eigenvalues[1]);
      CHECK(r.eigenvalues[1] >= r.eigenvalues[2]);
      // eigenvalues of B = n x variances along the principal axes of the centred points
      const PointMatrix C = P.rowwise() - P.colwise().mean();
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C.transpose() * C);
      CHECK(r.eigenvalues[0] == doctest::Approx(es.eigenvalues()[2]).epsilon(1e-9));
      CHECK(r.eigenvalues[2] == doctest::Approx(es.eigenvalues()[0]).epsilon(1e-9));
      CHECK(r.trace == doctest::Approx(es.eigenvalues().sum()).epsilon(1e-9));
    }
    CHECK(classical_mds(D).all_eigenvalues.size() == 150);
    CHECK(classical_mds(D).negative_mass < 1e-10);
    CHECK(classical_mds(D, lanczos).negative_mass == -1.0);
  }

  TEST_CASE("geodesic distances on a sphere are not Euclidean: negative eigenvalues are reported") {
    const auto m = test::icosphere(2);
    const DistanceMatrix D = distance_matrix(DijkstraGeodesics(m));
    for (Index dense_limit : {600, 50}) {
      ClassicalMdsOptions o;
      o.dense_limit = dense_limit;
      const MdsResult r = classical_mds(D, o);
      REQUIRE(r.negative_eigenvalues.size() > 0);
      CHECK(r.negative_eigenvalues[0] < 0);
      CHECK(r.non_euclidean > 0.01);
      CHECK(r.stress > 0.01);
      CHECK(r.strain > 0.01);
      CHECK(r.strain < 1.0);
      // the two solvers agree on what both compute
      const MdsResult ref = classical_mds(D);
      CHECK((r.eigenvalues - ref.eigenvalues).cwiseAbs().maxCoeff() < 1e-6 * ref.eigenvalues[0]);
      CHECK(r.negative_eigenvalues[0] == doctest::Approx(ref.negative_eigenvalues[0]).epsilon(1e-6));
    }
  }

  TEST_CASE("classical MDS rejects bad matrices and too large requests") {
    DistanceMatrix D = euclidean(random_points_mds(10, 2));
    ClassicalMdsOptions small;
    small.max_bytes = 100;
    CHECK_THROWS_AS(classical_mds(D, small), ResourceError);
    D(3, 4) = infinity;
    CHECK_THROWS_AS(classical_mds(D), InvalidArgument);
    D(3, 4) = -1;
    CHECK_THROWS_AS(classical_mds(D), InvalidArgument);
    CHECK_THROWS_AS(classical_mds(DistanceMatrix(3, 4)), InvalidArgument);
    CHECK_THROWS_AS(classical_mds(DistanceMatrix(0, 0)), InvalidArgument);
  }
}
