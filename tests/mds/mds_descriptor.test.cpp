// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/descriptor/descriptor.hpp>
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
  TEST_CASE("MdsDescriptor models Descriptor: extract, dissimilarity, serialisation") {
    static_assert(Descriptor<MdsDescriptor>);
    CHECK(MdsDescriptor::name() == "mds");
    MdsDescriptorOptions o;
    o.form.keep_points = 100;
    const MdsDescriptor d(o);
    CHECK(d.parameters().find("mds:backend=fmm") == 0);
    CHECK(d.parameters().find("points=100") != std::string::npos);
    const EigenMesh strip = test::grid(16, 6, 3.0, 1.0);
    const auto a = d.extract(strip), b = d.extract(rolled(strip, 3.0)),
               c = d.extract(test::icosphere(2, 0.6));
    CHECK(a.rows() == 100);
    CHECK(d.dissimilarity(a, a) == 0.0);
    CHECK(d.dissimilarity(a, b) == doctest::Approx(d.dissimilarity(b, a)).epsilon(1e-12));
    CHECK(d.dissimilarity(a, b) < 0.3 * d.dissimilarity(a, c));
    CHECK(MdsDescriptor().extract(test::tetrahedron()).rows() == 4);  // keep_points clamped to #V

    std::stringstream ss;
    d.write(ss, a);
    const auto back = d.read(ss);
    CHECK(back == a);
    std::stringstream bad("not a descriptor at all");
    CHECK_THROWS_AS(d.read(bad), IoError);
    std::string bytes;
    {
      std::stringstream s2;
      d.write(s2, a);
      bytes = s2.str();
    }
    std::stringstream cut(bytes.substr(0, bytes.size() - 5));
    CHECK_THROWS_AS(d.read(cut), IoError);
    MdsDescriptorOptions ch;
    ch.distance = MdsDistance::chamfer;
    CHECK(MdsDescriptor(ch).dissimilarity(a, b) <= d.dissimilarity(a, b));
  }
}

// BasicMds over its policies: a user backend and a user point-set distance.
// BasicMds over a user's geodesic backend and a user's point-set distance, and the run-time
// MdsDescriptor as the same template with GeodesicMethod and MdsDistance.
#include <doctest/doctest.h>

#include <descry/geodesic/dijkstra.hpp>
#include <descry/mds/mds_descriptor.hpp>
#include <sstream>

#include "support/meshes.hpp"

using namespace descry;

namespace {

// A user's backend: a thin wrapper over Dijkstra. Its members may call the mesh's free
// num_vertices(mesh) because its own vertex count is vertex_count(), not num_vertices().
class WrappedDijkstra {
 public:
  using Options = DijkstraOptions;
  static constexpr const char* name() { return "wrapped-dijkstra"; }
  template <TriangleMesh M>
  WrappedDijkstra(const M& mesh, const Options& o) : dj_(mesh, o), nv_(num_vertices(mesh)) {}
  Index vertex_count() const { return nv_; }
  VertexField distance(std::span<const Index> s) const { return dj_.distance(s); }
  VertexField distance(std::span<const Index> s, double r) const { return dj_.distance(s, r); }

 private:
  DijkstraGeodesics dj_;
  Index nv_;
};

// Archetype of PointSetDistance: name and the four-argument call.
struct CentroidDistance {
  static std::string name() { return "centroid"; }
  double operator()(const PointMatrix& X, const KdTree3&, const PointMatrix& Y, const KdTree3&) const {
    return (X.colwise().mean() - Y.colwise().mean()).norm();
  }
};
static_assert(PointSetDistance<CentroidDistance> && !PointSetDistance<int>);

}  // namespace

TEST_SUITE("mds") {
  TEST_CASE("BasicMds: a user backend gives the built-in backend's values bit for bit") {
    const EigenMesh a = test::icosphere(2), b = test::torus(16, 8);
    MdsDescriptorOptions o;
    o.form.backend = GeodesicMethod::dijkstra;
    const MdsDescriptor rt(o);
    const BasicMds<WrappedDijkstra, HausdorffDistance> user;
    const BasicMds<DijkstraGeodesics, HausdorffDistance> builtin;
    const PointMatrix ra = rt.extract(a), ua = user.extract(a), ba = builtin.extract(a);
    CHECK(ra == ua);
    CHECK(ra == ba);
    const PointMatrix rb = rt.extract(b), ub = user.extract(b);
    CHECK(rt.dissimilarity(ra, rb) == user.dissimilarity(ua, ub));
    CHECK(user.parameters().find("backend=wrapped-dijkstra") != std::string::npos);
    CHECK(user.parameters().find("distance=hausdorff") != std::string::npos);
    // Any TriangleMesh: a zero-copy view.
    CHECK(user.extract(MeshView(a.V, a.F)) == ua);
    std::stringstream ss;
    user.write(ss, ua);
    CHECK(user.read(ss) == ua);
  }

  TEST_CASE("BasicMds: a user point-set distance and canonical_form(backend, mesh)") {
    const EigenMesh a = test::icosphere(2);
    BasicMds<WrappedDijkstra, CentroidDistance>::Options o;
    o.alignment.method = AlignmentMethod::none;
    const BasicMds<WrappedDijkstra, CentroidDistance> d(o);
    const PointMatrix v = d.extract(a);
    CHECK(d.dissimilarity(v, v) == 0.0);
    CHECK(d.parameters().find("distance=centroid") != std::string::npos);

    CanonicalFormOptions f;
    f.backend = GeodesicMethod::dijkstra;
    const DijkstraGeodesics dj(a);
    const CanonicalForm x = canonical_form(dj, a, f), y = canonical_form(a, f);
    CHECK(x.points == y.points);
    CHECK(x.method_used == y.method_used);
    const DijkstraGeodesics other(test::icosphere(1));
    CHECK_THROWS_AS(canonical_form(other, a, f), InvalidArgument);
  }

  TEST_CASE("MdsDescriptor is BasicMds over the run-time policies") {
    static_assert(std::same_as<MdsDescriptor, BasicMds<>>);
    static_assert(GeodesicBackendChoice<GeodesicMethod> && GeodesicBackendChoice<WrappedDijkstra>);
    static_assert(!GeodesicBackendChoice<int> && PointSetDistanceChoice<MdsDistance>);
    MdsDescriptorOptions o;
    o.distance = MdsDistance::chamfer;
    CHECK(MdsDescriptor(o).parameters().find("distance=chamfer") != std::string::npos);
    CHECK(MdsDescriptor().parameters().find("backend=fmm") != std::string::npos);
  }
}
