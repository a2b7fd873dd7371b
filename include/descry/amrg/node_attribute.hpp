// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Node attributes of the augmented multi-resolution Reeb graph (aMRG) as policies.
///
/// **The `NodeAttribute` concept.** An attribute computes a vector of doubles for every node of
/// every resolution of a multi-resolution Reeb graph and compares two such vectors:
///
/// | expression              | meaning |
/// |-------------------------|---------|
/// | `a.name()`              | short lowercase name ("area", "cord-length") |
/// | `a.compute(ctx, node)`  | `std::vector<double>`: the raw value of one node (`MrgNodeView`) |
/// | `a.mass(x)`             | >= 0: the self-similarity of a value, `similarity(x, x)` |
/// | `a.similarity(x, y)`    | in [0, min(mass(x), mass(y))]: how much of the two values agree |
///
/// Values must be *extensive*: scaling a value by c > 0 scales its mass and its similarities by
/// c, and the value of a union of disjoint regions is (close to) the sum of their values. The
/// aMRG then normalises every attribute per resolution, x <- x / sum_nodes mass(x), so the
/// masses of one resolution sum to 1 and a graph matched node-for-node with itself scores
/// exactly 1 (docs/algorithms.md, "Multiresolution Reeb graph"). Hilaga's a and l are scalars
/// with similarity min(x, y); histograms store area-weighted counts (mass = area) and compare as
/// min(mass) * (1 - d(x / |x|, y / |y|)) with a distance d in [0, 1] (`histogram_similarity`).
///
/// **The context** (`MrgContext`) holds what most attributes need, computed once per mesh: the
/// clipped pieces of every finest-resolution node (a coarse node's region is the union of its
/// finest descendants' pieces, which tile it exactly), per-vertex curvature, the surface
/// centroid, principal axes with their variances and third moments, and a length scale. A user attribute
/// needing more keeps it in its own members.
///
/// **Erasure.** `AttributeSet` stores any mix of NodeAttribute models with their weights behind
/// std::function, so an aMRG value, its serialisation and the matcher need no template
/// parameters; examples/amrg_custom_attribute adds a user's attribute in a few lines.

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <concepts>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "descry/amrg/shape_index.hpp"
#include "descry/core/error.hpp"
#include "descry/mesh/eigen_mesh.hpp"
#include "descry/mesh/measures.hpp"
#include "descry/morse/morse_function.hpp"
#include "descry/morse/vertex_order.hpp"
#include "descry/reeb/build_reeb_graph.hpp"
#include "descry/reeb/reeb_graph.hpp"

