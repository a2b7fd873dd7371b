// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The Spectral Reeb Graph (Mohamed & Ben Hamza, §2.3 and Algorithm 1 steps 1-8): the contour
/// graph of a Morse function at K levels, pruned, with a root and the endpoint features.
///
/// Pipeline (each step is a public function, so a variant is a few lines of glue):
/// 1. values f (phi_2 by default, any MorseFunction otherwise), rescaled to [0, 1];
/// 2. `build_reeb_graph(mesh, f, {.cuts = midpoint_cuts(K), .contours = true})`: every connected
///    iso-contour at c_k = (k + 1/2) / K is a node at its arc-length centroid, edges run through
///    the bands, leaves sit at the extrema (reeb/build_reeb_graph.hpp);
/// 3. `skeleton_from_contour_graph()`: a SkeletonGraph whose edge lengths are the centroid
///    distances and whose edge areas share out each band's area among the edges through it;
/// 4. the root c: the node nearest (Euclidean) to the area-weighted surface centroid, chosen
///    before pruning and protected by it (the paper's "mesh centroid (root node)");
/// 5. `prune_skeleton()` (srg/prune_skeleton.hpp);
/// 6. `compute_endpoint_features()` (srg/endpoint_features.hpp).
///
/// Because the levels are symmetric in [0, 1] (c_{K-1-k} = 1 - c_k), f and -f give the same
/// contours, so the sign of phi_2 does not matter. All outputs are invariant to rigid motion, and
/// the features to uniform scale.
///
/// \code
///   descry::SpectralReebGraph srg = descry::spectral_reeb_graph(mesh, phi2, {.levels = 32});
///   srg.features.w;   // one row (a, dv, dc) per endpoint
/// \endcode

#include <string>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/mesh/check.hpp"
#include "descry/morse/morse_function.hpp"
#include "descry/reeb/build_reeb_graph.hpp"
#include "descry/reeb/reeb_graph.hpp"
#include "descry/srg/endpoint_features.hpp"
#include "descry/srg/prune_skeleton.hpp"
#include "descry/srg/skeleton_graph.hpp"

