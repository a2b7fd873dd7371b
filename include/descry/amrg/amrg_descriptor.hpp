// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `BasicAmrgDescriptor<Morse, Matcher, Cuts>`: the augmented multi-resolution Reeb graph of Tung
/// and Schmitt as used by Huang et al. (§2.3 of the first paper), a model of `Descriptor`, over
/// its policies; `AmrgDescriptor` is today's composition.
///
/// extract(mesh): values = Morse function (default mu_N = IntegralGeodesic<DijkstraGeodesics>,
/// Hilaga's integral geodesic, (mu - min)/(max - min), eq. 9) -> build_reeb_graph with the cut
/// policy's cuts (default 2^R uniform intervals), small finest leaves flattened onto their cut
/// (reeb/small_leaves.hpp, min_leaf_area), all resolutions r = 0..R -> attribute_mrg with
/// the attribute set. dissimilarity(a, b) = the matcher's; the default `TungMatcher` gives
/// 1 - amrg_similarity(a, b) (eq. 10, normalised to [0, 1], both matching orders averaged), so
/// it is 0 for identical graphs (to rounding), symmetric and composes with the other descriptors.
///
/// Defaults (documented choices): R = 1 and finest leaves below 0.3% of the area flattened
/// (both chosen on training people, docs/results.md "Tuning protocol"; the first paper tuned the
/// aMRG at R = 2 without flattening), all resolutions 0..R scored, Tung and Schmitt's attribute
/// set with AmrgWeights{} (w = 0.5 for a vs l), end-status consistency on, Hilaga's cover
/// coefficient c = 0.005. A composed variant (examples/extend_amrg, docs/extending.md):
///
///   using Mine = descry::BasicAmrgDescriptor<MyMorse, MyMatcher, descry::QuantileCuts>;
///
/// \code
///   descry::AmrgDescriptor d({.resolution = 3});
///   auto a = d.extract(mesh_a), b = d.extract(mesh_b);
///   double s = d.similarity(a, b);       // in [0, 1]
///   auto m = d.match(a, b);              // pairs of matched nodes per resolution
/// \endcode

#include <algorithm>
#include <concepts>
#include <cstdint>
#include <istream>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "descry/amrg/amrg_matching.hpp"
#include "descry/amrg/attributed_mrg.hpp"
#include "descry/amrg/node_attribute.hpp"
#include "descry/amrg/tung_attributes.hpp"
#include "descry/core/binary_io.hpp"
#include "descry/geodesic/dijkstra.hpp"
#include "descry/mesh/eigen_mesh.hpp"
#include "descry/morse/integral_geodesic.hpp"
#include "descry/reeb/build_reeb_graph.hpp"
#include "descry/reeb/cut_policy.hpp"
#include "descry/reeb/reeb_matcher.hpp"
#include "descry/reeb/small_leaves.hpp"

namespace descry {

/// Options of AmrgDescriptor and build_amrg().
struct AmrgOptions {
  /// R: the finest resolution has 2^R intervals of mu_N. Range [0, 10]. Default 1, chosen on
  /// training people (docs/results.md, "Tuning protocol"); the first paper used R = 2.
  Index resolution = 1;
  /// Integral geodesic (cover coefficient c, normalisation, threads).
  IntegralGeodesicOptions mu = {};
  /// Weights of the default attribute set (ignored when a custom AttributeSet is given).
  AmrgWeights weights = {};
  /// Compared resolutions and topological consistency.
  AmrgMatchOptions matching = {};
  /// Curvature smoothing of the shared precomputation.
  MrgContextOptions context = {};
  /// Leaves of the finest graph below this share of the surface area are flattened onto their
  /// cut before the graph is built (reeb/small_leaves.hpp): they are bumps of mu that come and
  /// go with small deformations. 0: off. Range [0, 1). Default 0.003, chosen on training people
  /// for cut stability (docs/results.md, "Tuning protocol").
  Scalar min_leaf_area = 0.003;
};

/// The aMRG descriptor over its policies (see the file comment):
/// - `Morse`: any `MorseFunction` giving values in [0, 1] for uniform cuts (default Hilaga's mu_N,
///   `IntegralGeodesic<DijkstraGeodesics>` with `AmrgOptions::mu`);
/// - `Matcher`: any `ReebMatcher<Matcher, AttributedMrg>` (default `TungMatcher`, built from the
///   attribute set and `AmrgOptions::matching`);
/// - `Cuts`: any `CutPolicy` (default `UniformCuts`).
/// The node attributes are the run-time `AttributeSet` (Tung's by default, or any user set).
template <class Morse = IntegralGeodesic<DijkstraGeodesics>, class Matcher = TungMatcher,
          CutPolicy Cuts = UniformCuts>
requires ReebMatcher<Matcher, AttributedMrg>
class BasicAmrgDescriptor {
 public:
  using Value = AttributedMrg;

  /// Tung and Schmitt's attribute set with `opts.weights`.
  /// \throws InvalidArgument for min_leaf_area outside [0, 1); as tung_attributes for bad weights.
  explicit BasicAmrgDescriptor(AmrgOptions opts = {})
      : BasicAmrgDescriptor(opts, tung_attributes(opts.weights)) {}
  /// A custom attribute set (e.g. hilaga_attributes(), or one with a user attribute), and
  /// optionally the policies (a default `Morse` is built from `opts.mu`, a default `TungMatcher`
  /// from `set` and `opts.matching`). \throws InvalidArgument for min_leaf_area outside [0, 1).
  BasicAmrgDescriptor(AmrgOptions opts, AttributeSet set, std::optional<Morse> morse = {},
                      std::optional<Matcher> matcher = {}, Cuts cuts = {})
      : opts_(checked(std::move(opts))),
        set_(std::move(set)),
        morse_(morse ? std::move(*morse) : default_morse(opts_)),
        matcher_(matcher ? std::move(*matcher) : default_matcher(set_, opts_)),
        cuts_(std::move(cuts)) {}