namespace descry {

/// One clipped piece of a finest-resolution region: face `face` cut to the node's interval.
struct MrgPiece {
  Index face = -1;
  ClippedPiece polygon;
  Scalar area = 0;  ///< m^2
};

/// Options of the shared precomputation.
struct MrgContextOptions {
  CurvatureOptions curvature = {};
};

/// Shared, read-only data for attribute computation over one mesh and its Reeb graph.
/// Holds references: `mesh`, `values` and `graph` must outlive the context.
class MrgContext {
 public:
  /// \param mesh the mesh the graph was built on, metres.
  /// \param values the Morse function values the graph was built from.
  /// \param graph a multi-resolution graph built with keep_regions = true.
  /// \throws InvalidArgument if the graph has no resolution, lacks its regions, or `values`
  ///         does not match the mesh; InvalidMeshError as vertex_curvatures.
  MrgContext(const EigenMesh& mesh, const VertexField& values, const ReebGraph& graph,
             const MrgContextOptions& opts = {})
      : mesh_(mesh), values_(values), graph_(graph) {
    check_vertex_field(values, num_vertices(mesh), "MrgContext");
    if (graph.resolutions.empty()) throw InvalidArgument("MrgContext: the Reeb graph has no resolution");
    const ReebResolution& fin = graph.finest();
    for (const auto& n : fin.nodes)
      if (n.faces.empty() && n.area > 0)
        throw InvalidArgument(
            "MrgContext: the Reeb graph was built without its regions (keep_regions = false)");
    // Pieces of every finest node, clipped with the builder's rules (vertex_order.hpp).
    const Index nv = num_vertices(mesh);
    std::vector<Index> vint(static_cast<std::size_t>(nv));
    for (Index v = 0; v < nv; ++v) vint[v] = interval_of(values[v], fin.cuts);
    P_.resize(static_cast<std::size_t>(nv));
    for (Index v = 0; v < nv; ++v) P_[v] = mesh.V.row(v).transpose();
    pieces_.resize(fin.nodes.size());
    for (std::size_t i = 0; i < fin.nodes.size(); ++i) {
      const ReebNode& n = fin.nodes[i];
      pieces_[i].reserve(n.faces.size());
      for (Index f : n.faces) {
        MrgPiece p;
        p.face = f;
        p.polygon = detail::reeb_clip(P_, values, vint, fin.cuts, face(mesh, f), n.interval);
        p.area = p.polygon.area();
        pieces_[i].push_back(p);
      }
    }
    // Finest descendants of every node, coarse to fine.
    const Index R = graph.num_resolutions();
    descendants_.resize(static_cast<std::size_t>(R));
    descendants_[R - 1].resize(fin.nodes.size());
    for (std::size_t i = 0; i < fin.nodes.size(); ++i) descendants_[R - 1][i] = {static_cast<Index>(i)};
    for (Index r = R - 2; r >= 0; --r) {
      const auto& nodes = graph.resolutions[r].nodes;
      descendants_[r].resize(nodes.size());
      for (std::size_t i = 0; i < nodes.size(); ++i)
        for (Index c : nodes[i].children) {
          const auto& d = descendants_[r + 1][static_cast<std::size_t>(c)];
          descendants_[r][i].insert(descendants_[r][i].end(), d.begin(), d.end());
        }
    }
    // Global frame: surface centroid, area-weighted covariance, radius.
    const SurfaceMoments moments = surface_moments(mesh);
    const Scalar A = moments.area;
    if (!(A > 0)) throw InvalidMeshError("MrgContext: the mesh has zero area");
    centroid_ = moments.centroid;
    Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
    for (Index f = 0; f < num_faces(mesh); ++f) {
      const auto t = face(mesh, f);
      const Scalar a = 0.5 * (P_[t[1]] - P_[t[0]]).cross(P_[t[2]] - P_[t[0]]).norm();
      for (int k = 0; k < 3; ++k) {
        const Vector3 d = P_[t[k]] - centroid_;
        C += (a / 3.0) * d * d.transpose();
      }
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
    axes_ = es.eigenvectors().rowwise().reverse();  // columns: largest variance first
    variances_ = es.eigenvalues().reverse().cwiseMax(0.0) / A;
    // Third moments along the axes (same corner lumping), for sign conventions of the frame.
    for (Index f = 0; f < num_faces(mesh); ++f) {
      const auto t = face(mesh, f);
      const Scalar a = 0.5 * (P_[t[1]] - P_[t[0]]).cross(P_[t[2]] - P_[t[0]]).norm();
      for (int k = 0; k < 3; ++k) {
        const Vector3 x = axes_.transpose() * (P_[t[k]] - centroid_);
        third_moments_ += (a / (3.0 * A)) * x.cwiseProduct(x).cwiseProduct(x);
      }
    }
    radius_ = 0;
    for (const auto& p : P_) radius_ = std::max(radius_, (p - centroid_).norm());
    curv_ = vertex_curvatures(mesh, opts.curvature);
    area_ = A;
  }

  /// The same over any other TriangleMesh model: the context keeps an EigenMesh copy of it (so
  /// attributes see one mesh type), O(V + F).
  template <TriangleMesh M>
  requires(!std::same_as<M, EigenMesh>) MrgContext(const M& mesh, const VertexField& values,
                                                   const ReebGraph& graph, const MrgContextOptions& opts = {})
      : MrgContext(std::make_shared<const EigenMesh>(to_eigen_mesh(mesh)), values, graph, opts) {}

  const EigenMesh& mesh() const { return mesh_; }
  const VertexField& values() const { return values_; }
  const ReebGraph& graph() const { return graph_; }
  /// Vertex positions, m.
  const std::vector<Vector3>& positions() const { return P_; }
  /// Pieces of finest-resolution node `n`.
  std::span<const MrgPiece> pieces(Index n) const { return pieces_[static_cast<std::size_t>(n)]; }
  /// Finest-resolution descendants of node `n` of resolution `r` (itself at the finest).
  std::span<const Index> finest_descendants(Index r, Index n) const {
    return descendants_[static_cast<std::size_t>(r)][static_cast<std::size_t>(n)];
  }
  /// Area-weighted surface centroid, m.
  const Vector3& centroid() const { return centroid_; }
  /// Principal axes of the surface (columns, decreasing variance), a global PCA frame.
  const Eigen::Matrix3d& principal_axes() const { return axes_; }
  /// Area-weighted variances of the surface along the principal axes, m^2 (decreasing; the
  /// covariance's eigenvalues divided by the area).
  const Vector3& principal_variances() const { return variances_; }
  /// Area-weighted mean of the cubed coordinate along each principal axis (as returned by
  /// principal_axes(), before any sign convention), m^3; its sign tells which way an axis is skewed.
  const Vector3& principal_third_moments() const { return third_moments_; }
  /// Largest distance of a vertex from the centroid, m (the length scale of cord histograms).
  Scalar radius() const { return radius_; }
  /// Total surface area, m^2.
  Scalar area() const { return area_; }
  /// Per-vertex curvatures (shape index etc.).
  const VertexCurvatures& curvatures() const { return curv_; }

 private:
  MrgContext(std::shared_ptr<const EigenMesh> copy, const VertexField& values, const ReebGraph& graph,
             const MrgContextOptions& opts)
      : MrgContext(*copy, values, graph, opts) {
    owned_ = std::move(copy);
  }

  std::shared_ptr<const EigenMesh> owned_;  // the copy of a non-EigenMesh input, else empty
  const EigenMesh& mesh_;
  const VertexField& values_;
  const ReebGraph& graph_;
  std::vector<Vector3> P_;
  std::vector<std::vector<MrgPiece>> pieces_;
  std::vector<std::vector<std::vector<Index>>> descendants_;
  Vector3 centroid_ = Vector3::Zero();
  Eigen::Matrix3d axes_ = Eigen::Matrix3d::Identity();
  Vector3 variances_ = Vector3::Zero(), third_moments_ = Vector3::Zero();
  Scalar radius_ = 0, area_ = 0;
  VertexCurvatures curv_;
};

/// One node as an attribute sees it.
struct MrgNodeView {
  Index resolution = 0;
  Index index = 0;
  const ReebNode* node = nullptr;
  /// Calls fn(const MrgPiece&) for every piece of the node's region.
  template <class Fn>
  void for_each_piece(const MrgContext& ctx, Fn&& fn) const {
    for (Index d : ctx.finest_descendants(resolution, index))
      for (const MrgPiece& p : ctx.pieces(d)) fn(p);
  }
};

/// What a node attribute provides (see the file comment).
template <class A>
concept NodeAttribute = requires(const A& a, const MrgContext& ctx, const MrgNodeView& v,
                                 std::span<const double> x) {
  { a.name() } -> std::convertible_to<std::string>;
  { a.compute(ctx, v) } -> std::convertible_to<std::vector<double>>;
  { a.mass(x) } -> std::convertible_to<double>;
  { a.similarity(x, x) } -> std::convertible_to<double>;
};

/// Similarity of two extensive scalars: min(x, y) (Hilaga's term).
inline double scalar_similarity(std::span<const double> x, std::span<const double> y) {
  return std::max(0.0, std::min(x.empty() ? 0.0 : x[0], y.empty() ? 0.0 : y[0]));
}

/// Earth mover's distance between two 1D histograms of equal length B on ordered bins, after
/// normalising each to unit mass: sum_k |X_k - Y_k| / (B - 1) over the cumulative sums, in
/// [0, 1]. 0 if either is empty or has zero mass.
inline double histogram_emd(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size() || x.size() < 2) return 0.0;
  double sx = 0, sy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sx += x[k];
    sy += y[k];
  }
  if (!(sx > 0) || !(sy > 0)) return 0.0;
  double cx = 0, cy = 0, d = 0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    cx += x[k] / sx;
    cy += y[k] / sy;
    d += std::abs(cx - cy);
  }
  return std::clamp(d / static_cast<double>(x.size() - 1), 0.0, 1.0);
}

