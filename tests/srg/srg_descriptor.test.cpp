// SPDX-License-Identifier: MPL-2.0
// SrgDescriptor on shapes with known endpoints; and the SRG readings as options (docs/algorithms.md,
// "Spectral Reeb graph readings"): eq. 6 as printed, the assignment with or without the dummy cost,
// a_i of the terminal branch or of the triangles around the endpoint; their registry settings; the
// default's parameters unchanged.
#include <doctest/doctest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <descry/descriptor/descriptor.hpp>
#include <descry/registry/builtin_descriptors.hpp>
#include <descry/srg/srg_descriptor.hpp>
#include <initializer_list>
#include <sstream>
#include <string>

#include "support/meshes.hpp"
#include "support/shapes.hpp"

using namespace descry;

namespace {
EigenMesh moved(const EigenMesh& m, double scale) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(1.1, Vector3(-1, 2, 0.5).normalized()).toRotationMatrix();
  return test::rigidly_moved(m, scale, R, Vector3(-4, 1, 7));
}
std::vector<Vector3> endpoint_positions(const SpectralReebGraph& g) {
  std::vector<Vector3> p;
  for (Index e : g.features.endpoints) p.push_back(g.skeleton.nodes[e].position);
  return p;
}
EigenMesh capsule(double cell) {
  synth::ImplicitSurface s;
  s.primitives.push_back(test::limb({-0.6, 0, 0}, {0.6, 0, 0}, 0.15, 0.15));
  return test::polygonize_solid(s, cell);
}
EndpointFeatures srg_reading_features(std::initializer_list<std::array<double, 3>> rows) {
  EndpointFeatures f;
  f.w.resize(static_cast<Index>(rows.size()), 3);
  Index i = 0;
  for (const auto& r : rows) {
    f.endpoints.push_back(i);
    f.w.row(i++) << r[0], r[1], r[2];
  }
  return f;
}
}  // namespace