namespace descry {

/// Options of spectral_reeb_graph().
struct SpectralReebGraphOptions {
  /// K, the number of iso-levels (c_k = (k + 1/2) / K of the function rescaled to [0, 1]).
  /// The paper does not give K; 32 resolves the limbs of a human at any mesh resolution. >= 1.
  Index levels = 32;
  /// Pruning of non-salient nodes; `prune = false` keeps the raw contour graph.
  bool prune = true;
  PruneOptions pruning = {};
};

/// A Spectral Reeb Graph: the pruned skeleton and its endpoint features.
struct SpectralReebGraph {
  /// The pruned skeleton (positions in m, lengths in m, areas in m^2) with its root.
  SkeletonGraph skeleton;
  /// Endpoint features of `skeleton` (one row per endpoint).
  EndpointFeatures features;
  /// Size of the contour graph before pruning.
  Index raw_nodes = 0, raw_edges = 0;
  /// Area-weighted surface centroid, m (what the root is nearest to).
  Vector3 surface_centroid = Vector3::Zero();
};

/// The skeleton of a contour graph: one node per contour-graph node, one edge per contour-graph
/// edge (length = centroid distance). The area of every finest-resolution region (band) is
/// shared equally among the contour-graph edges through it; an isolated region's area goes to
/// its node. No root is set.
/// \param cg the contour graph (ReebGraph::contours).
/// \param finest the finest resolution of the same ReebGraph (for the band areas).
/// \param total_area the surface area, m^2.
/// \throws InvalidArgument if the contour graph names regions `finest` does not have.
inline SkeletonGraph skeleton_from_contour_graph(const ContourGraph& cg, const ReebResolution& finest,
                                                 Scalar total_area) {
  SkeletonGraph g;
  g.total_area = total_area;
  const Index nr = static_cast<Index>(finest.nodes.size());
  std::vector<Index> edges_in_region(static_cast<std::size_t>(nr), 0);
  for (const auto& e : cg.edges) {
    if (e.region < 0 || e.region >= nr)
      throw InvalidArgument("skeleton_from_contour_graph: contour edge runs through unknown region " +
                            std::to_string(e.region));
    ++edges_in_region[static_cast<std::size_t>(e.region)];
  }
  g.nodes.reserve(cg.nodes.size());
  for (Index i = 0; i < static_cast<Index>(cg.nodes.size()); ++i) {
    const auto& c = cg.nodes[static_cast<std::size_t>(i)];
    SkeletonNode n;
    n.position = c.position;
    n.value = c.value;
    n.source = i;
    if (c.kind == ContourNodeKind::isolated && c.region_below >= 0 && c.region_below < nr)
      n.area = finest.nodes[static_cast<std::size_t>(c.region_below)].area;
    g.nodes.push_back(n);
  }
  g.edges.reserve(cg.edges.size());
  for (const auto& e : cg.edges) {
    SkeletonEdge s;
    s.a = e.a;
    s.b = e.b;
    s.length = e.length;
    s.area = finest.nodes[static_cast<std::size_t>(e.region)].area /
             static_cast<Scalar>(edges_in_region[static_cast<std::size_t>(e.region)]);
    g.edges.push_back(s);
  }
  return g;
}

/// Area-weighted centroid of a surface, m. \throws InvalidMeshError for a mesh of zero area.
template <TriangleMesh M>
Vector3 surface_centroid(const M& mesh) {
  Vector3 c = Vector3::Zero();
  Scalar area = 0;
  for (Index f = 0; f < num_faces(mesh); ++f) {
    const auto t = face(mesh, f);
    const Vector3 a = position(mesh, t[0]), b = position(mesh, t[1]), d = position(mesh, t[2]);
    const Scalar w = 0.5 * (b - a).cross(d - a).norm();
    c += w * (a + b + d) / 3.0;
    area += w;
  }
  if (!(area > 0)) throw InvalidMeshError("surface_centroid: the mesh has zero area");
  return c / area;
}

/// The Spectral Reeb Graph of per-vertex values `values` (phi_2, or any other function).
/// \param mesh a connected, edge-manifold TriangleMesh, metres.
/// \param values one finite value per vertex; only their order and relative spacing matter (they
///        are rescaled to [0, 1]), so f, -f, a f + b give the same graph.
/// \throws InvalidMeshError for an empty, invalid or non-manifold mesh (as build_reeb_graph) or a
///         mesh with several connected components (the SRG of each component must be built
///         separately); InvalidArgument for values of the wrong size or not finite, a constant
///         field, or levels < 1.
template <TriangleMesh M>
SpectralReebGraph spectral_reeb_graph(const M& mesh, const VertexField& values,
                                      const SpectralReebGraphOptions& opts = {}) {
  if (opts.levels < 1) throw InvalidArgument("spectral_reeb_graph: levels must be >= 1");
  check_mesh(mesh, "spectral_reeb_graph");
  check_nonempty(mesh, "spectral_reeb_graph");
  check_vertex_field(values, num_vertices(mesh), "spectral_reeb_graph");
  if (!(values.maxCoeff() > values.minCoeff()))
    throw InvalidArgument("spectral_reeb_graph: the function is constant, it has no level sets");
  ReebGraphOptions ro;
  ro.cuts = midpoint_cuts(opts.levels);
  ro.multiresolution = false;
  ro.contours = true;
  ro.keep_regions = false;
  const ReebGraph G = build_reeb_graph(mesh, normalize_to_unit_range(values), ro);
  if (G.surface_components != 1)
    throw InvalidMeshError("spectral_reeb_graph: the mesh has " + std::to_string(G.surface_components) +
                           " connected components; the Spectral Reeb Graph needs a connected surface "
                           "(keep the largest component, or build one graph per component)");
  SpectralReebGraph out;
  SkeletonGraph raw = skeleton_from_contour_graph(G.contours, G.finest(), G.total_area);
  out.raw_nodes = raw.num_nodes();
  out.raw_edges = raw.num_edges();
  out.surface_centroid = surface_centroid(mesh);
  raw.root = nearest_skeleton_node(raw, out.surface_centroid);
  out.skeleton = opts.prune ? prune_skeleton(raw, opts.pruning) : raw;
  out.features = compute_endpoint_features(out.skeleton);
  return out;
}

/// The Spectral Reeb Graph of any Morse function (e.g. IntegralGeodesic for an SRG built from
/// mu): `spectral_reeb_graph(mesh, f.values(mesh), opts)`. \throws as the overload above, and
/// whatever `f.values` throws.
template <TriangleMesh M, class F>
  requires MorseFunction<F, M>
SpectralReebGraph spectral_reeb_graph(const M& mesh, const F& function, const SpectralReebGraphOptions& opts = {}) {
  return spectral_reeb_graph(mesh, VertexField(function.values(mesh)), opts);
}

}  // namespace descry
