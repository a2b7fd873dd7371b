// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <descry/descriptor/descriptor.hpp>
#include <descry/io/read_mesh.hpp>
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
    CHECK(a.samples().size() == 100);
    CHECK(a.vertices().rows() == strip.V.rows());
    CHECK(a.triangles() == strip.F);
    CHECK(d.dissimilarity(a, a) == 0.0);
    CHECK(d.dissimilarity(a, b) == doctest::Approx(d.dissimilarity(b, a)).epsilon(1e-12));
    CHECK(d.dissimilarity(a, b) < 0.3 * d.dissimilarity(a, c));
    CHECK(MdsDescriptor().extract(test::tetrahedron()).samples().size() == 4);  // keep_points clamped to #V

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

TEST_SUITE("mds") {
  TEST_CASE("default MdsDescriptor: a rigidly moved CGAL mesh is at rounding distance, other shapes apart") {
    // dino.off (3916 vertices: landmark MDS) is the mesh whose translated copy was 0.067 apart
    // when the kept samples followed rounding-level ties and were compared point to point.
    const EigenMesh dino = read_mesh(test::cgal_mesh("meshes/dino.off").string());
    const EigenMesh cow = read_mesh(test::cgal_mesh("meshes/cow.off").string());
    const double size = (dino.V.colwise().maxCoeff() - dino.V.colwise().minCoeff()).norm();
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
    const MdsDescriptor d;
    const auto a = d.extract(dino);
    for (const Vector3& t : {Vector3(1, -0.5, 0.3), Vector3(0.37, -1.21, 2.53)}) {
      const auto b = d.extract(test::rigidly_moved(dino, 1.0, R, t));
      CHECK(b.samples() == a.samples());  // ties broken by index: the same farthest-point sample
      CHECK(d.dissimilarity(a, b) <= 1e-6 * size);
      CHECK(d.dissimilarity(b, a) <= 1e-6 * size);
    }
    const auto c = d.extract(cow);
    CHECK(d.dissimilarity(a, c) > 0.05 * size);
  }

  TEST_CASE("MdsDescriptor refuses a version-1 value (a bare point set) instead of misreading it") {
    std::ostringstream os;
    BinaryWriter w(os, "test");
    w.bytes("DSCYMDS", 8);
    w.put<std::uint32_t>(1);
    w.put<std::uint64_t>(4);
    for (int i = 0; i < 12; ++i) w.put<double>(i);
    std::istringstream is(os.str());
    try {
      (void)MdsDescriptor().read(is);
      FAIL("version 1 was read");
    } catch (const IoError& e) {
      CHECK(std::string(e.what()).find("version 1") != std::string::npos);
    }
    // A corner out of range is refused too.
    const EigenMesh t = test::tetrahedron();
    const MdsDescriptor d;
    std::ostringstream good;
    d.write(good, d.extract(t));
    std::string bytes = good.str();
    const std::size_t corners = 8 + 4 + 8 + 4 * 3 * 8 + 8;  // magic, version, #V, V, #F
    bytes[corners] = 9;
    std::istringstream forged(bytes);
    CHECK_THROWS_AS(d.read(forged), IoError);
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
    const CanonicalSurface ra = rt.extract(a), ua = user.extract(a), ba = builtin.extract(a);
    CHECK(ra == ua);
    CHECK(ra == ba);
    const CanonicalSurface rb = rt.extract(b), ub = user.extract(b);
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
    const CanonicalSurface v = d.extract(a);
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
