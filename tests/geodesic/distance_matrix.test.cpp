// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/distance_matrix.hpp>
#include <descry/geodesic/fast_marching.hpp>
#include <vector>

#include "support/meshes.hpp"

using namespace descry;

namespace {

// A backend with only what the concept requires (no workspace), to test the generic path.
struct MinimalBackend {
  struct Options {};
  explicit MinimalBackend(const EigenMesh& m) : dj(m) {}
  Index num_vertices() const { return dj.num_vertices(); }
  VertexField distance(std::span<const Index> s) const { return dj.distance(s); }
  VertexField distance(std::span<const Index> s, double r) const { return dj.distance(s, r); }
  DijkstraGeodesics dj;
};
static_assert(GeodesicBackend<MinimalBackend>);
static_assert(!GeodesicBackendWithWorkspace<MinimalBackend>);
static_assert(GeodesicBackendWithWorkspace<DijkstraGeodesics>);
static_assert(GeodesicBackendWithWorkspace<FastMarchingGeodesics>);

}  // namespace

TEST_SUITE("geodesic") {
  TEST_CASE("all-pairs matrix equals per-source runs, is symmetric, and is thread-count independent") {
    const auto m = test::icosphere(2);
    const DijkstraGeodesics dj(m);
    const Index nv = dj.num_vertices();
    DistanceMatrixOptions one;
    one.threads = 1;
    DistanceMatrixOptions two;
    two.threads = 2;
    const DistanceMatrix D1 = distance_matrix(dj, one);
    const DistanceMatrix D2 = distance_matrix(dj, two);
    REQUIRE(D1.rows() == nv);
    REQUIRE(D1.cols() == nv);
    CHECK(D1 == D2);
    for (Index s : {0, 50, 161}) CHECK(D1.row(s).transpose() == dj.distance(std::array<Index, 1>{s}));
    CHECK((D1 - D1.transpose()).cwiseAbs().maxCoeff() < 1e-14);
    CHECK(D1.diagonal().cwiseAbs().maxCoeff() == 0.0);

    DistanceMatrixOptions sym;
    sym.symmetrize = true;
    const DistanceMatrix S = distance_matrix(dj, sym);
    CHECK(S == S.transpose());
    CHECK((S - D1).cwiseAbs().maxCoeff() < 1e-14);

    // generic path (no workspace) gives the same numbers
    const MinimalBackend mb(m);
    CHECK(distance_matrix(mb, two) == D1);
  }

  TEST_CASE("rows from sources and subset pairs") {
    const auto m = test::torus(16, 8);
    const FastMarchingGeodesics fm(m);
    const std::vector<Index> src{3, 40, 99, 100};
    const DistanceMatrix R = distance_rows(fm, src);
    REQUIRE(R.rows() == 4);
    REQUIRE(R.cols() == fm.num_vertices());
    for (std::size_t i = 0; i < src.size(); ++i)
      CHECK(R.row(static_cast<Eigen::Index>(i)).transpose() == fm.distance(std::array<Index, 1>{src[i]}));
    const DistanceMatrix P = distance_matrix(fm, src);
    REQUIRE(P.rows() == 4);
    for (Eigen::Index i = 0; i < 4; ++i)
      for (Eigen::Index j = 0; j < 4; ++j) CHECK(P(i, j) == R(i, src[j]));
    DistanceMatrixOptions sym;
    sym.symmetrize = true;
    const DistanceMatrix Ps = distance_matrix(fm, src, sym);
    CHECK(Ps == Ps.transpose());
    CHECK(Ps(0, 1) == doctest::Approx(0.5 * (P(0, 1) + P(1, 0))));
    // radius applies to every row
    DistanceMatrixOptions near;
    near.radius = 0.5;
    const DistanceMatrix N = distance_rows(fm, src, near);
    for (Eigen::Index j = 0; j < N.cols(); ++j)
      CHECK((std::isinf(N(0, j)) ? R(0, j) > 0.5 : N(0, j) == R(0, j)));
  }

  TEST_CASE("memory is stated and a too large request is refused before allocating") {
    CHECK(distance_matrix_bytes(0, 10) == 0);
    CHECK(distance_matrix_bytes(1000, 1000) == 8'000'000);
    CHECK(distance_matrix_bytes(std::size_t{1} << 40, std::size_t{1} << 40) ==
          std::numeric_limits<std::size_t>::max());
    const auto m = test::icosphere(2);
    const DijkstraGeodesics dj(m);
    DistanceMatrixOptions tiny;
    tiny.max_bytes = 1000;
    CHECK_THROWS_AS(distance_matrix(dj, tiny), ResourceError);
    const std::vector<Index> src{0, 1};
    CHECK_THROWS_AS(distance_rows(dj, src, tiny), ResourceError);
    CHECK_NOTHROW(distance_matrix(dj, src, tiny));  // 2 x 2 fits
    try {
      distance_matrix(dj, tiny);
    } catch (const ResourceError& e) {
      CHECK(std::string(e.what()).find("162 x 162") != std::string::npos);
    }
  }

  TEST_CASE("bad sources throw, also from worker threads") {
    const auto m = test::icosphere(1);
    const DijkstraGeodesics dj(m);
    CHECK_THROWS_AS(distance_rows(dj, std::vector<Index>{}), InvalidArgument);
    CHECK_THROWS_AS(distance_rows(dj, std::vector<Index>{0, 42}), InvalidArgument);
    CHECK_THROWS_AS(distance_matrix(dj, std::vector<Index>{-1}), InvalidArgument);
    DistanceMatrixOptions bad;
    bad.radius = -1;
    CHECK_THROWS_AS(distance_rows(dj, std::vector<Index>{0}, bad), InvalidArgument);
    // An exception inside a worker reaches the caller.
    struct Throwing {
      struct Options {};
      Index num_vertices() const { return 3; }
      VertexField distance(std::span<const Index>) const { throw NumericalError("boom"); }
      VertexField distance(std::span<const Index>, double) const { throw NumericalError("boom"); }
    };
    DistanceMatrixOptions two;
    two.threads = 2;
    CHECK_THROWS_AS(distance_rows(Throwing{}, std::vector<Index>{0, 1, 2}, two), NumericalError);
  }
}