  static std::string name() { return "amrg"; }
  const AmrgOptions& options() const { return opts_; }
  const AttributeSet& attributes() const { return set_; }
  const Matcher& matcher() const { return matcher_; }

  /// The aMRG of any TriangleMesh (metres). Cost: the Morse function, then one finest graph per
  /// flattening pass (min_leaf_area > 0), then build_amrg.
  /// \throws InvalidMeshError / InvalidArgument as the Morse function, flatten_small_leaves and
  ///         build_amrg.
  template <TriangleMesh M>
  Value extract(const M& mesh) const {
    VertexField values = morse_.values(mesh);
    const Index intervals =
        Index(1) << std::clamp<Index>(opts_.resolution, 0, 10);  // build_amrg refuses R > 10
    std::vector<Scalar> cuts = cuts_.cuts(values, intervals);
    if (opts_.min_leaf_area != 0) {
      ReebGraphOptions at{.resolution = std::clamp<Index>(opts_.resolution, 0, 10), .cuts = cuts};
      values = flatten_small_leaves(mesh, values, at, {.min_area = opts_.min_leaf_area}).values;
    }
    return build_amrg(mesh, values, opts_.resolution, set_, opts_.context, std::move(cuts));
  }
  /// The matching of a against b (one order), with its pairs. \throws as match_amrg.
  AmrgMatch match(const Value& a, const Value& b) const requires std::same_as<Matcher, TungMatcher> {
    return matcher_.match(a, b);
  }
  /// SIM in [0, 1], symmetric. \throws as match_amrg.
  double similarity(const Value& a, const Value& b) const requires std::same_as<Matcher, TungMatcher> {
    return matcher_.similarity(a, b);
  }
  /// The matcher's dissimilarity (1 - SIM for TungMatcher).
  double dissimilarity(const Value& a, const Value& b) const { return matcher_.dissimilarity(a, b); }

  /// Versioned binary serialisation: magic "DSCYAMRG", byte-order mark, version 1, then the
  /// graph (write_value of attributed_mrg.hpp). \throws IoError if the stream fails.
  void write(std::ostream& os, const Value& v) const {
    BinaryWriter w(os, name());
    w.header(magic_, 1);
    write_value(w, v);
    w.finish();
  }
  /// \throws IoError on a truncated, foreign or inconsistent stream.
  Value read(std::istream& is) const {
    BinaryReader rd(is, "amrg");
    rd.header(magic_, 1);
    Value v;
    read_value(rd, v);
    return v;
  }

  /// Every parameter value, e.g. "R=1;c=0.005;norm=0;w=area:0.2,...;S=all;topo=100;leaf=0.003"
  /// (";groups=N" follows for a max_group other than the default, ";leaf=A" for a non-zero
  /// min_leaf_area).
  std::string parameters() const {
    std::ostringstream s;
    s << "R=" << opts_.resolution << ";c=" << opts_.mu.c
      << ";norm=" << static_cast<int>(opts_.mu.normalization) << fixed_reference_tag(opts_.mu)
      << ";diffusion=" << opts_.context.curvature.diffusion_passes << ";attributes=" << set_.describe()
      << ";S=";
    if (opts_.matching.resolutions.empty()) s << "all";
    for (std::size_t i = 0; i < opts_.matching.resolutions.size(); ++i)
      s << (i ? "," : "") << opts_.matching.resolutions[i];
    const auto& t = opts_.matching.topology;
    s << ";topo=" << t.same_end_status << t.same_neighbour_counts << t.same_end_node_counts;
    if (opts_.matching.max_group != AmrgMatchOptions{}.max_group) s << ";groups=" << opts_.matching.max_group;
    if (opts_.min_leaf_area != 0) s << ";leaf=" << opts_.min_leaf_area;
    if constexpr (!std::same_as<Morse, IntegralGeodesic<DijkstraGeodesics>>) s << ";f=" << morse_tag(morse_);
    if constexpr (!std::same_as<Matcher, TungMatcher>) s << ";matcher=" << matcher_.tag();
    if constexpr (!std::same_as<Cuts, UniformCuts>) s << ";cuts=" << cuts_.tag();
    return s.str();
  }

 private:
  static AmrgOptions checked(AmrgOptions o) {
    if (!(o.min_leaf_area >= 0 && o.min_leaf_area < 1))
      throw InvalidArgument(
          "AmrgDescriptor: AmrgOptions::min_leaf_area must lie in [0, 1) (a share of the area)");
    return o;
  }
  static Morse default_morse(const AmrgOptions& o) {
    if constexpr (std::same_as<Morse, IntegralGeodesic<DijkstraGeodesics>>)
      return Morse{o.mu, {}};
    else
      return Morse{};
  }
  static Matcher default_matcher(const AttributeSet& set, const AmrgOptions& o) {
    if constexpr (std::same_as<Matcher, TungMatcher>)
      return TungMatcher{set, o.matching};
    else
      return Matcher{};
  }

  static constexpr char magic_[9] = "DSCYAMRG";
  AmrgOptions opts_;
  AttributeSet set_;
  Morse morse_;
  Matcher matcher_;
  Cuts cuts_;
};

/// Today's aMRG: mu_N, Tung's matching, uniform cuts.
using AmrgDescriptor = BasicAmrgDescriptor<>;

}  // namespace descry
