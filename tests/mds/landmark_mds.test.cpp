// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/distance_matrix.hpp>
#include <descry/mds/canonical_form.hpp>
#include <descry/mds/classical_mds.hpp>
#include <descry/mds/farthest_point_sampling.hpp>
#include <descry/mds/landmark_mds.hpp>
#include <descry/mds/mds_descriptor.hpp>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "support/mds.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("mds") {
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

  TEST_CASE("landmark MDS from rows computed already is the backend overload's result, bit for bit") {
    const EigenMesh tube = bent(test::cylinder(8, 20, 0.2, 2.0), 1.5);
    const DijkstraGeodesics dj(tube);
    FarthestPointOptions fo;
    fo.keep_fields = 30;
    const FarthestPointResult fps = farthest_point_sampling(dj, 30, fo);
    LandmarkMdsOptions o;
    o.threads = 1;
    const MdsResult a = landmark_mds(dj, fps.samples, o),
                    b = landmark_mds_from_rows(fps.fields, fps.samples, o);
    CHECK(a.points == b.points);
    CHECK(a.eigenvalues == b.eigenvalues);
    CHECK(a.stress == b.stress);
    o.row_cache_bytes = 0;  // the streamed path places the vertices alike
    CHECK((landmark_mds(dj, fps.samples, o).points - b.points).cwiseAbs().maxCoeff() < 1e-12);
    const std::span<const Index> first(fps.samples.data(), 29);
    CHECK_THROWS_AS(landmark_mds_from_rows(fps.fields, first), InvalidArgument);  // 30 rows, 29 landmarks
    CHECK_THROWS_AS(
        landmark_mds_from_rows(fps.fields.topRows(3), std::span<const Index>(fps.samples.data(), 3)),
        InvalidArgument);
    DistanceMatrix cut = fps.fields;
    cut(4, 7) = infinity;
    try {
      landmark_mds_from_rows(cut, fps.samples);
      FAIL("an infinite distance was accepted");
    } catch (const InvalidMeshError& e) {
      CHECK(std::string(e.what()).find("vertex 7") != std::string::npos);
    }
  }

  TEST_CASE("landmark MDS on a disconnected mesh is a clear InvalidMeshError") {
    const EigenMesh two = test::disjoint_union(test::icosphere(1), test::icosphere(1), {5, 0, 0});
    const DijkstraGeodesics dj(two);
    for (std::size_t cache : {std::size_t{256} << 20, std::size_t{0}}) {
      LandmarkMdsOptions o;
      o.row_cache_bytes = cache;
      CHECK_THROWS_AS(landmark_mds(dj, std::vector<Index>{0, 1, 2, 3, 4}, o), InvalidMeshError);
    }
  }

  TEST_CASE("landmark MDS is close to full MDS") {
    const EigenMesh tube = bent(test::cylinder(10, 24, 0.2, 3.0), 2.0);
    CanonicalFormOptions full;
    full.method = MdsMethod::full;
    CanonicalFormOptions land;
    land.method = MdsMethod::landmark;
    land.landmarks = 40;
    const CanonicalForm a = canonical_form(tube, full), b = canonical_form(tube, land);
    REQUIRE(a.points.rows() == b.points.rows());
    CHECK(b.landmarks.size() == 40);
    CHECK(b.method_used == MdsMethod::landmark);
    const double extent = (a.points.colwise().maxCoeff() - a.points.colwise().minCoeff()).norm();
    const double h = aligned_distance(a.points, b.points).distance;
    MESSAGE("landmark vs full: aligned Hausdorff ", h, ", extent ", extent);
    CHECK(h < 0.05 * extent);
    CHECK(a.mds.eigenvalues[0] ==
          doctest::Approx(b.mds.eigenvalues[0] * a.points.rows() / 40.0).epsilon(0.15));
  }
}
