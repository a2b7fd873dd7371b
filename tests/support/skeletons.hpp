// SPDX-License-Identifier: MPL-2.0
#pragma once
// Hand-made skeleton graphs with known endpoints, lengths and areas for the SRG tests.

#include <cmath>
#include <descry/srg/skeleton_graph.hpp>
#include <vector>

namespace descry::test {
// A star: centre node 0 at the origin, `arms` arms of `steps` nodes each along directions in the
// xy plane, arm k of length len[k], each edge with area 1. Returns the graph with root 0.
inline SkeletonGraph star(const std::vector<double>& len, int steps) {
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
}  // namespace descry::test
