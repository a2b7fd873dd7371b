// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The attributed multi-resolution Reeb graph: the topology of a multi-resolution ReebGraph
/// (intervals, parent/child links, neighbours in the adjacent intervals, Tung and Schmitt's
/// topological counts) plus one normalised value per attribute per node. It owns all its data
/// (no reference to the mesh), so it is the aMRG descriptor's Value and can be serialised.
///
/// Normalisation: for every attribute and resolution, the raw values are divided by the sum
/// of their masses over the nodes of that resolution (node_attribute.hpp), which then sums to 1;
/// the raw total is kept in `AmrgResolution::attribute_totals` (0 means the attribute is
/// absent there, e.g. the volume of a flat open sheet, and the matcher ignores it).
///
/// \code
///   descry::ReebGraph g = descry::build_reeb_graph(mesh, mu, {.resolution = 3});
///   descry::MrgContext ctx(mesh, mu, g);
///   descry::AttributedMrg amrg = descry::attribute_mrg(ctx, descry::tung_attributes());
/// \endcode

#include <algorithm>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "descry/amrg/node_attribute.hpp"
#include "descry/core/binary_io.hpp"
#include "descry/core/error.hpp"
#include "descry/mesh/eigen_mesh.hpp"
#include "descry/reeb/build_reeb_graph.hpp"
#include "descry/reeb/reeb_graph.hpp"

namespace descry {

/// One node of an attributed MRG.
struct AmrgNode {
  /// Interval index within the resolution (the mu range [bounds[i], bounds[i+1]]).
  Index interval = 0;
  /// Parent node in the next coarser resolution, -1 at r = 0.
  Index parent = -1;
  /// Children in the next finer resolution.
  std::vector<Index> children;
  /// Distinct neighbour nodes in the interval above / below (same resolution), ascending.
  std::vector<Index> up, down;
  /// Tung and Schmitt's end-node counts: the number of distinct nodes reachable by strictly
  /// ascending (descending) paths that have no neighbour above (below); 0 if the node itself
  /// has none.
  Index up_end_nodes = 0, down_end_nodes = 0;
  /// Normalised attribute values, one vector per attribute (AttributedMrg::attribute_names).
  std::vector<std::vector<double>> attributes;
};

/// One resolution of an attributed MRG.
struct AmrgResolution {
  Index num_intervals = 0;
  std::vector<AmrgNode> nodes;
  /// Raw (un-normalised) sum of masses per attribute; 0: the attribute is absent.
  std::vector<double> attribute_totals;
};

/// An attributed multi-resolution Reeb graph.
struct AttributedMrg {
  /// Attribute names, in AttributeSet order.
  std::vector<std::string> attribute_names;
  /// resolutions[r], r = 0 (coarsest) .. R.
  std::vector<AmrgResolution> resolutions;