/// Mass of an area-weighted histogram: the sum of its bins.
inline double histogram_mass(std::span<const double> x) {
  double s = 0;
  for (double v : x) s += v;
  return std::max(0.0, s);
}

/// Tung and Schmitt's histogram term: min(mass) * (1 - EMD of the normalised histograms).
inline double histogram_similarity(std::span<const double> x, std::span<const double> y) {
  // One pass for both masses, one for the cumulative difference (this is the matcher's hot loop).
  double sx = 0, sy = 0;
  for (double v : x) sx += v;
  for (double v : y) sy += v;
  const double m = std::max(0.0, std::min(sx, sy));
  if (!(m > 0) || x.size() != y.size() || x.size() < 2) return m;
  double cx = 0, cy = 0, d = 0;
  const double ix = 1.0 / sx, iy = 1.0 / sy;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    cx += x[k] * ix;
    cy += y[k] * iy;
    d += std::abs(cx - cy);
  }
  return m * (1.0 - std::clamp(d / static_cast<double>(x.size() - 1), 0.0, 1.0));
}

/// A weighted, type-erased list of node attributes.
class AttributeSet {
 public:
  struct Entry {
    std::string name;
    double weight = 1.0;
    std::function<std::vector<double>(const MrgContext&, const MrgNodeView&)> compute;
    std::function<double(std::span<const double>)> mass;
    std::function<double(std::span<const double>, std::span<const double>)> similarity;
  };

