// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Flattening of small leaves: a simplification of the Morse function that removes the
/// low-persistence extrema crossing a cut. A leaf of the finest region graph (a node with exactly
/// one edge) whose area is a tiny share of the surface is a bump (or dip) of f that just pokes
/// through one cut; as the surface deforms such bumps come and go, and each one changes the
/// graph's node and endpoint counts (a "topology flip"). Setting the values of the leaf's vertices
/// onto the cut moves the leaf into its neighbour's interval, so the region merges into its
/// neighbour and the cut no longer sees the bump. Nothing else of f changes.
///
/// \code
///   descry::ReebGraphOptions o{.resolution = 2};
///   descry::VertexField g = descry::flatten_small_leaves(mesh, mu, o, {.min_area = 1e-3}).values;
///   descry::ReebGraph G = descry::build_reeb_graph(mesh, g, o);   // leaves below 0.1% removed
///   // (unless max_passes ran out, or a leaf is the larger half of a two-node graph)
/// \endcode

#include <cmath>
#include <limits>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/reeb/build_reeb_graph.hpp"
#include "descry/reeb/reeb_graph.hpp"

namespace descry {

/// Which leaves flatten_small_leaves removes.
struct SmallLeafOptions {
  /// A leaf whose area is below min_area times the surface area is flattened; 0 flattens
  /// nothing. Range [0, 1).
  Scalar min_area = 0;
  /// At most this many rebuild-and-flatten passes (flattening a leaf can make its neighbour a
  /// new small leaf); the last pass's graph may still hold small leaves. Range [1, 64].
  Index max_passes = 8;
};

/// The flattened function and what was done.
struct FlattenedLeaves {
  /// f with every flattened leaf's vertices set onto its cut.
  VertexField values;
  /// Leaves flattened over all passes, and passes run (graphs built).
  Index flattened = 0, passes = 0;
};

namespace detail {

// Flattens the small leaves of `fine` into `f`: each moves across its one cut, onto the cut for
// a leaf above it (a value equal to a cut lies below) or to the next double for one below. When
// the neighbour is a leaf too (a two-node component), only the smaller of the two moves (the
// lower index on a tie), so the halves are never swapped.
inline Index flatten_leaves_once(const ReebResolution& fine, Scalar max_area, VertexField& f) {
  Index done = 0;
  for (std::size_t i = 0; i < fine.nodes.size(); ++i) {
    const ReebNode& n = fine.nodes[i];
    if (n.edges_down.size() + n.edges_up.size() != 1 || !(n.area < max_area) || n.vertices.empty()) continue;
    const bool above = n.edges_down.size() == 1;
    const ReebEdge& e = fine.edges[static_cast<std::size_t>(above ? n.edges_down[0] : n.edges_up[0])];
    const Index other = above ? e.lower : e.upper;
    const Scalar other_area = fine.nodes[static_cast<std::size_t>(other)].area;
    if (degree(fine, other) < 2 && (other_area < n.area || (other_area == n.area && other < Index(i))))
      continue;
    const Scalar c = fine.cuts[static_cast<std::size_t>(e.cut)];
    const Scalar to = above ? c : std::nextafter(c, std::numeric_limits<Scalar>::infinity());
    if (!std::isfinite(to)) continue;  // a cut at the largest double: nowhere above it to go
    for (Index v : n.vertices) f[v] = to;
    ++done;
  }
  return done;
}

}  // namespace detail

/// Flattens the small leaves of the finest region graph of `values` under the cuts of `cuts`
/// (its resolution or user cuts; its other fields are ignored).
/// \param mesh any TriangleMesh as build_reeb_graph accepts, metres.
/// \param values one finite value per vertex.
/// \param cuts the cuts: `cuts.cuts` if non-empty, else the 2^R uniform cuts of `cuts.resolution`.
/// \param opts the area share below which a leaf is flattened, and the pass limit.
/// \return the flattened values (a copy; `values` unchanged when min_area = 0) and the counts.
/// Cost: one build_reeb_graph of the finest resolution per pass, at most max_passes (none
/// when min_area = 0); O(#V) memory besides.
/// \throws InvalidArgument for min_area outside [0, 1) or max_passes outside [1, 64]; as
///         build_reeb_graph for a bad mesh, values or cuts.
template <TriangleMesh M>
FlattenedLeaves flatten_small_leaves(const M& mesh, const VertexField& values, const ReebGraphOptions& cuts,
                                     const SmallLeafOptions& opts) {
  if (!(opts.min_area >= 0 && opts.min_area < 1))
    throw InvalidArgument("flatten_small_leaves: min_area must lie in [0, 1)");
  if (opts.max_passes < 1 || opts.max_passes > 64)
    throw InvalidArgument("flatten_small_leaves: max_passes must lie in [1, 64]");
  FlattenedLeaves out{values, 0, 0};
  if (opts.min_area == 0) return out;
  ReebGraphOptions o;
  o.resolution = cuts.resolution;
  o.cuts = cuts.cuts;
  o.multiresolution = false;
  o.keep_regions = true;
  while (out.passes < opts.max_passes) {
    const ReebGraph g = build_reeb_graph(mesh, out.values, o);
    ++out.passes;
    const Index n = detail::flatten_leaves_once(g.finest(), opts.min_area * g.total_area, out.values);
    out.flattened += n;
    if (n == 0) break;
  }
  return out;
}

}  // namespace descry
