// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/fast_marching.hpp>
#include <descry/mds/farthest_point_sampling.hpp>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>

#include "support/mds.hpp"
#include "support/meshes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("mds") {
  TEST_CASE("farthest-point sampling: order, coverage, bounded queries, disconnected meshes") {
    const auto m = test::grid(10, 10);
    const DijkstraGeodesics dj(m);
    const FarthestPointResult r = farthest_point_sampling(dj, 12);
    REQUIRE(r.samples.size() == 12);
    CHECK(r.samples[0] == 0);
    CHECK(r.samples[1] == 120);  // the opposite corner: 10 sqrt2 cells along the diagonals, the others 10
    for (std::size_t k = 1; k < r.covering_radius.size(); ++k)
      CHECK(r.covering_radius[k] <= r.covering_radius[k - 1]);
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

    const EigenMesh two = test::disjoint_union(test::tetrahedron(), test::tetrahedron(), {9, 0, 0});
    const FarthestPointResult t = farthest_point_sampling(DijkstraGeodesics(two), 2);
    CHECK(t.samples[1] >= 4);  // the other component comes first
    CHECK(std::isinf(t.covering_radius[0]));
    CHECK(std::isfinite(t.covering_radius[1]));
  }

  TEST_CASE("farthest-point sampling keeps the first samples' whole fields and takes a known seed field") {
    const auto ico = test::icosphere(3);
    const FastMarchingGeodesics fm(ico);
    const FarthestPointResult plain = farthest_point_sampling(fm, 60);
    CHECK(plain.fields.rows() == 0);
    FarthestPointOptions o;
    o.keep_fields = 25;
    o.seed_distance = fm.distance(std::array<Index, 1>{0});
    const FarthestPointResult r = farthest_point_sampling(fm, 60, o);
    // Same samples, same distances, bit for bit; each kept row is the sample's unbounded field.
    CHECK(r.samples == plain.samples);
    CHECK(r.distance == plain.distance);
    CHECK(r.covering_radius == plain.covering_radius);
    REQUIRE(r.fields.rows() == 25);
    REQUIRE(r.fields.cols() == fm.num_vertices());
    for (Index k = 0; k < 25; ++k) {
      CAPTURE(k);
      const VertexField d = fm.distance(std::array<Index, 1>{r.samples[k]});
      CHECK(r.fields.row(k).transpose() == d);
    }
    o.keep_fields = 60;  // all of them
    CHECK(farthest_point_sampling(fm, 60, o).samples == plain.samples);
    o.keep_fields = 61;
    CHECK_THROWS_AS(farthest_point_sampling(fm, 60, o), InvalidArgument);
    o.keep_fields = -1;
    CHECK_THROWS_AS(farthest_point_sampling(fm, 60, o), InvalidArgument);
    o.keep_fields = 0;
    o.seed_distance = VertexField::Zero(5);
    try {
      farthest_point_sampling(fm, 60, o);
      FAIL("a seed field of the wrong length was accepted");
    } catch (const InvalidArgument& e) {
      CHECK(std::string(e.what()).find("5 entries") != std::string::npos);
    }
  }

  TEST_CASE(
      "farthest-point sampling: ties go to the smaller index, so a rigidly moved copy is sampled alike") {
    const auto g = test::grid(10, 10);
    const DijkstraGeodesics dj(g);
    // From corner 0, then 120: corners 10 and 110 are both 10 cells from each, a tie.
    CHECK(farthest_point_sampling(dj, 3).samples == std::vector<Index>{0, 120, 10});
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
    // A grid has exact ties, which the motion turns into rounding-level differences (Dijkstra:
    // fast marching's distances on a rotated grid of right triangles differ by more than rounding,
    // its acute-corner test being itself a tie there); an icosphere by fast marching.
    const auto gm = test::grid(12, 9, 1.2, 0.9);
    const DijkstraGeodesics ga(gm), gb(test::rigidly_moved(gm, 1.0, R, Vector3(0.37, -1.21, 2.53)));
    CHECK(farthest_point_sampling(ga, 80).samples == farthest_point_sampling(gb, 80).samples);
    const auto ico = test::icosphere(3);
    const FastMarchingGeodesics fa(ico), fb(test::rigidly_moved(ico, 1.0, R, Vector3(0.37, -1.21, 2.53)));
    CHECK(farthest_point_sampling(fa, 80).samples == farthest_point_sampling(fb, 80).samples);
    CHECK(kFarthestPointTieTolerance > 0);
    CHECK(kFarthestPointTieTolerance < 1e-6);
  }
}
