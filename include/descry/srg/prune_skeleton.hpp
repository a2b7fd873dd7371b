// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Pruning of non-salient skeleton nodes (Algorithm 1, step 2 of Mohamed & Ben Hamza). The
/// paper does not define the criterion; descry's definition (docs/algorithms.md, "Spectral Reeb graph") is:
///
/// 1. **Contract degree-2 chains.** A node of degree 2 whose two edges lead to two different
///    nodes is removed and its edges are joined into one, whose length is the sum of the two
///    (the skeleton path length is kept, so shortest paths do not change) and whose area is the
///    sum of both edge areas and the node's own area. The root is never contracted, nor a node
///    whose two edges go to the same neighbour (that would make a self-loop).
/// 2. **Remove short or small leaf branches.** A leaf branch is an endpoint u whose single edge
///    goes to a node of degree >= 3 (after step 1, the whole terminal branch up to its junction).
///    It is non-salient when its length is below `min_branch_length` times the total skeleton
///    length, or its area (edge area + u's own area) is below `min_branch_area` times the total
///    area. The shortest non-salient branch is removed first; its area is folded into the
///    junction node, so no surface area is lost. The root is never removed.
/// 3. Repeat 1-2 until nothing changes (a fixed point; each round removes a node, so at most
///    #nodes rounds).
///
/// Both totals are measured once, on the input graph, so the thresholds do not drift while
/// pruning. Cycles (handles, or loops left by noise) are kept.

#include <algorithm>
#include <string>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/srg/skeleton_graph.hpp"