  /// Adds an attribute with weight `weight` (>= 0; weights are normalised to sum 1 when
  /// matching). \throws InvalidArgument for a negative or non-finite weight or a duplicate name.
  template <NodeAttribute A>
  AttributeSet& add(A attribute, double weight) {
    if (!(weight >= 0) || !std::isfinite(weight))
      throw InvalidArgument("AttributeSet: weight of '" + std::string(attribute.name()) +
                            "' must be finite and >= 0");
    auto a = std::make_shared<const A>(std::move(attribute));
    Entry e;
    e.name = a->name();
    for (const auto& x : entries_)
      if (x.name == e.name) throw InvalidArgument("AttributeSet: attribute '" + e.name + "' added twice");
    e.weight = weight;
    e.compute = [a](const MrgContext& c, const MrgNodeView& v) {
      return std::vector<double>(a->compute(c, v));
    };
    e.mass = [a](std::span<const double> x) { return static_cast<double>(a->mass(x)); };
    e.similarity = [a](std::span<const double> x, std::span<const double> y) {
      return static_cast<double>(a->similarity(x, y));
    };
    entries_.push_back(std::move(e));
    return *this;
  }

  const std::vector<Entry>& entries() const { return entries_; }
  std::size_t size() const { return entries_.size(); }
  /// Index of the attribute called `name`, -1 if absent.
  Index find(const std::string& name) const {
    for (std::size_t i = 0; i < entries_.size(); ++i)
      if (entries_[i].name == name) return static_cast<Index>(i);
    return -1;
  }
  /// Names and weights, e.g. "area:0.2,mu-length:0.2" (for Descriptor::parameters()).
  std::string describe() const {
    std::string s;
    for (const auto& e : entries_) {
      if (!s.empty()) s += ",";
      s += e.name + ":" + std::to_string(e.weight);
    }
    return s;
  }

 private:
  std::vector<Entry> entries_;
};

}  // namespace descry
