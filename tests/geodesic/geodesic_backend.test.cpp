// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/distance_matrix.hpp>
#include <descry/geodesic/geodesic_backend.hpp>
#include <span>
#include <vector>

#include "support/meshes.hpp"

using namespace descry;

namespace {
// A user's backend names #V vertex_count(), as the header recommends.
struct Counted {
  struct Options {};
  Index n = 5;
  Index vertex_count() const { return n; }
  VertexField distance(std::span<const Index> s, double = infinity) const {
    check_sources(s, n, "Counted");
    return VertexField::Zero(n);
  }
};
// The built-in spelling: a member num_vertices().
struct Numbered {
  struct Options {};
  Index num_vertices() const { return 7; }
  VertexField distance(std::span<const Index>, double = infinity) const { return VertexField::Zero(7); }
};
// Both members: vertex_count() wins.
struct Both : Numbered {
  Index vertex_count() const { return 3; }
};
struct NoOptions {
  Index vertex_count() const { return 1; }
  VertexField distance(std::span<const Index>, double = infinity) const { return VertexField::Zero(1); }
};
struct FloatDistances {
  struct Options {};
  Index vertex_count() const { return 1; }
  Eigen::VectorXf distance(std::span<const Index>, double = infinity) const {
    return Eigen::VectorXf::Zero(1);
  }
};
}  // namespace

TEST_SUITE("geodesic") {
  TEST_CASE("GeodesicBackend: Options, #V by either member, distance with and without a radius") {
    static_assert(GeodesicBackend<Counted>);
    static_assert(GeodesicBackend<Numbered>);
    static_assert(GeodesicBackend<DijkstraGeodesics>);
    static_assert(!GeodesicBackend<NoOptions>);
    static_assert(!GeodesicBackend<FloatDistances>);
    CHECK(backend_num_vertices(Counted{}) == 5);
    CHECK(backend_num_vertices(Numbered{}) == 7);
    CHECK(backend_num_vertices(Both{}) == 3);
    CHECK(backend_num_vertices(DijkstraGeodesics(test::icosphere(1))) == 42);
  }

  TEST_CASE("check_sources: empty lists and indices outside [0, #V) are InvalidArgument") {
    const std::vector<Index> ok{0, 4}, none, low{-1}, high{1, 5};
    CHECK_NOTHROW(check_sources(ok, 5, "t"));
    CHECK_THROWS_WITH_AS(check_sources(none, 5, "t"), "t: no source vertex given", InvalidArgument);
    CHECK_THROWS_WITH_AS(check_sources(low, 5, "t"), "t: source vertex -1 outside [0, 5)", InvalidArgument);
    CHECK_THROWS_WITH_AS(check_sources(high, 5, "t"), "t: source vertex 5 outside [0, 5)", InvalidArgument);
    CHECK_THROWS_AS(Counted{}.distance(high), InvalidArgument);
  }
}

namespace {
// Archetype: the minimal model (Options, a vertex count, the two distance queries), used
// through the generic algorithms below.
struct ArchetypeBackend {
  struct Options {};
  Index vertex_count() const { return 3; }
  VertexField distance(std::span<const Index> src) const { return distance(src, infinity); }
  VertexField distance(std::span<const Index> src, double) const {
    check_sources(src, vertex_count(), "archetype");
    VertexField d = VertexField::Ones(3);
    for (Index s : src) d[s] = 0;
    return d;
  }
};

// A user's backend: straight-line distances. Its constructor (a member function) calls the
// mesh's free num_vertices(mesh) unqualified; that compiles because its own count is the member
// vertex_count(): a member num_vertices() would hide the free function here.
class EuclideanBackend {
 public:
  struct Options {
    double scale = 1.0;
  };
  template <TriangleMesh M>
  explicit EuclideanBackend(const M& mesh, Options o = {}) : scale_(o.scale) {
    P_.resize(num_vertices(mesh), 3);
    for (Index v = 0; v < num_vertices(mesh); ++v) P_.row(v) = Vector3(position(mesh, v)).transpose();
  }
  Index vertex_count() const { return static_cast<Index>(P_.rows()); }
  VertexField distance(std::span<const Index> src) const { return distance(src, infinity); }
  VertexField distance(std::span<const Index> src, double radius) const {
    check_sources(src, vertex_count(), "EuclideanBackend");
    VertexField d = VertexField::Constant(vertex_count(), infinity);
    for (Index v = 0; v < vertex_count(); ++v) {
      for (Index s : src) d[v] = std::min(d[v], scale_ * (P_.row(v) - P_.row(s)).norm());
      if (d[v] > radius) d[v] = infinity;
    }
    return d;
  }

 private:
  double scale_;
  Eigen::MatrixX3d P_;
};
}  // namespace

TEST_SUITE("geodesic") {
  TEST_CASE("GeodesicBackend: the archetype through distance_matrix") {
    static_assert(GeodesicBackend<ArchetypeBackend>);
    const DistanceMatrix D = distance_matrix(ArchetypeBackend{});
    CHECK(D.rows() == 3);
    CHECK(D(0, 0) == 0.0);
    CHECK(D(0, 1) == 1.0);
  }

  TEST_CASE("GeodesicBackend: a user backend whose members call the free num_vertices(mesh)") {
    static_assert(GeodesicBackend<EuclideanBackend>);
    const EigenMesh m = test::icosphere(1);
    const EuclideanBackend b(m, {.scale = 2.0});
    CHECK(backend_num_vertices(b) == num_vertices(m));
    const std::array<Index, 1> s{0};
    const VertexField d = b.distance(s);
    CHECK(d[0] == 0.0);
    CHECK(d.maxCoeff() == doctest::Approx(4.0));  // the antipode on the unit sphere, scaled by 2
    const DistanceMatrix D = distance_matrix(b);
    CHECK(D(3, 7) == b.distance(std::array<Index, 1>{3})[7]);
    CHECK_THROWS_AS(b.distance(std::array<Index, 1>{num_vertices(m)}), InvalidArgument);
  }
}
