// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Simulation of simplicity: the symbolic perturbation that turns any piecewise-linear field
/// into a Morse function, so the Reeb graph builder never meets a tie.
///
/// **Convention (documented once, used everywhere in descry's Morse/Reeb code):**
/// 1. Vertices are ordered by (value, vertex index): u < v iff f(u) < f(v), or f(u) == f(v) and
///    u < v. Equivalently f(v) is perturbed to f(v) + v * epsilon for an infinitesimal epsilon.
///    No two vertices are then equal, and no edge is flat.
/// 2. A cut (level) value c is perturbed to c + epsilon' with epsilon' larger than every
///    vertex perturbation but still infinitesimal: a vertex whose value equals c counts as
///    *below* the cut. Vertex v therefore lies in interval #{j : c_j < f(v)} (strict), and the
///    intervals are I_j = (c_{j-1}, c_j].
/// 3. A cut crosses edge (u, v) with u < v iff interval(u) <= j < interval(v); the crossing
///    point is at t = (c - f(u)) / (f(v) - f(u)) in [0, 1) from u (t = 0 when f(u) == c: the
///    geometric point is u itself, topologically just above it). f(v) > f(u) whenever the cut
///    crosses, so the division never fails.
/// A flat function (all values equal) puts every vertex in one interval: the graph is one node
/// per surface component.

#include <algorithm>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/core/types.hpp"

namespace descry {

/// Strict total order of rule 1: is u below v?
inline bool vertex_below(const VertexField& f, Index u, Index v) {
  return f[u] < f[v] || (f[u] == f[v] && u < v);
}

/// A strict vertex order: `order[k]` is the k-th lowest vertex, `rank[v]` its position.
struct VertexOrder {
  std::vector<Index> order;
  std::vector<Index> rank;
};

/// Sorts the vertices by (value, index) in O(N log N).
inline VertexOrder make_vertex_order(const VertexField& f) {
  VertexOrder o;
  const auto n = static_cast<Index>(f.size());
  o.order.resize(static_cast<std::size_t>(n));
  std::iota(o.order.begin(), o.order.end(), Index{0});
  std::sort(o.order.begin(), o.order.end(), [&](Index a, Index b) { return vertex_below(f, a, b); });
  o.rank.resize(static_cast<std::size_t>(n));
  for (Index k = 0; k < n; ++k) o.rank[static_cast<std::size_t>(o.order[k])] = k;
  return o;
}

/// Interval of a value against increasing cuts (rule 2): #{j : cuts[j] < value}.
inline Index interval_of(Scalar value, std::span<const Scalar> cuts) {
  return static_cast<Index>(std::lower_bound(cuts.begin(), cuts.end(), value) - cuts.begin());
}

/// \throws InvalidArgument if the cuts are not finite and strictly increasing.
inline void check_cuts(std::span<const Scalar> cuts, const char* who) {
  for (std::size_t j = 0; j < cuts.size(); ++j) {
    if (!std::isfinite(cuts[j]))
      throw InvalidArgument(std::string(who) + ": cut " + std::to_string(j) + " is not finite");
    if (j > 0 && !(cuts[j] > cuts[j - 1]))
      throw InvalidArgument(std::string(who) + ": cuts must be strictly increasing (cut " +
                            std::to_string(j) + ")");
  }
}

}  // namespace descry