  Index num_resolutions() const { return static_cast<Index>(resolutions.size()); }
};

/// The graph in a BinaryWriter (core/binary_io.hpp), as AmrgDescriptor stores it and as a
/// composed descriptor's derived serialisation does (core/value_io.hpp).
inline void write_value(BinaryWriter& w, const AttributedMrg& v) {
  w.put<std::uint64_t>(v.attribute_names.size());
  for (const auto& n : v.attribute_names) w.put_string(n);
  w.put<std::uint64_t>(v.resolutions.size());
  for (const auto& r : v.resolutions) {
    w.put<std::int32_t>(r.num_intervals);
    w.put_vector(r.attribute_totals);
    w.put<std::uint64_t>(r.nodes.size());
    for (const auto& n : r.nodes) {
      w.put<std::int32_t>(n.interval);
      w.put<std::int32_t>(n.parent);
      w.put_vector(n.children);
      w.put_vector(n.up);
      w.put_vector(n.down);
      w.put<std::int32_t>(n.up_end_nodes);
      w.put<std::int32_t>(n.down_end_nodes);
      for (const auto& a : n.attributes) w.put_vector(a);
    }
  }
}

/// The inverse of write_value, with structural checks (every index points into the right
/// resolution). Counts are bounded and nodes appended as they are read.
/// \throws IoError (through `rd`) on a truncated or inconsistent stream.
inline void read_value(BinaryReader& rd, AttributedMrg& v) {
  v = {};
  v.attribute_names.resize(rd.count(1024));
  for (auto& n : v.attribute_names) n = rd.get_string();
  v.resolutions.resize(rd.count(32));
  for (auto& r : v.resolutions) {
    r.num_intervals = rd.get<std::int32_t>();
    r.attribute_totals = rd.get_vector<double>(v.attribute_names.size());
    if (r.attribute_totals.size() != v.attribute_names.size())
      rd.fail("attribute totals do not match the names");
    // Nodes are appended as they are read (a forged count must not allocate them up front).
    const std::size_t num_nodes = rd.count(std::uint64_t{1} << 26);
    for (std::size_t i = 0; i < num_nodes; ++i) {
      auto& n = r.nodes.emplace_back();
      n.interval = rd.get<std::int32_t>();
      n.parent = rd.get<std::int32_t>();
      n.children = rd.get_vector<Index>(std::uint64_t{1} << 26);
      n.up = rd.get_vector<Index>(std::uint64_t{1} << 26);
      n.down = rd.get_vector<Index>(std::uint64_t{1} << 26);
      n.up_end_nodes = rd.get<std::int32_t>();
      n.down_end_nodes = rd.get<std::int32_t>();
      n.attributes.resize(v.attribute_names.size());
      for (auto& a : n.attributes) a = rd.get_vector<double>(1 << 20);
    }
  }
  // Structural checks: every index must point into the right resolution.
  for (std::size_t r = 0; r < v.resolutions.size(); ++r) {
    const auto& nodes = v.resolutions[r].nodes;
    const auto in = [](Index i, std::size_t n) { return i >= 0 && static_cast<std::size_t>(i) < n; };
    for (const auto& n : nodes) {
      if (r > 0 && !in(n.parent, v.resolutions[r - 1].nodes.size())) rd.fail("parent index out of range");
      for (Index c : n.children)
        if (r + 1 >= v.resolutions.size() || !in(c, v.resolutions[r + 1].nodes.size()))
          rd.fail("child index out of range");
      for (Index u : n.up)
        if (!in(u, nodes.size())) rd.fail("neighbour index out of range");
      for (Index u : n.down)
        if (!in(u, nodes.size())) rd.fail("neighbour index out of range");
    }
  }
}

namespace detail {
// Distinct nodes reachable from n by strictly monotone paths (up = true: ascending) that have
// no neighbour further in that direction.
inline Index amrg_end_nodes(const std::vector<AmrgNode>& nodes, Index n, bool up) {
  const auto& first = up ? nodes[static_cast<std::size_t>(n)].up : nodes[static_cast<std::size_t>(n)].down;
  if (first.empty()) return 0;
  std::vector<char> seen(nodes.size(), 0);
  std::vector<Index> stack(first.begin(), first.end());
  for (Index s : stack) seen[static_cast<std::size_t>(s)] = 1;
  Index ends = 0;
  while (!stack.empty()) {
    const Index x = stack.back();
    stack.pop_back();
    const auto& next = up ? nodes[static_cast<std::size_t>(x)].up : nodes[static_cast<std::size_t>(x)].down;
    if (next.empty()) ++ends;
    for (Index y : next)
      if (!seen[static_cast<std::size_t>(y)]) {
        seen[static_cast<std::size_t>(y)] = 1;
        stack.push_back(y);
      }
  }
  return ends;
}
}  // namespace detail

/// Topology of an attributed MRG from a ReebGraph, without attribute values.
inline AttributedMrg mrg_topology(const ReebGraph& g) {
  AttributedMrg out;
  out.resolutions.resize(g.resolutions.size());
  for (std::size_t r = 0; r < g.resolutions.size(); ++r) {
    const ReebResolution& res = g.resolutions[r];
    AmrgResolution& ar = out.resolutions[r];
    ar.num_intervals = res.num_intervals();
    ar.nodes.resize(res.nodes.size());
    for (std::size_t i = 0; i < res.nodes.size(); ++i) {
      const ReebNode& n = res.nodes[i];
      AmrgNode& a = ar.nodes[i];
      a.interval = n.interval;
      a.parent = n.parent;
      a.children = n.children;
      std::set<Index> up, down;
      for (Index e : n.edges_up) up.insert(res.edges[static_cast<std::size_t>(e)].upper);
      for (Index e : n.edges_down) down.insert(res.edges[static_cast<std::size_t>(e)].lower);
      a.up.assign(up.begin(), up.end());
      a.down.assign(down.begin(), down.end());
    }
    for (std::size_t i = 0; i < ar.nodes.size(); ++i) {
      ar.nodes[i].up_end_nodes = detail::amrg_end_nodes(ar.nodes, static_cast<Index>(i), true);
      ar.nodes[i].down_end_nodes = detail::amrg_end_nodes(ar.nodes, static_cast<Index>(i), false);
    }
  }
  return out;
}

/// Computes every attribute of `set` on every node of the context's graph and normalises them.
/// \throws InvalidArgument if an attribute returns a non-finite value or a negative mass, or
///         values of different lengths on different nodes; whatever an attribute throws.
inline AttributedMrg attribute_mrg(const MrgContext& ctx, const AttributeSet& set) {
  AttributedMrg out = mrg_topology(ctx.graph());
  for (const auto& e : set.entries()) out.attribute_names.push_back(e.name);
  const std::size_t na = set.size();
  for (std::size_t r = 0; r < out.resolutions.size(); ++r) {
    AmrgResolution& ar = out.resolutions[r];
    ar.attribute_totals.assign(na, 0.0);
    const auto& nodes = ctx.graph().resolutions[r].nodes;
    for (std::size_t i = 0; i < ar.nodes.size(); ++i) {
      MrgNodeView v{static_cast<Index>(r), static_cast<Index>(i), &nodes[i]};
      ar.nodes[i].attributes.resize(na);
      for (std::size_t k = 0; k < na; ++k) {
        const auto& ent = set.entries()[k];
        std::vector<double> x = ent.compute(ctx, v);
        for (double c : x)
          if (!std::isfinite(c))
            throw InvalidArgument("attribute_mrg: attribute '" + ent.name + "' is not finite");
        if (i > 0 && x.size() != ar.nodes[0].attributes[k].size())
          throw InvalidArgument("attribute_mrg: attribute '" + ent.name + "' changes length between nodes");
        const double m = ent.mass(x);
        if (!(m >= 0))
          throw InvalidArgument("attribute_mrg: attribute '" + ent.name + "' has a negative mass");
        ar.attribute_totals[k] += m;
        ar.nodes[i].attributes[k] = std::move(x);
      }
    }
    for (std::size_t k = 0; k < na; ++k) {
      const double t = ar.attribute_totals[k];
      if (!(t > 0)) continue;
      for (auto& n : ar.nodes)
        for (double& c : n.attributes[k]) c /= t;
    }
  }
  return out;
}

/// The attributed MRG of per-vertex values `values`, cut at `cuts` (finest cuts, strictly
/// increasing; empty = the 2^R uniform cuts of [0, 1], for values normalised to [0, 1] such as
/// mu_N or normalize_to_unit_range). The coarser resolutions merge intervals pairwise. Any
/// TriangleMesh (copied to an EigenMesh once).
/// \throws InvalidArgument for R outside [0, 10] or bad cuts; as build_reeb_graph, MrgContext
///         and attribute_mrg.
template <TriangleMesh M>
AttributedMrg build_amrg(const M& mesh, const VertexField& values, Index resolution, const AttributeSet& set,
                         const MrgContextOptions& context = {}, std::vector<Scalar> cuts = {}) {
  if (resolution < 0 || resolution > 10) throw InvalidArgument("build_amrg: resolution must lie in [0, 10]");
  const EigenMesh& m = to_eigen_mesh(mesh);
  ReebGraphOptions ro;
  ro.resolution = resolution;
  ro.cuts = std::move(cuts);
  ro.multiresolution = true;
  ro.keep_regions = true;
  const ReebGraph g = build_reeb_graph(m, values, ro);
  const MrgContext ctx(m, values, g, context);
  return attribute_mrg(ctx, set);
}

}  // namespace descry
