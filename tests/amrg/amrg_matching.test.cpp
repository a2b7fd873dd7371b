// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/amrg/amrg_matching.hpp>
#include <descry/amrg/hilaga_attributes.hpp>
#include <descry/amrg/tung_attributes.hpp>
#include <numbers>
#include <sstream>
#include <vector>

#include "support/amrg.hpp"
#include "support/meshes.hpp"
#include "support/shapes.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("amrg") {
  TEST_CASE("matching a graph with itself gives similarity 1 and pairs every node") {
    for (const auto& m : {test::torus(40, 20, 1.0, 0.35), test::humanoid(0.05)}) {
      for (const AttributeSet& set : {tung_attributes(), hilaga_attributes(0.5)}) {
        const auto a = height_amrg(m, 4, set);
        const auto r = match_amrg(a, a, set);
        CHECK(r.similarity == doctest::Approx(1.0).epsilon(1e-12));
        for (double s : r.per_resolution) CHECK(s == doctest::Approx(1.0).epsilon(1e-12));
        CHECK(static_cast<Index>(r.pairs.size()) == node_count(a));
        Index self = 0;
        for (const auto& p : r.pairs) self += p.first == p.second;
        CHECK(self == static_cast<Index>(r.pairs.size()));
      }
    }
  }

  TEST_CASE("different shapes are less similar, symmetric, and in [0, 1]") {
    const auto set = tung_attributes();
    const auto h = height_amrg(test::humanoid(0.05), 3, set);
    const auto t = height_amrg(test::torus(40, 20, 1.0, 0.35), 3, set);
    const auto s = height_amrg(test::spider(0.05), 3, set);
    const double ht = amrg_similarity(h, t, set), hs = amrg_similarity(h, s, set),
                 ts = amrg_similarity(t, s, set);
    for (double x : {ht, hs, ts}) {
      CHECK(x >= 0.0);
      CHECK(x < 0.999);
    }
    CHECK(ht == amrg_similarity(t, h, set));
    CHECK(hs == amrg_similarity(s, h, set));
    // Pairs returned only between same-range nodes.
    for (const auto& p : match_amrg(h, s, set).pairs)
      CHECK(h.resolutions[p.resolution].nodes[p.first].interval ==
            s.resolutions[p.resolution].nodes[p.second].interval);
  }

  TEST_CASE("compared resolutions and topology options") {
    const auto set = hilaga_attributes();
    const auto a = height_amrg(test::humanoid(0.05), 3, set);
    const auto b = height_amrg(test::spider(0.05), 3, set);
    AmrgMatchOptions only2{.resolutions = {2}};
    const auto m2 = match_amrg(a, b, set, only2);
    CHECK(m2.similarity == doctest::Approx(m2.per_resolution[2]));
    for (const auto& p : m2.pairs) CHECK(p.resolution <= 2);  // nothing finer is searched
    CHECK(match_amrg(a, a, set, only2).similarity == doctest::Approx(1.0));
    AmrgMatchOptions strict;
    strict.topology = {.same_end_status = true, .same_neighbour_counts = true, .same_end_node_counts = true};
    CHECK(match_amrg(a, a, set, strict).similarity == doctest::Approx(1.0));
    CHECK(match_amrg(a, b, set, strict).similarity <= match_amrg(a, b, set).similarity + 1e-12);
    CHECK_THROWS_AS(match_amrg(a, b, set, {.resolutions = {7}}), InvalidArgument);
    const auto c = height_amrg(test::humanoid(0.05), 2, set);
    CHECK_THROWS_AS(match_amrg(a, c, set), InvalidArgument);                // different R
    CHECK_THROWS_AS(match_amrg(a, a, tung_attributes()), InvalidArgument);  // wrong set
  }

  TEST_CASE("a user attribute in the matching, and bad input") {
    AttributeSet set = hilaga_attributes(0.5, 0.5);
    set.add(VertexCount{}, 0.5);
    const AmrgDescriptor d(test_options(), set);
    const auto a = d.extract(test::humanoid(0.06));
    CHECK(a.attribute_names.back() == "vertex-count");
    CHECK(d.similarity(a, a) == doctest::Approx(1.0));
    const auto b = d.extract(test::spider(0.06));
    CHECK(d.similarity(a, b) < 1.0);
    CHECK(d.parameters().find("vertex-count:0.5") != std::string::npos);
    auto nan = test::icosphere(2);
    nan.V(3, 0) = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_AS(d.extract(nan), InvalidMeshError);
    CHECK_THROWS_AS(d.extract(EigenMesh{}), InvalidMeshError);
    const auto m = test::icosphere(2);
    const VertexField f = normalize_to_unit_range(VertexField(m.V.col(2)));
    const ReebGraph g = build_reeb_graph(m, f, {.resolution = 2, .keep_regions = false});
    CHECK_THROWS_AS(MrgContext(m, f, g), InvalidArgument);
    CHECK_THROWS_AS(build_amrg(m, f, 11, set), InvalidArgument);
  }

  TEST_CASE("Hilaga's candidate groups match a split node jointly") {
    // A: one node per interval at r = 1; B: interval 1 split into two nodes sharing b0.
    auto node = [](Index interval, Index parent, double a, std::vector<Index> up, std::vector<Index> down) {
      AmrgNode n;
      n.interval = interval;
      n.parent = parent;
      n.up = std::move(up);
      n.down = std::move(down);
      n.attributes = {{a}, {a}};
      return n;
    };
    auto graph = [&](std::vector<AmrgNode> fine) {
      AttributedMrg g;
      g.attribute_names = {"area", "mu-length"};
      g.resolutions.resize(2);
      g.resolutions[0].num_intervals = 1;
      g.resolutions[0].nodes = {node(0, -1, 1.0, {}, {})};
      g.resolutions[1].num_intervals = 2;
      for (std::size_t i = 0; i < fine.size(); ++i)
        g.resolutions[0].nodes[0].children.push_back(static_cast<Index>(i));
      g.resolutions[1].nodes = std::move(fine);
      for (auto& r : g.resolutions) r.attribute_totals = {1.0, 1.0};
      return g;
    };
    const auto A = graph({node(0, 0, 0.5, {1}, {}), node(1, 0, 0.5, {}, {0})});
    const auto B = graph({node(0, 0, 0.5, {1, 2}, {}), node(1, 0, 0.25, {}, {0}), node(1, 0, 0.25, {}, {0})});
    const auto set = hilaga_attributes();
    const auto single = match_amrg(A, B, set, {.max_group = 1});
    CHECK(single.per_resolution[1] == doctest::Approx(0.75));
    CHECK(single.similarity == doctest::Approx(0.875));
    const auto grouped = match_amrg(A, B, set);
    CHECK(grouped.per_resolution[1] == doctest::Approx(1.0));
    CHECK(grouped.similarity == doctest::Approx(1.0));
    CHECK(grouped.pairs.size() == 4);                                 // r0, a0-b0, a1-b1, a1-b2
    CHECK(match_amrg(B, A, set).similarity == doctest::Approx(1.0));  // the group may sit on either side
  }
}
