// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `SrgDescriptor`: the Spectral Reeb Graph descriptor of Mohamed & Ben Hamza (Algorithm 1), a
/// model of `Descriptor`, with the endpoint dissimilarity as a policy.
///
/// extract(mesh) = spectral_reeb_graph(mesh, opts) (phi_2, K levels, pruning, root, endpoint
/// features); dissimilarity(a, b) = Matcher{}(a.features, b.features).distance.
/// `SrgDescriptor` uses `AssignmentMatching` (0 for identical graphs, as the Descriptor concept
/// asks); `BasicSrgDescriptor<AllPairsSum>` is eq. 6 as printed (symmetric, but D(G, G) > 0).
///
/// \code
///   descry::SrgDescriptor d({.levels = 32});
///   auto a = d.extract(mesh_a), b = d.extract(mesh_b);
///   double D = d.dissimilarity(a, b);
///   auto pairs = d.match(a, b).pairs;     // endpoint correspondence
/// \endcode

#include <cstdint>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>

#include "descry/core/binary_io.hpp"
#include "descry/mesh/eigen_mesh.hpp"
#include "descry/reeb/cut_policy.hpp"
#include "descry/srg/endpoint_dissimilarity.hpp"
#include "descry/srg/spectral_reeb_graph.hpp"

namespace descry {

/// The Morse function of the SRG proper: phi_2, the Fiedler vector (SpectralReebGraphOptions::eigen).
/// A marker: BasicSrgDescriptor computes phi_2 with its options' eigen settings.
struct FiedlerMorse {};

/// The SRG descriptor with endpoint matcher `Matcher` over Morse function `Morse`, cut by `Cuts`
/// (see the file comment). `Morse` is `FiedlerMorse` (phi_2, the paper's) or any
/// `MorseFunction`, e.g. `IntegralGeodesic<DijkstraGeodesics>` or a user's field; `Cuts` any
/// `CutPolicy`, asked for K + 1 intervals of the function rescaled to [0, 1] (default
/// `UniformCuts`: the K midpoint levels).
template <EndpointMatcher Matcher = AssignmentMatching, class Morse = FiedlerMorse,
          CutPolicy Cuts = UniformCuts>
class BasicSrgDescriptor {
 public:
  using Value = SpectralReebGraph;

  explicit BasicSrgDescriptor(SpectralReebGraphOptions opts = {}, Matcher matcher = {}, Morse morse = {},
                              Cuts cuts = {})
      : opts_(std::move(opts)),
        matcher_(std::move(matcher)),
        morse_(std::move(morse)),
        cuts_(std::move(cuts)) {}

  static std::string name() { return "srg"; }
  const SpectralReebGraphOptions& options() const { return opts_; }
  const Matcher& matcher() const { return matcher_; }

  /// The SRG of any TriangleMesh (metres).
  /// \throws InvalidMeshError for a disconnected or invalid mesh; as spectral_reeb_graph().
  template <TriangleMesh M>
  Value extract(const M& mesh) const {
    if constexpr (std::is_same_v<Morse, FiedlerMorse> && std::is_same_v<Cuts, UniformCuts>) {
      return spectral_reeb_graph(mesh, opts_);
    } else {
      VertexField f;
      if constexpr (std::is_same_v<Morse, FiedlerMorse>) {
        check_mesh(mesh, "spectral_reeb_graph");
        check_nonempty(mesh, "spectral_reeb_graph");
        f = fiedler_vector(mesh, opts_.eigen);
      } else {
        f = morse_.values(mesh);
      }
      check_vertex_field(f, num_vertices(mesh), "srg");
      std::vector<Scalar> cuts = cuts_.cuts(normalize_to_unit_range(f), opts_.levels + 1);
      return spectral_reeb_graph(mesh, f, opts_, std::move(cuts));
    }
  }
  /// The endpoint correspondence and D.
  EndpointMatch match(const Value& a, const Value& b) const { return matcher_(a.features, b.features); }
  /// D >= 0, symmetric.
  double dissimilarity(const Value& a, const Value& b) const { return match(a, b).distance; }

