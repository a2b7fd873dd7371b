// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The skeleton graph of the Spectral Reeb Graph (Mohamed & Ben Hamza): nodes with a position
/// and a share of the surface area, edges weighted by their length along the skeleton, plus the
/// graph queries the endpoint features need (degrees, endpoints, Dijkstra shortest paths).
///
/// A SkeletonGraph is a small weighted graph (tens to hundreds of nodes), independent of any
/// mesh; `skeleton_from_contour_graph()` in srg/spectral_reeb_graph.hpp fills it from the Reeb
/// builder's contour graph, `prune_skeleton()` in srg/prune_skeleton.hpp simplifies it, and a
/// user may fill one by hand (any skeleton with node areas works with the endpoint features).
///
/// Area bookkeeping: every node and every edge carries an area (m^2); together they sum to the
/// surface area. An edge's area is the surface its band(s) cover, a node's own area is what
/// pruning folded into it. `node_area()` says how much of it belongs to a node.

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry {

/// A skeleton node.
struct SkeletonNode {
  /// Position in space, m (centroid of an iso-contour, extremum vertex, or band centroid).
  Vector3 position = Vector3::Zero();
  /// Surface area folded into the node itself, m^2 (see the file comment).
  Scalar area = 0;
  /// Value of the Morse function at the node (contour level, extremum value).
  Scalar value = 0;
  /// Index of the node in the graph it came from (e.g. ContourGraph::nodes), -1 if none.
  Index source = -1;
};

/// A skeleton edge between two distinct nodes; it may stand for a chain of contracted nodes.
struct SkeletonEdge {
  Index a = -1, b = -1;
  /// Length along the skeleton (sum of the centroid distances of the chain), m. Dijkstra weight.
  Scalar length = 0;
  /// Surface area covered by the edge's bands (and the chain nodes contracted into it), m^2.
  Scalar area = 0;
  /// Number of nodes contracted into this edge.
  Index contracted = 0;
};

/// A weighted skeleton graph with an optional root.
struct SkeletonGraph {
  std::vector<SkeletonNode> nodes;
  std::vector<SkeletonEdge> edges;
  /// Total surface area the graph stands for, m^2 (denominator of the relative node area).
  Scalar total_area = 0;
  /// The root node c of the endpoint features ("the mesh centroid"), -1 if not chosen.
  Index root = -1;

  Index num_nodes() const { return static_cast<Index>(nodes.size()); }
  Index num_edges() const { return static_cast<Index>(edges.size()); }
};

/// Degree of every node (parallel edges counted separately).
inline std::vector<Index> degrees(const SkeletonGraph& g) {
  std::vector<Index> d(g.nodes.size(), 0);
  for (const auto& e : g.edges) {
    ++d[static_cast<std::size_t>(e.a)];
    ++d[static_cast<std::size_t>(e.b)];
  }
  return d;
}

/// The skeleton endpoints: nodes of degree 1, ascending.
inline std::vector<Index> endpoints(const SkeletonGraph& g) {
  const auto d = degrees(g);
  std::vector<Index> out;
  for (Index i = 0; i < g.num_nodes(); ++i)
    if (d[static_cast<std::size_t>(i)] == 1) out.push_back(i);
  return out;
}

/// Sum of all edge lengths, m.
inline Scalar total_length(const SkeletonGraph& g) {
  Scalar s = 0;
  for (const auto& e : g.edges) s += e.length;
  return s;
}

/// Area attributed to node `n`, m^2: its own area plus, for each incident edge, the whole edge
/// area when `n` is an endpoint and the other end is not (the endpoint's terminal branch covers
/// that surface), nothing when `n` is the non-endpoint side of such an edge, and half of it
/// otherwise.
inline Scalar node_area(const SkeletonGraph& g, Index n) {
  const auto d = degrees(g);
  Scalar a = g.nodes[static_cast<std::size_t>(n)].area;
  for (const auto& e : g.edges) {
    if (e.a != n && e.b != n) continue;
    const Index other = e.a == n ? e.b : e.a;
    const bool me_end = d[static_cast<std::size_t>(n)] == 1,
               other_end = d[static_cast<std::size_t>(other)] == 1;
    if (me_end && !other_end)
      a += e.area;
    else if (me_end == other_end)
      a += 0.5 * e.area;
  }
  return a;
}

/// \throws InvalidArgument if an edge names a node out of range, is a self-loop, or a length or
/// area is negative or not finite. `who` prefixes the message.
inline void check_skeleton(const SkeletonGraph& g, const char* who) {
  const Index n = g.num_nodes();
  for (Index i = 0; i < g.num_edges(); ++i) {
    const auto& e = g.edges[static_cast<std::size_t>(i)];
    if (e.a < 0 || e.a >= n || e.b < 0 || e.b >= n)
      throw InvalidArgument(std::string(who) + ": skeleton edge " + std::to_string(i) +
                            " names a node outside [0, " + std::to_string(n) + ")");
    if (e.a == e.b)
      throw InvalidArgument(std::string(who) + ": skeleton edge " + std::to_string(i) + " is a self-loop");
    if (!(e.length >= 0) || !std::isfinite(e.length) || !(e.area >= 0) || !std::isfinite(e.area))
      throw InvalidArgument(std::string(who) + ": skeleton edge " + std::to_string(i) +
                            " has a negative or non-finite length or area");
  }
  for (Index i = 0; i < n; ++i)
    if (!(g.nodes[static_cast<std::size_t>(i)].area >= 0) ||
        !std::isfinite(g.nodes[static_cast<std::size_t>(i)].area))
      throw InvalidArgument(std::string(who) + ": skeleton node " + std::to_string(i) +
                            " has a negative or non-finite area");
  if (g.root < -1 || g.root >= n)
    throw InvalidArgument(std::string(who) + ": skeleton root outside the graph");
}

/// Adjacency lists: for node i, (neighbour, edge index) pairs in edge order.
inline std::vector<std::vector<std::pair<Index, Index>>> skeleton_adjacency(const SkeletonGraph& g) {
  std::vector<std::vector<std::pair<Index, Index>>> adj(g.nodes.size());
  for (Index i = 0; i < g.num_edges(); ++i) {
    const auto& e = g.edges[static_cast<std::size_t>(i)];
    adj[static_cast<std::size_t>(e.a)].emplace_back(e.b, i);
    adj[static_cast<std::size_t>(e.b)].emplace_back(e.a, i);
  }
  return adj;
}

/// Dijkstra shortest-path distances along the skeleton from `source` to every node, m (edge
/// weight = SkeletonEdge::length); +infinity for nodes in another component. O(E log V).
/// \throws InvalidArgument if `source` is not a node or the graph is malformed (check_skeleton).
inline std::vector<Scalar> skeleton_distances(const SkeletonGraph& g, Index source) {
  check_skeleton(g, "skeleton_distances");
  if (source < 0 || source >= g.num_nodes())
    throw InvalidArgument("skeleton_distances: source node " + std::to_string(source) + " outside the graph");
  const auto adj = skeleton_adjacency(g);
  std::vector<Scalar> dist(g.nodes.size(), infinity);
  using Item = std::pair<Scalar, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  dist[static_cast<std::size_t>(source)] = 0;
  heap.emplace(0.0, source);
  while (!heap.empty()) {
    const auto [d, u] = heap.top();
    heap.pop();
    if (d > dist[static_cast<std::size_t>(u)]) continue;  // stale entry
    for (const auto& [v, e] : adj[static_cast<std::size_t>(u)]) {
      const Scalar nd = d + g.edges[static_cast<std::size_t>(e)].length;
      if (nd < dist[static_cast<std::size_t>(v)]) {
        dist[static_cast<std::size_t>(v)] = nd;
        heap.emplace(nd, v);
      }
    }
  }
  return dist;
}

/// The node nearest (Euclidean) to point `p`, -1 for an empty graph. Ties: lowest index.
inline Index nearest_skeleton_node(const SkeletonGraph& g, const Vector3& p) {
  Index best = -1;
  Scalar bd = infinity;
  for (Index i = 0; i < g.num_nodes(); ++i) {
    const Scalar d = (g.nodes[static_cast<std::size_t>(i)].position - p).squaredNorm();
    if (d < bd) {
      bd = d;
      best = i;
    }
  }
  return best;
}

}  // namespace descry
