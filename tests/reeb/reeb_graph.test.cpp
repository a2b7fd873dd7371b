// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/reeb/reeb_graph.hpp>
#include <vector>

using namespace descry;

namespace {

// A resolution with `nodes` nodes and the given (lower, upper) edges, with edges_up/down filled.
ReebResolution hand_resolution(Index nodes, const std::vector<std::pair<Index, Index>>& edges) {
  ReebResolution r;
  r.nodes.resize(static_cast<std::size_t>(nodes));
  for (const auto& [a, b] : edges) {
    ReebEdge e;
    e.lower = a;
    e.upper = b;
    r.nodes[b].edges_down.push_back(static_cast<Index>(r.edges.size()));
    r.nodes[a].edges_up.push_back(static_cast<Index>(r.edges.size()));
    r.edges.push_back(e);
  }
  return r;
}

ContourGraph hand_contours(Index nodes, const std::vector<std::pair<Index, Index>>& edges) {
  ContourGraph g;
  g.nodes.resize(static_cast<std::size_t>(nodes));
  for (const auto& [a, b] : edges) {
    ContourEdge e;
    e.a = a;
    e.b = b;
    g.edges.push_back(e);
  }
  return g;
}

}  // namespace

TEST_SUITE("reeb") {
  TEST_CASE("graph_components, first_betti_number and degree of hand-made resolutions") {
    // A path 0-1-2 and an isolated node 3: two components, no loop.
    const ReebResolution path = hand_resolution(4, {{0, 1}, {1, 2}});
    CHECK(graph_components(path) == 2);
    CHECK(first_betti_number(path) == 0);
    CHECK(degree(path, 1) == 2);
    CHECK(degree(path, 3) == 0);
    // The torus' graph: 0 -> {1, 2} -> 3, one loop; a parallel edge adds another.
    const ReebResolution loop = hand_resolution(4, {{0, 1}, {0, 2}, {1, 3}, {2, 3}});
    CHECK(graph_components(loop) == 1);
    CHECK(first_betti_number(loop) == 1);
    const ReebResolution doubled = hand_resolution(2, {{0, 1}, {0, 1}});
    CHECK(first_betti_number(doubled) == 1);
    CHECK(degree(doubled, 0) == 2);
    // Empty.
    CHECK(graph_components(ReebResolution{}) == 0);
    CHECK(first_betti_number(ReebResolution{}) == 0);
    CHECK(ReebResolution{}.num_intervals() == 1);
  }

  TEST_CASE("contour-graph components, loops and degrees") {
    // Two triangles (each one loop) and a leaf hanging off the first: 2 components, 2 loops.
    const ContourGraph g = hand_contours(7, {{0, 1}, {1, 2}, {2, 0}, {2, 3}, {4, 5}, {5, 6}, {6, 4}});
    CHECK(graph_components(g) == 2);
    CHECK(first_betti_number(g) == 2);
    CHECK(degrees(g) == std::vector<Index>{2, 2, 3, 1, 2, 2, 2});
    CHECK(graph_components(hand_contours(3, {})) == 3);
  }
}
