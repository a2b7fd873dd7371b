// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/srg/endpoint_features.hpp>
#include <descry/srg/prune_skeleton.hpp>
#include <descry/srg/skeleton_graph.hpp>
#include <vector>

#include "support/skeletons.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("srg") {
  TEST_CASE("skeleton Dijkstra and endpoints on a star") {
    const auto g = star({1.0, 2.0, 3.0}, 4);
    CHECK(endpoints(g) == std::vector<Index>{4, 8, 12});
    const auto d = skeleton_distances(g, 4);
    CHECK(d[0] == doctest::Approx(1.0));
    CHECK(d[8] == doctest::Approx(3.0));
    CHECK(d[12] == doctest::Approx(4.0));
    CHECK(node_area(g, 4) == doctest::Approx(1.0));  // whole terminal edge (other end is not an endpoint)
    CHECK(nearest_skeleton_node(g, Vector3(0.1, 0.05, 0)) == 0);
  }

  TEST_CASE("bad skeletons are rejected") {
    auto g = star({1.0, 2.0}, 1);
    g.root = -1;
    CHECK_THROWS_AS(compute_endpoint_features(g), InvalidArgument);
    g.root = 0;
    g.edges.push_back({0, 0, 1, 0, 0});
    CHECK_THROWS_AS(prune_skeleton(g), InvalidArgument);
    g.edges.back() = {0, 9, 1, 0, 0};
    CHECK_THROWS_AS(skeleton_distances(g, 0), InvalidArgument);
    g.edges.pop_back();
    g.nodes.push_back({});  // an isolated endpoint-less node is fine, but a disconnected endpoint is not
    g.nodes.push_back({});
    g.edges.push_back({3, 4, 1, 0, 0});
    CHECK_THROWS_AS(compute_endpoint_features(g), InvalidArgument);
  }
}
