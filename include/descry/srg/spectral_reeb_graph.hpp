// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The Spectral Reeb Graph (Mohamed & Ben Hamza, §2.3 and Algorithm 1 steps 1-8): the contour
/// graph of a Morse function at K levels, pruned, with a root and the endpoint features.
///
/// Pipeline (each step is a public function, so a variant is a few lines of glue):
/// 1. values f (phi_2 by default, fiedler_vector(); any MorseFunction or field otherwise),
///    rescaled to [0, 1];
/// 2. `build_reeb_graph(mesh, f, {.cuts = midpoint_cuts(K), .contours = true})`: every connected
///    iso-contour at c_k = (k + 1/2) / K is a node at its arc-length centroid, edges run through
///    the bands, leaves sit at the extrema (reeb/build_reeb_graph.hpp);
/// 3. `skeleton_from_reeb_graph()`: a SkeletonGraph whose edge lengths are the centroid
///    distances and whose edge areas share out each band's area among the edges through it,
///    plus a leaf at every local extremum of f the K levels miss;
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

#include <algorithm>
#include <string>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/mesh/adjacency.hpp"
#include "descry/mesh/check.hpp"
#include "descry/mesh/measures.hpp"
#include "descry/morse/morse_function.hpp"
#include "descry/morse/vertex_order.hpp"
#include "descry/reeb/build_reeb_graph.hpp"
#include "descry/reeb/reeb_graph.hpp"
#include "descry/spectral/laplace_beltrami_eigs.hpp"
#include "descry/srg/endpoint_features.hpp"
#include "descry/srg/prune_skeleton.hpp"
#include "descry/srg/skeleton_graph.hpp"

