// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/amrg/amrg_descriptor.hpp>
#include <descry/descriptor/descriptor.hpp>
#include <numbers>
#include <sstream>
#include <vector>

#include "support/amrg.hpp"
#include "support/meshes.hpp"
#include "support/shapes.hpp"

using namespace descry;
using namespace descry::test;

namespace {
// The user policies of the aMRG policies case (a local class cannot hold a member template).
struct ZHeight {
  std::string name() const { return "z"; }
  template <TriangleMesh M>
  VertexField values(const M& m) const {
    VertexField z(num_vertices(m));
    for (Index v = 0; v < num_vertices(m); ++v) z[v] = position(m, v).z();
    return normalize_to_unit_range(z);
  }
};
struct NodeCount {
  std::string tag() const { return "nodes"; }
  double dissimilarity(const AttributedMrg& a, const AttributedMrg& b) const {
    return std::abs(double(a.resolutions.back().nodes.size()) - double(b.resolutions.back().nodes.size()));
  }
};
}  // namespace

TEST_SUITE("amrg") {
  TEST_CASE("AmrgDescriptor: identity, invariance to rigid motion and scale, serialisation") {
    const AmrgDescriptor d(test_options());
    CHECK(AmrgDescriptor::name() == "amrg");
    const auto m = test::humanoid(0.06);
    const auto a = d.extract(m);
    CHECK(a.num_resolutions() == 2);  // the default R = 1
    CHECK(d.dissimilarity(a, a) == doctest::Approx(0.0).epsilon(1e-12));
    const auto b = d.extract(moved(m, 2.5));
    CHECK(d.similarity(a, b) > 0.995);
    const auto s = d.extract(test::spider(0.06));
    CHECK(d.dissimilarity(a, s) > d.dissimilarity(a, b));
    CHECK(d.dissimilarity(a, s) == d.dissimilarity(s, a));
    std::stringstream io;
    d.write(io, a);
    const auto back = d.read(io);
    CHECK(back.attribute_names == a.attribute_names);
    CHECK(node_count(back) == node_count(a));
    CHECK(d.dissimilarity(back, a) == doctest::Approx(0.0).epsilon(1e-12));
    CHECK(d.dissimilarity(back, s) == doctest::Approx(d.dissimilarity(a, s)));
    std::stringstream bad("DSCYSRG0xxxxxxxxxxxx");
    CHECK_THROWS_AS(d.read(bad), IoError);
    std::stringstream full;
    d.write(full, a);
    std::stringstream cut(full.str().substr(0, full.str().size() / 2));
    CHECK_THROWS_AS(d.read(cut), IoError);
    CHECK(d.parameters().find("R=1") != std::string::npos);
    CHECK(d.parameters().find(";leaf=0.003") != std::string::npos);
  }

  // The policies of BasicAmrgDescriptor: a user Morse function, the quantile cuts, a user matcher,
  // and a non-Eigen mesh type, each reaching extraction and comparison.
  TEST_CASE("aMRG policies: Morse function, cuts, matcher and mesh type are the user's") {
    const EigenMesh torus = test::torus(32, 16), sphere = test::icosphere(3);
    using Quantile = BasicAmrgDescriptor<ZHeight, TungMatcher, QuantileCuts>;
    const Quantile q({.resolution = 2}, tung_attributes());
    const auto vt = q.extract(torus);
    CHECK(vt.resolutions.size() == 3);
    CHECK(q.dissimilarity(vt, vt) == doctest::Approx(0.0).epsilon(1e-12));
    CHECK(q.dissimilarity(vt, q.extract(sphere)) > 0.0);
    CHECK(q.parameters().find(";f=z") != std::string::npos);
    CHECK(q.parameters().find(";cuts=quantile") != std::string::npos);
    using Counting = BasicAmrgDescriptor<ZHeight, NodeCount>;
    const Counting c({.resolution = 3}, tung_attributes(), ZHeight{}, NodeCount{});
    // A torus cut across its axis has two nodes in its middle intervals where a sphere has one.
    CHECK(c.dissimilarity(c.extract(torus), c.extract(sphere)) > 0.0);
    CHECK(c.parameters().find(";matcher=nodes") != std::string::npos);
    // The default composition is today's descriptor, and any TriangleMesh is accepted.
    const AmrgDescriptor d({.resolution = 2});
    const MeshView<VertexMatrix, FaceMatrix> view(sphere.V, sphere.F);
    const auto vs = d.extract(sphere);
    CHECK(d.dissimilarity(d.extract(view), vs) == d.dissimilarity(vs, vs));
    CHECK(d.parameters().find(";f=") == std::string::npos);
  }

  TEST_CASE("aMRG min_leaf_area: small finest leaves are flattened before the graph is built") {
    const EigenMesh m = test::humanoid(0.05);
    const AmrgDescriptor plain({.resolution = 2, .min_leaf_area = 0});
    const AmrgDescriptor pruned({.resolution = 2, .min_leaf_area = 0.01});
    CHECK(AmrgOptions{}.resolution == 1);  // the defaults chosen on training people
    CHECK(AmrgOptions{}.min_leaf_area == 0.003);
    CHECK(pruned.parameters().find(";leaf=0.01") != std::string::npos);
    CHECK(plain.parameters().find(";leaf=") == std::string::npos);
    const auto a = plain.extract(m), b = pruned.extract(m);
    // Every finest leaf of the pruned graph (one neighbour) holds at least 1% of the area, as
    // its relative-area attribute (normalised to sum 1) shows.
    const auto& fine = b.resolutions.back();
    for (const auto& n : fine.nodes)
      if (n.up.size() + n.down.size() == 1) CHECK(n.attributes[0][0] >= 0.01);
    CHECK(fine.nodes.size() <= a.resolutions.back().nodes.size());
    CHECK(pruned.dissimilarity(b, b) == doctest::Approx(0.0).epsilon(1e-12));
    // A bad share is refused when the descriptor is made, before any costly extraction.
    CHECK_THROWS_WITH_AS(AmrgDescriptor({.resolution = 2, .min_leaf_area = 1}),
                         doctest::Contains("min_leaf_area"), InvalidArgument);
    CHECK_THROWS_AS(AmrgDescriptor({.min_leaf_area = -0.5}), InvalidArgument);
  }
}