TEST_SUITE("srg") {
  TEST_CASE("capsule: two endpoints with the analytic features") {
    const auto g = spectral_reeb_graph(capsule(0.04));
    REQUIRE(g.features.size() == 2);
    for (int i = 0; i < 2; ++i) {
      CHECK(g.features.w(i, 0) == doctest::Approx(0.5).epsilon(0.03));  // half the surface each
      CHECK(g.features.w(i, 1) == doctest::Approx(1.0).epsilon(1e-9));  // L / L
      CHECK(g.features.w(i, 2) == doctest::Approx(0.5).epsilon(0.03));  // root in the middle
    }
    const auto p = endpoint_positions(g);
    CHECK(std::abs(p[0].x()) > 0.6);
    CHECK(p[0].x() * p[1].x() < 0);
  }
  TEST_CASE("humanoid: five endpoints at the head, hands and feet") {
    const auto g = spectral_reeb_graph(test::humanoid(0.05));
    REQUIRE(g.features.size() == 5);
    int head = 0, hands = 0, feet = 0;
    for (const Vector3& p : endpoint_positions(g)) {
      head += p.z() > 1.6;
      feet += p.z() < 0.15;
      hands += std::abs(p.x()) > 0.4 && p.z() > 0.6 && p.z() < 1.0;
    }
    CHECK(head == 1);
    CHECK(hands == 2);
    CHECK(feet == 2);
    CHECK(g.features.w.col(0).sum() < 1.0);  // the branches do not cover the torso
    CHECK(g.features.w.col(2).sum() == doctest::Approx(1.0));
  }
  TEST_CASE("spider: eight feet plus the two body ends") {
    const auto g = spectral_reeb_graph(test::spider(0.05));
    REQUIRE(g.features.size() == 10);
    int feet = 0, body = 0;
    for (const Vector3& p : endpoint_positions(g)) {
      feet += p.z() < 0.1;
      body += p.z() > 0.3 && std::abs(p.x()) > 0.8;
    }
    CHECK(feet == 8);
    CHECK(body == 2);
  }
  TEST_CASE("star shapes: one endpoint per arm") {
    for (int arms : {3, 5, 7}) {
      CAPTURE(arms);
      CHECK(spectral_reeb_graph(test::star(arms, 0.05)).features.size() == arms);
    }
  }
  TEST_CASE("the sign of phi_2 does not matter") {
    const auto m = test::humanoid(0.05);
    const VertexField phi = fiedler_vector(m);
    const auto a = spectral_reeb_graph(m, phi), b = spectral_reeb_graph(m, VertexField(-phi));
    REQUIRE(a.features.size() == b.features.size());
    CHECK(a.skeleton.num_nodes() == b.skeleton.num_nodes());
    // Same endpoints (as positions) with the same features, in any order.
    for (Index i = 0; i < a.features.size(); ++i) {
      Index j = 0;
      for (Index k = 0; k < b.features.size(); ++k)
        if ((endpoint_positions(b)[k] - endpoint_positions(a)[i]).norm() <
            (endpoint_positions(b)[j] - endpoint_positions(a)[i]).norm())
          j = k;
      CHECK((endpoint_positions(b)[j] - endpoint_positions(a)[i]).norm() < 1e-9);
      CHECK((a.features.w.row(i) - b.features.w.row(j)).norm() < 1e-9);
    }
    CHECK(AssignmentMatching{}(a.features, b.features).distance < 1e-9);
  }
  TEST_CASE("SrgDescriptor: invariance, minimality of D(G, G), symmetry, serialisation") {
    const SrgDescriptor d;
    const BasicSrgDescriptor<AllPairsSum> eq6;
    CHECK(SrgDescriptor::name() == "srg");
    const auto hm = test::humanoid(0.05);
    const auto h = d.extract(hm);
    const auto hmoved = d.extract(moved(hm, 0.37));
    CHECK(hmoved.features.size() == h.features.size());
    CHECK(d.dissimilarity(h, hmoved) < 1e-3);
    const auto s = d.extract(test::spider(0.05));
    const auto t = d.extract(test::star(6, 0.05));
    CHECK(d.dissimilarity(h, h) == 0.0);
    for (const auto* o : {&s, &t, &hmoved}) {
      CHECK(d.dissimilarity(h, *o) == doctest::Approx(d.dissimilarity(*o, h)));
      CHECK(eq6.dissimilarity(h, *o) == doctest::Approx(eq6.dissimilarity(*o, h)));
    }
    CHECK(d.dissimilarity(h, s) > 0.1);
    CHECK(d.dissimilarity(h, t) > 0.05);
    // Eq. 6 is not 0 on identical graphs, but still no larger than against other shapes.
    CHECK(eq6.dissimilarity(h, h) > 0.0);
    CHECK(eq6.dissimilarity(h, h) <= eq6.dissimilarity(h, s));
    CHECK(eq6.dissimilarity(h, h) <= eq6.dissimilarity(h, t));
    CHECK(d.match(h, s).pairs.size() == 10);  // 5 real pairs + 5 dummies
    std::stringstream io;
    d.write(io, h);
    const auto back = d.read(io);
    CHECK(back.features.endpoints == h.features.endpoints);
    CHECK(d.dissimilarity(back, h) == 0.0);
    CHECK(back.skeleton.num_edges() == h.skeleton.num_edges());
    std::stringstream bad("DSCYAMRG.......");
    CHECK_THROWS_AS(d.read(bad), IoError);
    std::stringstream full;
    d.write(full, h);
    std::stringstream cut(full.str().substr(0, full.str().size() - 7));
    CHECK_THROWS_AS(d.read(cut), IoError);
    CHECK(d.parameters().find("matcher=assignment") != std::string::npos);
    CHECK(eq6.parameters().find("matcher=all-pairs") != std::string::npos);
  }
  TEST_CASE("bad input gives clear errors") {
    // Two disjoint spheres: phi_2 would be a component indicator.
    auto a = test::icosphere(2), b = test::icosphere(2);
    EigenMesh two;
    two.V.resize(a.V.rows() * 2, 3);
    two.V << a.V, (b.V.rowwise() + Eigen::RowVector3d(5, 0, 0));
    two.F.resize(a.F.rows() * 2, 3);
    two.F << a.F, (b.F.array() + static_cast<Index>(a.V.rows())).matrix();
    CHECK_THROWS_AS(SrgDescriptor{}.extract(two), InvalidMeshError);
    CHECK_THROWS_AS(spectral_reeb_graph(two, VertexField(two.V.col(0))), InvalidMeshError);
    const auto s = test::icosphere(2);
    CHECK_THROWS_AS(spectral_reeb_graph(s, VertexField::Ones(num_vertices(s))), InvalidArgument);
    CHECK_THROWS_AS(spectral_reeb_graph(s, VertexField::Ones(3)), InvalidArgument);
    CHECK_THROWS_AS(spectral_reeb_graph(s, VertexField(s.V.col(2)), {.levels = 0}), InvalidArgument);
    auto nan = s;
    nan.V(4, 1) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(SrgDescriptor{}.extract(nan), InvalidMeshError);
  }

  TEST_CASE("readings: the assignment with and without the dummy cost") {
    const auto a = srg_reading_features({{0.1, 1.0, 0.5}, {0.2, 1.2, 0.5}});
    const auto b = srg_reading_features({{0.1, 1.0, 0.5}, {0.2, 1.2, 0.5}, {0.3, 0.0, 0.4}});
    const AssignmentMatching with{}, without{false};
    CHECK(with.dummy_cost);
    CHECK(with(a, b).distance == doctest::Approx(b.w.row(2).norm()));
    CHECK(without(a, b).distance == 0.0);  // a is contained in b
    CHECK(without(b, a).distance == 0.0);
    CHECK(with(a, b).pairs.size() == 3);
    CHECK(without(a, b).pairs.size() == 3);  // the unmatched endpoint is still reported
    CHECK(with.tag() == "assignment");
    CHECK(without.tag() == "assignment-nodummy");
    CHECK(AllPairsSum{}.tag() == "all-pairs");
    CHECK(AllPairsSum{true}.tag() == "all-pairs-mean");
  }

  TEST_CASE("readings: a_i of the triangles around the endpoint") {
    const auto m = test::humanoid(0.05);
    const auto branch = spectral_reeb_graph(m);
    SpectralReebGraphOptions o;
    o.endpoint_area = EndpointAreaReading::triangles;
    const auto local = spectral_reeb_graph(m, o);
    REQUIRE(local.features.size() == branch.features.size());
    CHECK(local.features.endpoints == branch.features.endpoints);
    CHECK(local.features.w.rightCols(2) == branch.features.w.rightCols(2));  // only a_i changes
    double ring_max = 0;
    for (Index i = 0; i < local.features.size(); ++i) {
      CHECK(local.features.w(i, 0) > 0.0);
      CHECK(local.features.w(i, 0) < branch.features.w(i, 0));  // a few triangles < a whole limb
      ring_max = std::max(ring_max, local.features.w(i, 0));
    }
    CHECK(ring_max < 0.05);
    // The parameters name the reading only when it is not the default.
    CHECK(SrgDescriptor().parameters().find("a_i") == std::string::npos);
    CHECK(SrgDescriptor(o).parameters().find(";a_i=triangles") != std::string::npos);
  }

  TEST_CASE("readings: registry settings") {
    const auto reg = builtin_descriptors();
    const std::string base = SrgDescriptor().parameters();
    CHECK(base.substr(base.find("matcher=")) == "matcher=assignment");
    CHECK(reg.create("srg").parameters() == base);
    CHECK(reg.create("srg", {{"matching", "assignment"}, {"dummy", "1"}}).parameters() == base);
    CHECK(reg.create("srg", {{"dummy", "0"}}).parameters().find("matcher=assignment-nodummy") !=
          std::string::npos);
    CHECK(reg.create("srg", {{"matching", "all-pairs"}}).parameters().find("matcher=all-pairs") !=
          std::string::npos);
    CHECK(reg.create("srg", {{"matching", "all-pairs"}, {"mean", "1"}}).parameters().find("all-pairs-mean") !=
          std::string::npos);
    CHECK(reg.create("srg", {{"endpoint_area", "triangles"}}).parameters().find(";a_i=triangles") !=
          std::string::npos);
    CHECK_THROWS_AS(reg.create("srg", {{"matching", "greedy"}}), InvalidArgument);
    CHECK_THROWS_AS(reg.create("srg", {{"mean", "1"}}), InvalidArgument);  // assignment has no mean
    CHECK_THROWS_AS(reg.create("srg", {{"matching", "all-pairs"}, {"dummy", "0"}}), InvalidArgument);
    CHECK_THROWS_AS(reg.create("srg", {{"endpoint_area", "vertex"}}), InvalidArgument);
    CHECK_THROWS_AS(reg.create("srg", {{"dumy", "0"}}), InvalidArgument);
    // The registry's eq. 6 equals the templated one.
    const auto m = test::humanoid(0.05), s = test::spider(0.05);
    const AnyDescriptor eq6 = reg.create("srg", {{"matching", "all-pairs"}});
    const BasicSrgDescriptor<AllPairsSum> direct;
    CHECK(eq6.dissimilarity(eq6.extract(m), eq6.extract(s)) ==
          direct.dissimilarity(direct.extract(m), direct.extract(s)));
  }

  // The cut policy of BasicSrgDescriptor: the K midpoints given as user cuts reproduce the
  // default descriptor bit for bit (through the policy path), and quantile cuts are accepted.
  TEST_CASE("SRG cut policy: user cuts equal to the midpoints reproduce the default; quantiles work") {
    const EigenMesh m = test::humanoid(0.04);
    const SrgDescriptor base({.levels = 24});
    const BasicSrgDescriptor<AssignmentMatching, FiedlerMorse, UserCuts> user({.levels = 24}, {}, {},
                                                                              UserCuts{midpoint_cuts(24)});
    const auto a = base.extract(m), b = user.extract(m);
    std::ostringstream wa, wb;
    base.write(wa, a);
    user.write(wb, b);
    CHECK(wa.str() == wb.str());
    CHECK(user.parameters().find(";cuts=user:") != std::string::npos);
    CHECK(base.parameters().find(";cuts=") == std::string::npos);
    const BasicSrgDescriptor<AssignmentMatching, FiedlerMorse, QuantileCuts> q({.levels = 24});
    const auto c = q.extract(m);
    CHECK(c.features.size() >= 2);
    CHECK(q.dissimilarity(c, c) == 0.0);
    CHECK(q.parameters().find(";cuts=quantile") != std::string::npos);
  }
}
