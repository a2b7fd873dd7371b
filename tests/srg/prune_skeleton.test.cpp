// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/srg/endpoint_features.hpp>
#include <descry/srg/prune_skeleton.hpp>
#include <vector>

#include "support/skeletons.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("srg") {
  TEST_CASE("pruning removes short and small leaf branches and keeps area") {
    // Arms 1, 1, 1 and a stub of 0.05 (length 0.05/3.05 < 4 %).
    auto g = star({1.0, 1.0, 1.0, 0.05}, 2);
    PruneStats st;
    const auto p = prune_skeleton(g, {}, &st);
    CHECK(st.removed_branches == 1);
    CHECK(endpoints(p).size() == 3);
    double area = 0;
    for (const auto& n : p.nodes) area += n.area;
    for (const auto& e : p.edges) area += e.area;
    CHECK(area == doctest::Approx(g.total_area));
    // Small area alone also prunes: a long arm of tiny area.
    auto h = star({1.0, 1.0, 1.0, 1.0}, 2);
    for (auto& e : h.edges)
      if (e.b >= 7) e.area = 0.01;
    h.total_area = 6.02;
    const auto q = prune_skeleton(h);
    CHECK(endpoints(q).size() == 3);
    // Fixed point: after removing a branch of a 3-star, the centre becomes degree 2 and is
    // contracted (unless it is the root).
    auto y = star({1.0, 1.0, 0.02}, 2);
    y.root = 1;
    const auto yp = prune_skeleton(y);
    CHECK(endpoints(yp).size() == 2);
    CHECK(yp.num_edges() == 2);  // root (degree 2) splits the path into two edges
    CHECK(total_length(yp) == doctest::Approx(2.0));
  }

  TEST_CASE("pruning keeps cycles and never contracts into a self-loop") {
    // Two junctions joined by two parallel paths (a handle) plus two leaves.
    SkeletonGraph g;
    for (int i = 0; i < 6; ++i) g.nodes.push_back({Vector3(i, 0, 0), 0, 0, -1});
    g.edges = {{0, 1, 1, 1, 0}, {1, 2, 1, 1, 0}, {2, 3, 1, 1, 0},
               {1, 4, 1, 1, 0}, {4, 3, 1, 1, 0}, {3, 5, 1, 1, 0}};
    g.total_area = 6;
    g.root = 2;
    const auto p = prune_skeleton(g, {.min_branch_length = 0, .min_branch_area = 0});
    CHECK(p.num_edges() - p.num_nodes() + 1 == 1);  // still one loop
    CHECK(endpoints(p).size() == 2);
    for (const auto& e : p.edges) CHECK(e.a != e.b);
  }
}