namespace descry {

/// Options of prune_skeleton().
struct PruneOptions {
  /// Contract degree-2 chains into single edges (step 1).
  bool contract_chains = true;
  /// A leaf branch shorter than this fraction of the total skeleton length is removed.
  /// 0 disables the length test. Dimensionless, in [0, 1).
  Scalar min_branch_length = 0.04;
  /// A leaf branch covering less than this fraction of the total area is removed. 0 disables
  /// the area test. Dimensionless, in [0, 1).
  Scalar min_branch_area = 0.01;
};

/// Statistics of a prune_skeleton() run.
struct PruneStats {
  Index contracted = 0;        ///< degree-2 nodes contracted
  Index removed_branches = 0;  ///< leaf branches removed
  Index rounds = 0;            ///< contract/remove rounds until the fixed point
};

/// Prunes `g` as described in the file comment. Node order is kept (removed nodes are dropped,
/// the rest renumbered in their original order); `root` follows its node.
/// \param g a skeleton (check_skeleton must accept it); areas in m^2, lengths in m.
/// \param stats optional, receives what was done.
/// \throws InvalidArgument for a malformed graph or options outside [0, 1).
inline SkeletonGraph prune_skeleton(const SkeletonGraph& g, const PruneOptions& opts = {},
                                    PruneStats* stats = nullptr) {
  check_skeleton(g, "prune_skeleton");
  if (!(opts.min_branch_length >= 0 && opts.min_branch_length < 1) ||
      !(opts.min_branch_area >= 0 && opts.min_branch_area < 1))
    throw InvalidArgument("prune_skeleton: min_branch_length and min_branch_area must lie in [0, 1)");
  PruneStats st;
  SkeletonGraph w = g;
  const Scalar len_limit = opts.min_branch_length * total_length(g);
  Scalar area_total = g.total_area;
  if (!(area_total > 0)) {
    area_total = 0;
    for (const auto& n : g.nodes) area_total += n.area;
    for (const auto& e : g.edges) area_total += e.area;
  }
  const Scalar area_limit = opts.min_branch_area * area_total;

  const std::size_t nn = w.nodes.size();
  std::vector<char> alive(nn, 1);
  std::vector<char> edge_alive(w.edges.size(), 1);
  // Incident live edges of each node, rebuilt lazily (graphs are small: O(E) per query is fine
  // and keeps the bookkeeping obviously correct).
  auto incident = [&](Index v) {
    std::vector<Index> out;
    for (Index i = 0; i < static_cast<Index>(w.edges.size()); ++i)
      if (edge_alive[static_cast<std::size_t>(i)] &&
          (w.edges[static_cast<std::size_t>(i)].a == v || w.edges[static_cast<std::size_t>(i)].b == v))
        out.push_back(i);
    return out;
  };
  auto other = [&](Index e, Index v) {
    const auto& ed = w.edges[static_cast<std::size_t>(e)];
    return ed.a == v ? ed.b : ed.a;
  };

  bool changed = true;
  while (changed && st.rounds <= static_cast<Index>(nn) + 1) {
    changed = false;
    ++st.rounds;
    if (opts.contract_chains) {
      for (Index v = 0; v < static_cast<Index>(nn); ++v) {
        if (!alive[static_cast<std::size_t>(v)] || v == w.root) continue;
        const auto inc = incident(v);
        if (inc.size() != 2) continue;
        const Index a = other(inc[0], v), b = other(inc[1], v);
        if (a == b) continue;
        SkeletonEdge merged;
        merged.a = a;
        merged.b = b;
        const auto& e0 = w.edges[static_cast<std::size_t>(inc[0])];
        const auto& e1 = w.edges[static_cast<std::size_t>(inc[1])];
        merged.length = e0.length + e1.length;
        merged.area = e0.area + e1.area + w.nodes[static_cast<std::size_t>(v)].area;
        merged.contracted = e0.contracted + e1.contracted + 1;
        edge_alive[static_cast<std::size_t>(inc[0])] = 0;
        edge_alive[static_cast<std::size_t>(inc[1])] = 0;
        w.edges.push_back(merged);
        edge_alive.push_back(1);
        alive[static_cast<std::size_t>(v)] = 0;
        ++st.contracted;
        changed = true;
      }
    }
    // The shortest non-salient leaf branch, if any.
    Index best_leaf = -1, best_edge = -1;
    Scalar best_len = infinity;
    for (Index u = 0; u < static_cast<Index>(nn); ++u) {
      if (!alive[static_cast<std::size_t>(u)] || u == w.root) continue;
      const auto inc = incident(u);
      if (inc.size() != 1) continue;
      const Index j = other(inc[0], u);
      if (incident(j).size() < 3) continue;
      const auto& e = w.edges[static_cast<std::size_t>(inc[0])];
      const Scalar branch_area = e.area + w.nodes[static_cast<std::size_t>(u)].area;
      const bool short_branch = opts.min_branch_length > 0 && e.length < len_limit;
      const bool small_branch = opts.min_branch_area > 0 && branch_area < area_limit;
      if ((short_branch || small_branch) && e.length < best_len) {
        best_len = e.length;
        best_leaf = u;
        best_edge = inc[0];
      }
    }
    if (best_leaf >= 0) {
      const auto& e = w.edges[static_cast<std::size_t>(best_edge)];
      const Index j = other(best_edge, best_leaf);
      w.nodes[static_cast<std::size_t>(j)].area += e.area + w.nodes[static_cast<std::size_t>(best_leaf)].area;
      edge_alive[static_cast<std::size_t>(best_edge)] = 0;
      alive[static_cast<std::size_t>(best_leaf)] = 0;
      ++st.removed_branches;
      changed = true;
    }
  }

  SkeletonGraph out;
  out.total_area = g.total_area;
  std::vector<Index> remap(nn, -1);
  for (std::size_t i = 0; i < nn; ++i)
    if (alive[i]) {
      remap[i] = static_cast<Index>(out.nodes.size());
      out.nodes.push_back(w.nodes[i]);
    }
  for (std::size_t i = 0; i < w.edges.size(); ++i)
    if (edge_alive[i]) {
      SkeletonEdge e = w.edges[i];
      e.a = remap[static_cast<std::size_t>(e.a)];
      e.b = remap[static_cast<std::size_t>(e.b)];
      out.edges.push_back(e);
    }
  out.root = w.root >= 0 ? remap[static_cast<std::size_t>(w.root)] : -1;
  if (stats) *stats = st;
  return out;
}

}  // namespace descry
