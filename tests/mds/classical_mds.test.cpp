// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/distance_matrix.hpp>
#include <descry/mds/classical_mds.hpp>
#include <descry/mds/farthest_point_sampling.hpp>
#include <descry/mds/landmark_mds.hpp>

#include "support/meshes.hpp"

using namespace descry;

namespace {

DistanceMatrix euclidean(const PointMatrix& P) {
  DistanceMatrix D(P.rows(), P.rows());
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index j = 0; j < P.rows(); ++j) D(i, j) = (P.row(i) - P.row(j)).norm();
  return D;
}

PointMatrix random_points_mds(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  PointMatrix P(n, 3);
  for (int i = 0; i < n; ++i) P.row(i) << 3 * N(rng), 2 * N(rng), N(rng);
  return P;
}

// Euclidean distances between fixed points, as a GeodesicBackend: landmark MDS must then be exact.
struct EuclideanBackend {
  struct Options {};
  PointMatrix P;
  Index num_vertices() const { return static_cast<Index>(P.rows()); }
  VertexField distance(std::span<const Index> s) const { return distance(s, infinity); }
  VertexField distance(std::span<const Index> s, double r) const {
    check_sources(s, num_vertices(), "EuclideanBackend");
    VertexField d = VertexField::Constant(P.rows(), infinity);
    for (Index src : s)
      for (Eigen::Index v = 0; v < P.rows(); ++v) d[v] = std::min(d[v], (P.row(v) - P.row(src)).norm());
    for (Eigen::Index v = 0; v < P.rows(); ++v)
      if (d[v] > r) d[v] = infinity;
    return d;
  }
};
static_assert(GeodesicBackend<EuclideanBackend>);

}  // namespace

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

  TEST_CASE("farthest-point sampling: order, coverage, bounded queries, disconnected meshes") {
    const auto m = test::grid(10, 10);
    const DijkstraGeodesics dj(m);
    const FarthestPointResult r = farthest_point_sampling(dj, 12);
    REQUIRE(r.samples.size() == 12);
    CHECK(r.samples[0] == 0);
    CHECK(r.samples[1] == 120);  // the opposite corner: 10 sqrt2 cells along the diagonals, the others 10
    for (std::size_t k = 1; k < r.covering_radius.size(); ++k) CHECK(r.covering_radius[k] <= r.covering_radius[k - 1]);
    CHECK(r.distance.maxCoeff() == doctest::Approx(r.covering_radius.back()));
    // every vertex is within the covering radius of a sample, exactly as brute force says
    VertexField mn = VertexField::Constant(dj.num_vertices(), infinity);
    for (Index s : r.samples) mn = mn.cwiseMin(dj.distance(std::array<Index, 1>{s}));
    CHECK(mn == r.distance);
    FarthestPointOptions unb;
    unb.bounded_queries = false;
    CHECK(farthest_point_sampling(dj, 12, unb).samples == r.samples);
    std::vector<Index> sorted = r.samples;
    std::sort(sorted.begin(), sorted.end());
    CHECK(std::adjacent_find(sorted.begin(), sorted.end()) == sorted.end());
    CHECK(farthest_point_sampling(dj, 121).samples.size() == 121);  // every vertex once
    CHECK_THROWS_AS(farthest_point_sampling(dj, 0), InvalidArgument);
    CHECK_THROWS_AS(farthest_point_sampling(dj, 122), InvalidArgument);
    FarthestPointOptions bad;
    bad.seed = 500;
    CHECK_THROWS_AS(farthest_point_sampling(dj, 3, bad), InvalidArgument);

    EigenMesh two = test::tetrahedron();
    two.V.conservativeResize(8, 3);
    two.V.bottomRows(4) = test::tetrahedron().V.rowwise() + Eigen::RowVector3d(9, 0, 0);
    two.F.conservativeResize(8, 3);
    two.F.bottomRows(4) = test::tetrahedron().F.array() + 4;
    const FarthestPointResult t = farthest_point_sampling(DijkstraGeodesics(two), 2);
    CHECK(t.samples[1] >= 4);  // the other component comes first
    CHECK(std::isinf(t.covering_radius[0]));
    CHECK(std::isfinite(t.covering_radius[1]));
  }

  TEST_CASE("landmark MDS is exact for Euclidean distances and places landmarks as classical MDS") {
    EuclideanBackend b{random_points_mds(400, 5)};
    const FarthestPointResult fps = farthest_point_sampling(b, 20);
    for (std::size_t cache : {std::size_t{256} << 20, std::size_t{0}}) {
      CAPTURE(cache);
      LandmarkMdsOptions o;
      o.row_cache_bytes = cache;
      o.threads = 2;
      const MdsResult r = landmark_mds(b, fps.samples, o);
      REQUIRE(r.points.rows() == 400);
      CHECK((euclidean(r.points) - euclidean(b.P)).cwiseAbs().maxCoeff() < 1e-8);
      DistanceMatrix L(20, 20);
      for (int i = 0; i < 20; ++i)
        for (int j = 0; j < 20; ++j) L(i, j) = (b.P.row(fps.samples[i]) - b.P.row(fps.samples[j])).norm();
      const MdsResult c = classical_mds(L);
      for (int i = 0; i < 20; ++i) CHECK((r.points.row(fps.samples[i]) - c.points.row(i)).norm() < 1e-12);
      CHECK((r.eigenvalues - c.eigenvalues).norm() < 1e-9 * c.eigenvalues[0]);
    }
    CHECK_THROWS_AS(landmark_mds(b, std::vector<Index>{0, 1, 2}), InvalidArgument);
    CHECK_THROWS_AS(landmark_mds(b, std::vector<Index>{0, 1, 2, 400}), InvalidArgument);
  }

  TEST_CASE("landmark MDS on a disconnected mesh is a clear InvalidMeshError") {
    EigenMesh two = test::icosphere(1);
    const Index n = static_cast<Index>(two.V.rows());
    const EigenMesh one = two;
    two.V.conservativeResize(2 * n, 3);
    two.V.bottomRows(n) = one.V.rowwise() + Eigen::RowVector3d(5, 0, 0);
    two.F.conservativeResize(2 * one.F.rows(), 3);
    two.F.bottomRows(one.F.rows()) = one.F.array() + n;
    const DijkstraGeodesics dj(two);
    for (std::size_t cache : {std::size_t{256} << 20, std::size_t{0}}) {
      LandmarkMdsOptions o;
      o.row_cache_bytes = cache;
      CHECK_THROWS_AS(landmark_mds(dj, std::vector<Index>{0, 1, 2, 3, 4}, o), InvalidMeshError);
    }
  }
}
