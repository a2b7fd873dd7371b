// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>

#include <descry/srg/endpoint_dissimilarity.hpp>
#include <descry/srg/endpoint_features.hpp>
#include <descry/srg/prune_skeleton.hpp>

using namespace descry;

namespace {
// A star: centre node 0 at the origin, `arms` arms of `steps` nodes each along directions in the
// xy plane, arm k of length len[k], each edge with area 1. Returns the graph with root 0.
SkeletonGraph star(const std::vector<double>& len, int steps) {
  SkeletonGraph g;
  g.nodes.push_back({});
  const double pi = std::acos(-1.0);
  for (std::size_t k = 0; k < len.size(); ++k) {
    const Vector3 dir(std::cos(2 * pi * k / len.size()), std::sin(2 * pi * k / len.size()), 0);
    Index prev = 0;
    for (int s = 1; s <= steps; ++s) {
      SkeletonNode n;
      n.position = dir * len[k] * s / steps;
      g.nodes.push_back(n);
      const Index cur = g.num_nodes() - 1;
      g.edges.push_back({prev, cur, len[k] / steps, 1.0, 0});
      prev = cur;
    }
  }
  g.total_area = static_cast<double>(g.edges.size());
  g.root = 0;
  return g;
}
}  // namespace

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
  TEST_CASE("endpoint features of a star follow eq. 5") {
    const auto raw = star({1.0, 2.0, 3.0}, 4);
    const auto g = prune_skeleton(raw, {.contract_chains = true, .min_branch_length = 0, .min_branch_area = 0});
    CHECK(g.num_nodes() == 4);  // centre + 3 tips
    CHECK(g.num_edges() == 3);
    CHECK(total_length(g) == doctest::Approx(6.0));
    const auto f = compute_endpoint_features(g);
    REQUIRE(f.size() == 3);
    // Branch areas 4 of 12 each (4 unit edges contracted into one).
    for (int i = 0; i < 3; ++i) CHECK(f.w(i, 0) == doctest::Approx(4.0 / 12.0));
    // Root sums: 1 + 2 + 3 = 6. Endpoint 1: paths 0 + 3 + 4 = 7 -> 7/6; dc = 1/6.
    CHECK(f.w(0, 1) == doctest::Approx(7.0 / 6.0));
    CHECK(f.w(1, 1) == doctest::Approx((3.0 + 0 + 5.0) / 6.0));
    CHECK(f.w(2, 1) == doctest::Approx((4.0 + 5.0) / 6.0));
    CHECK(f.w(0, 2) == doctest::Approx(1.0 / 6.0));
    CHECK(f.w(2, 2) == doctest::Approx(3.0 / 6.0));
    CHECK(f.w.col(2).sum() == doctest::Approx(1.0));
    // Contraction keeps path lengths: the raw graph gives the same path features.
    const auto fr = compute_endpoint_features(raw);
    CHECK((fr.w.rightCols<2>() - f.w.rightCols<2>()).norm() == doctest::Approx(0.0).epsilon(1e-12));
  }
  TEST_CASE("features are invariant to scaling lengths and areas") {
    auto g = star({1.0, 1.5, 2.5, 0.7}, 3);
    const auto f0 = compute_endpoint_features(g);
    for (auto& e : g.edges) {
      e.length *= 3.7;
      e.area *= 3.7 * 3.7;
    }
    g.total_area *= 3.7 * 3.7;
    const auto f1 = compute_endpoint_features(g);
    CHECK((f0.w - f1.w).norm() == doctest::Approx(0.0).epsilon(1e-12));
  }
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
    g.edges = {{0, 1, 1, 1, 0}, {1, 2, 1, 1, 0}, {2, 3, 1, 1, 0}, {1, 4, 1, 1, 0}, {4, 3, 1, 1, 0}, {3, 5, 1, 1, 0}};
    g.total_area = 6;
    g.root = 2;
    const auto p = prune_skeleton(g, {.min_branch_length = 0, .min_branch_area = 0});
    CHECK(p.num_edges() - p.num_nodes() + 1 == 1);  // still one loop
    CHECK(endpoints(p).size() == 2);
    for (const auto& e : p.edges) CHECK(e.a != e.b);
  }
  TEST_CASE("endpoint dissimilarities") {
    const auto a = compute_endpoint_features(star({1.0, 2.0, 3.0}, 2));
    const auto b = compute_endpoint_features(star({1.0, 2.0, 3.5, 1.2}, 2));
    const AssignmentMatching as;
    const AllPairsSum all;
    CHECK(as(a, a).distance == doctest::Approx(0.0));
    CHECK(as(a, b).distance > 0.0);
    CHECK(as(a, b).distance == doctest::Approx(as(b, a).distance));
    CHECK(all(a, b).distance == doctest::Approx(all(b, a).distance));
    // Eq. 6 by hand.
    double s = 0;
    for (int i = 0; i < a.size(); ++i)
      for (int j = 0; j < b.size(); ++j) s += (a.w.row(i) - b.w.row(j)).norm();
    CHECK(all(a, b).distance == doctest::Approx(s));
    CHECK(AllPairsSum{.mean = true}(a, b).distance == doctest::Approx(s / 12));
    // Padding: 3 vs 4 endpoints leaves one dummy pair; the cost includes its ||w||.
    const auto m = as(a, b);
    CHECK(m.pairs.size() == 4);
    int dummies = 0;
    double check = 0;
    for (const auto& [i, j] : m.pairs) {
      if (i < 0) {
        ++dummies;
        check += b.w.row(j).norm();
      } else {
        check += (a.w.row(i) - b.w.row(j)).norm();
      }
    }
    CHECK(dummies == 1);
    CHECK(check == doctest::Approx(m.distance));
    // Empty against non-empty: every endpoint unmatched.
    EndpointFeatures none;
    none.w.resize(0, 3);
    CHECK(as(none, a).distance == doctest::Approx(a.w.rowwise().norm().sum()));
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