  /// Versioned binary serialisation. \throws IoError if the stream fails.
  void write(std::ostream& os, const Value& v) const {
    BinaryWriter w(os, name());
    w.header(magic_, 1);
    const SkeletonGraph& g = v.skeleton;
    w.put<std::uint64_t>(g.nodes.size());
    for (const auto& n : g.nodes) {
      for (int k = 0; k < 3; ++k) w.put<double>(n.position[k]);
      w.put<double>(n.area);
      w.put<double>(n.value);
      w.put<std::int32_t>(n.source);
    }
    w.put<std::uint64_t>(g.edges.size());
    for (const auto& e : g.edges) {
      w.put<std::int32_t>(e.a);
      w.put<std::int32_t>(e.b);
      w.put<double>(e.length);
      w.put<double>(e.area);
      w.put<std::int32_t>(e.contracted);
    }
    w.put<double>(g.total_area);
    w.put<std::int32_t>(g.root);
    w.put<std::int32_t>(v.raw_nodes);
    w.put<std::int32_t>(v.raw_edges);
    for (int k = 0; k < 3; ++k) w.put<double>(v.surface_centroid[k]);
    w.put_vector(v.features.endpoints);
    for (Index i = 0; i < v.features.size(); ++i)
      for (int k = 0; k < 3; ++k) w.put<double>(v.features.w(i, k));
    w.finish();
  }

  /// \throws IoError on a truncated, foreign or inconsistent stream.
  Value read(std::istream& is) const {
    BinaryReader rd(is, "srg");
    rd.header(magic_, 1);
    Value v;
    SkeletonGraph& g = v.skeleton;
    // Nodes and edges are appended as they are read (a forged count must not allocate them).
    const std::size_t num_nodes = rd.count(std::uint64_t{1} << 24);
    for (std::size_t i = 0; i < num_nodes; ++i) {
      auto& n = g.nodes.emplace_back();
      for (int k = 0; k < 3; ++k) n.position[k] = rd.get<double>();
      n.area = rd.get<double>();
      n.value = rd.get<double>();
      n.source = rd.get<std::int32_t>();
    }
    const std::size_t num_edges = rd.count(std::uint64_t{1} << 24);
    for (std::size_t i = 0; i < num_edges; ++i) {
      auto& e = g.edges.emplace_back();
      e.a = rd.get<std::int32_t>();
      e.b = rd.get<std::int32_t>();
      e.length = rd.get<double>();
      e.area = rd.get<double>();
      e.contracted = rd.get<std::int32_t>();
    }
    g.total_area = rd.get<double>();
    g.root = rd.get<std::int32_t>();
    v.raw_nodes = rd.get<std::int32_t>();
    v.raw_edges = rd.get<std::int32_t>();
    for (int k = 0; k < 3; ++k) v.surface_centroid[k] = rd.get<double>();
    v.features.endpoints = rd.get_vector<Index>(g.nodes.size());
    v.features.w.resize(v.features.size(), 3);
    for (Index i = 0; i < v.features.size(); ++i)
      for (int k = 0; k < 3; ++k) v.features.w(i, k) = rd.get<double>();
    try {
      check_skeleton(g, "srg");
    } catch (const InvalidArgument& e) {
      rd.fail(std::string("inconsistent skeleton: ") + e.what());
    }
    for (Index e : v.features.endpoints)
      if (e < 0 || e >= g.num_nodes()) rd.fail("endpoint index out of range");
    return v;
  }

  /// Every parameter value, e.g. "K=32;prune=1;len=0.04;area=0.01;contract=1;matcher=assignment"
  /// (";a_i=triangles" is appended only for the non-default endpoint area reading, ";extrema=0"
  /// only without the interior extrema).
  std::string parameters() const {
    std::ostringstream s;
    s << "K=" << opts_.levels << ";prune=" << opts_.prune << ";len=" << opts_.pruning.min_branch_length
      << ";area=" << opts_.pruning.min_branch_area << ";contract=" << opts_.pruning.contract_chains
      << ";mass=" << static_cast<int>(opts_.eigen.mass) << ";idt=" << opts_.eigen.intrinsic_delaunay
      << ";matcher=";
    if constexpr (requires { matcher_.tag(); })
      s << matcher_.tag();
    else
      s << Matcher::name();
    if (opts_.endpoint_area != EndpointAreaReading::branch) s << ";a_i=" << to_string(opts_.endpoint_area);
    if (!opts_.interior_extrema) s << ";extrema=0";
    if constexpr (!std::is_same_v<Morse, FiedlerMorse>) s << ";f=" << morse_tag(morse_);
    if constexpr (!std::is_same_v<Cuts, UniformCuts>) s << ";cuts=" << cuts_.tag();
    return s.str();
  }

 private:
  static constexpr char magic_[9] = "DSCYSRG1";
  SpectralReebGraphOptions opts_;
  Matcher matcher_;
  Morse morse_;
  Cuts cuts_;
};

/// The SRG descriptor with optimal endpoint assignment (the default).
using SrgDescriptor = BasicSrgDescriptor<AssignmentMatching>;

}  // namespace descry