namespace descry {

/// Readings of the relative endpoint area a_i of eq. 5 (docs/algorithms.md, "Spectral Reeb graph
/// readings").
enum class EndpointAreaReading {
  /// The area of the endpoint's whole terminal branch (node_area(), srg/skeleton_graph.hpp). Default.
  branch,
  /// The paper's words: the area of the mesh triangles around the endpoint, i.e. of the faces
  /// incident to the mesh vertex nearest the endpoint node (leaves sit exactly at their extremum
  /// vertex). Depends on the mesh resolution, not only on the shape.
  triangles,
};

inline std::string to_string(EndpointAreaReading r) {
  return r == EndpointAreaReading::branch ? "branch" : "triangles";
}

/// Options of spectral_reeb_graph().
struct SpectralReebGraphOptions {
  /// K, the number of iso-levels (c_k = (k + 1/2) / K of the function rescaled to [0, 1]).
  /// The paper does not give K; 32 resolves the limbs of a human at any mesh resolution. >= 1.
  Index levels = 32;
  /// Pruning of non-salient nodes; `prune = false` keeps the raw contour graph.
  bool prune = true;
  PruneOptions pruning = {};
  /// Also give a leaf to every local extremum vertex of f that the contour graph does not show
  /// (see skeleton_from_reeb_graph): a protrusion whose range of f is smaller than the level
  /// spacing 1/K (typically a limb near the nodal set of phi_2) is then not lost.
  bool interior_extrema = true;
  /// Eigensolver settings for phi_2 (used by the overload without values). The multiplicity
  /// verification passes are off by default: phi_2 of a repeated lambda_2 is any function of
  /// its eigenspace anyway, and the passes would double the cost.
  LaplaceBeltramiOptions eigen = {.verify_multiplicity = false};
  /// Which area a_i stands for (column 0 of the endpoint features).
  EndpointAreaReading endpoint_area = EndpointAreaReading::branch;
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

/// The skeleton of a Reeb graph built with `.contours = true` and `keep_regions = true`:
/// skeleton_from_contour_graph(), plus (if `interior_extrema`) one leaf per strict local
/// extremum vertex of f (under the symbolic perturbation: all neighbours above, or all below)
/// that is not already the builder's leaf of its region. Such an extremum lies in a band region
/// R that the levels cross only elsewhere; its leaf sits at the vertex and joins the nearest
/// (Euclidean) skeleton node standing for R (a contour bounding R, or R's leaf or junction).
/// R's area is then split by nearest node: each face of R goes to the closest of R's nodes and
/// extra leaves (by face centroid), the leaves' shares (scaled so R's total is kept) become
/// their edge areas and the rest is shared equally by R's contour-graph edges. Spurious extrema
/// give short or small branches, which pruning removes.
/// \throws InvalidArgument if the graph lacks its contour graph or regions, or `values` does
///         not match the mesh.
template <TriangleMesh M>
SkeletonGraph skeleton_from_reeb_graph(const M& mesh, const VertexField& values, const ReebGraph& G,
                                       bool interior_extrema = true) {
  check_vertex_field(values, num_vertices(mesh), "skeleton_from_reeb_graph");
  const ContourGraph& cg = G.contours;
  const ReebResolution& fin = G.finest();
  SkeletonGraph g = skeleton_from_contour_graph(cg, fin, G.total_area);
  if (!interior_extrema) return g;
  const Index nv = num_vertices(mesh), nr = static_cast<Index>(fin.nodes.size());
  std::vector<Index> region_of(static_cast<std::size_t>(nv), -1);
  for (Index r = 0; r < nr; ++r)
    for (Index v : fin.nodes[static_cast<std::size_t>(r)].vertices)
      region_of[static_cast<std::size_t>(v)] = r;
  if (nr > 0 && fin.nodes[0].vertices.empty() && fin.nodes[0].faces.empty())
    throw InvalidArgument("skeleton_from_reeb_graph: the Reeb graph was built without its regions");
  // Skeleton nodes standing for each region, and the builder's leaf vertices.
  std::vector<std::vector<Index>> region_nodes(static_cast<std::size_t>(nr));
  std::vector<char> is_leaf_vertex(static_cast<std::size_t>(nv), 0);
  for (Index i = 0; i < static_cast<Index>(cg.nodes.size()); ++i) {
    const ContourNode& c = cg.nodes[static_cast<std::size_t>(i)];
    for (Index r : {c.region_below, c.region_above})
      if (r >= 0 && r < nr &&
          (region_nodes[static_cast<std::size_t>(r)].empty() ||
           region_nodes[static_cast<std::size_t>(r)].back() != i))
        region_nodes[static_cast<std::size_t>(r)].push_back(i);
    if (c.vertex >= 0 && c.vertex < nv) is_leaf_vertex[static_cast<std::size_t>(c.vertex)] = 1;
  }
  const MeshAdjacency A = build_adjacency(mesh);
  std::vector<std::vector<Index>> extra(static_cast<std::size_t>(nr));  // new skeleton node ids per region
  for (Index v = 0; v < nv; ++v) {
    const auto nb = A.neighbors(v);
    const Index r = region_of[static_cast<std::size_t>(v)];
    if (nb.empty() || is_leaf_vertex[static_cast<std::size_t>(v)] || r < 0) continue;
    bool all_below = true, all_above = true;
    for (Index u : nb) {
      if (vertex_below(values, v, u))
        all_below = false;
      else
        all_above = false;
    }
    if (!all_below && !all_above) continue;
    const auto& cand = region_nodes[static_cast<std::size_t>(r)];
    if (cand.empty()) continue;
    const Vector3 p = position(mesh, v);
    Index best = cand[0];
    for (Index c : cand)
      if ((g.nodes[static_cast<std::size_t>(c)].position - p).squaredNorm() <
          (g.nodes[static_cast<std::size_t>(best)].position - p).squaredNorm())
        best = c;
    SkeletonNode n;
    n.position = p;
    n.value = values[v];
    n.source = -1;
    g.nodes.push_back(n);
    const Index id = g.num_nodes() - 1;
    SkeletonEdge e;
    e.a = best;
    e.b = id;
    e.length = (g.nodes[static_cast<std::size_t>(best)].position - p).norm();
    g.edges.push_back(e);
    extra[static_cast<std::size_t>(r)].push_back(id);
  }
  // Re-split the area of regions that received extra leaves.
  std::vector<Index> edge_of_leaf(g.nodes.size(), -1);
  for (Index i = 0; i < g.num_edges(); ++i)
    if (g.edges[static_cast<std::size_t>(i)].b >= static_cast<Index>(cg.nodes.size()))
      edge_of_leaf[static_cast<std::size_t>(g.edges[static_cast<std::size_t>(i)].b)] = i;
  for (Index r = 0; r < nr; ++r) {
    const auto& ex = extra[static_cast<std::size_t>(r)];
    if (ex.empty()) continue;
    std::vector<Index> targets = region_nodes[static_cast<std::size_t>(r)];
    targets.insert(targets.end(), ex.begin(), ex.end());
    std::vector<Scalar> share(targets.size(), 0.0);
    Scalar sum = 0;
    for (Index f : fin.nodes[static_cast<std::size_t>(r)].faces) {
      const auto t = face(mesh, f);
      const Vector3 a = position(mesh, t[0]), b = position(mesh, t[1]), c = position(mesh, t[2]);
      const Vector3 mid = (a + b + c) / 3.0;
      const Scalar w = 0.5 * (b - a).cross(c - a).norm();
      std::size_t best = 0;
      for (std::size_t k = 1; k < targets.size(); ++k)
        if ((g.nodes[static_cast<std::size_t>(targets[k])].position - mid).squaredNorm() <
            (g.nodes[static_cast<std::size_t>(targets[best])].position - mid).squaredNorm())
          best = k;
      share[best] += w;
      sum += w;
    }
    if (!(sum > 0)) continue;
    const Scalar region_area = fin.nodes[static_cast<std::size_t>(r)].area;
    Scalar to_leaves = 0;
    for (std::size_t k = region_nodes[static_cast<std::size_t>(r)].size(); k < targets.size(); ++k) {
      const Scalar a = share[k] / sum * region_area;
      g.edges[static_cast<std::size_t>(edge_of_leaf[static_cast<std::size_t>(targets[k])])].area = a;
      to_leaves += a;
    }
    // The contour-graph edges through r keep the rest, in equal parts as before.
    std::vector<Index> band_edges;
    for (Index i = 0; i < static_cast<Index>(cg.edges.size()); ++i)
      if (cg.edges[static_cast<std::size_t>(i)].region == r) band_edges.push_back(i);
    const Scalar rest = std::max(Scalar{0}, region_area - to_leaves);
    if (band_edges.empty()) {
      for (Index c : region_nodes[static_cast<std::size_t>(r)])
        if (cg.nodes[static_cast<std::size_t>(c)].kind == ContourNodeKind::isolated)
          g.nodes[static_cast<std::size_t>(c)].area = rest;
    } else {
      for (Index i : band_edges)
        g.edges[static_cast<std::size_t>(i)].area = rest / static_cast<Scalar>(band_edges.size());
    }
  }
  return g;
}

/// Replaces a_i (column 0 of `f.w`) by the `triangles` reading: the area of the faces incident
/// to the mesh vertex nearest each endpoint of `g`, divided by g.total_area.
/// Cost O(F + V * #endpoints). \pre f holds the endpoint features of g, g.total_area > 0.
template <TriangleMesh M>
void apply_triangle_endpoint_areas(const M& mesh, const SkeletonGraph& g, EndpointFeatures& f) {
  const Index nv = num_vertices(mesh);
  std::vector<Scalar> ring(static_cast<std::size_t>(nv), 0.0);
  for (Index t = 0; t < num_faces(mesh); ++t) {
    const auto v = face(mesh, t);
    const Vector3 a = position(mesh, v[0]), b = position(mesh, v[1]), c = position(mesh, v[2]);
    const Scalar w = 0.5 * (b - a).cross(c - a).norm();
    for (Index k : v) ring[static_cast<std::size_t>(k)] += w;
  }
  for (Index i = 0; i < f.size(); ++i) {
    const Vector3 p = g.nodes[static_cast<std::size_t>(f.endpoints[static_cast<std::size_t>(i)])].position;
    Index best = 0;
    Scalar best_d = infinity;
    for (Index v = 0; v < nv; ++v) {
      const Scalar d = (Vector3(position(mesh, v)) - p).squaredNorm();
      if (d < best_d) best_d = d, best = v;
    }
    f.w(i, 0) = ring[static_cast<std::size_t>(best)] / g.total_area;
  }
}

/// The Spectral Reeb Graph of per-vertex values `values` (phi_2, or any other function).
/// \param mesh a connected, edge-manifold TriangleMesh, metres.
/// \param values one finite value per vertex; only their order and relative spacing matter (they
///        are rescaled to [0, 1]), so f, -f, a f + b give the same graph.
/// \throws InvalidMeshError for an empty, invalid or non-manifold mesh (as build_reeb_graph) or a
///         mesh with several connected components (the SRG of each component must be built
///         separately); InvalidArgument for values of the wrong size or not finite, a constant
///         field, levels < 1, or `cuts` not strictly increasing.
/// \param cuts the level values in [0, 1] of the rescaled function; empty (the default) = the K
///        midpoints (k + 1/2) / K of `opts.levels` (a cut policy's cuts, reeb/cut_policy.hpp).
template <TriangleMesh M>
SpectralReebGraph spectral_reeb_graph(const M& mesh, const VertexField& values,
                                      const SpectralReebGraphOptions& opts = {},
                                      std::vector<Scalar> cuts = {}) {
  if (opts.levels < 1) throw InvalidArgument("spectral_reeb_graph: levels must be >= 1");
  check_mesh(mesh, "spectral_reeb_graph");
  check_nonempty(mesh, "spectral_reeb_graph");
  check_vertex_field(values, num_vertices(mesh), "spectral_reeb_graph");
  if (!(values.maxCoeff() > values.minCoeff()))
    throw InvalidArgument("spectral_reeb_graph: the function is constant, it has no level sets");
  ReebGraphOptions ro;
  ro.cuts = cuts.empty() ? midpoint_cuts(opts.levels) : std::move(cuts);
  ro.multiresolution = false;
  ro.contours = true;
  ro.keep_regions = opts.interior_extrema;
  const VertexField f = normalize_to_unit_range(values);
  const ReebGraph G = build_reeb_graph(mesh, f, ro);
  if (G.surface_components != 1)
    throw InvalidMeshError("spectral_reeb_graph: the mesh has " + std::to_string(G.surface_components) +
                           " connected components; the Spectral Reeb Graph needs a connected surface "
                           "(keep the largest component, or build one graph per component)");
  SpectralReebGraph out;
  SkeletonGraph raw = skeleton_from_reeb_graph(mesh, f, G, opts.interior_extrema);
  out.raw_nodes = raw.num_nodes();
  out.raw_edges = raw.num_edges();
  out.surface_centroid = surface_centroid(mesh);
  raw.root = nearest_skeleton_node(raw, out.surface_centroid);
  out.skeleton = opts.prune ? prune_skeleton(raw, opts.pruning) : raw;
  out.features = compute_endpoint_features(out.skeleton);
  if (opts.endpoint_area == EndpointAreaReading::triangles)
    apply_triangle_endpoint_areas(mesh, out.skeleton, out.features);
  return out;
}

/// The Spectral Reeb Graph of any Morse function (e.g. IntegralGeodesic for an SRG built from
/// mu): `spectral_reeb_graph(mesh, f.values(mesh), opts)`. \throws as the overload above, and
/// whatever `f.values` throws.
template <TriangleMesh M, class F>
requires MorseFunction<F, M> SpectralReebGraph
spectral_reeb_graph(const M& mesh, const F& function, const SpectralReebGraphOptions& opts = {}) {
  return spectral_reeb_graph(mesh, VertexField(function.values(mesh)), opts);
}

/// The Spectral Reeb Graph proper: of phi_2, the Fiedler vector of the cotangent
/// Laplace-Beltrami operator (spectral/laplace_beltrami_eigs.hpp, settings `opts.eigen`).
/// \throws InvalidMeshError for a mesh with several components (fiedler_vector says so), and as
///         fiedler_vector and the overload with values.
template <TriangleMesh M>
SpectralReebGraph spectral_reeb_graph(const M& mesh, const SpectralReebGraphOptions& opts = {}) {
  check_mesh(mesh, "spectral_reeb_graph");
  check_nonempty(mesh, "spectral_reeb_graph");
  return spectral_reeb_graph(mesh, fiedler_vector(mesh, opts.eigen), opts);
}

}  // namespace descry
