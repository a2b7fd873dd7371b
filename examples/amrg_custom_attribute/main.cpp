// SPDX-License-Identifier: MPL-2.0
// A user's own Morse function (distance from the surface centroid), a user's own node attribute
// (the length of a node's boundary contours) plugged into the aMRG matching next to Hilaga's
// a and l, and a user's own matcher (best same-interval partner, no topology) for comparison.
//
//   example_amrg_custom_attribute MESH_A MESH_B    (default: two generated "Y" shapes)

#include <cstdio>
#include <descry/amrg/amrg_matching.hpp>
#include <descry/amrg/attributed_mrg.hpp>
#include <descry/amrg/hilaga_attributes.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/srg/spectral_reeb_graph.hpp>  // surface_centroid
#include <descry/synth/polygonize.hpp>

// Extensive like every attribute: the boundary length of a union is about the sum.
struct BoundaryLength {
  std::string name() const { return "boundary-length"; }
  std::vector<double> compute(const descry::MrgContext& ctx, const descry::MrgNodeView& v) const {
    const auto& edges = ctx.graph().resolutions[v.resolution].edges;
    double len = 0;
    for (descry::Index e : v.node->edges_up) len += edges[e].length;
    for (descry::Index e : v.node->edges_down) len += edges[e].length;
    return {len};
  }
  double mass(std::span<const double> x) const { return x[0]; }
  double similarity(std::span<const double> x, std::span<const double> y) const {
    return std::min(x[0], y[0]);
  }
};
static_assert(descry::NodeAttribute<BoundaryLength>);

// A user's Morse function: distance from the area-weighted centroid, rescaled to [0, 1].
struct CentroidDistance {
  descry::VertexField values(const descry::EigenMesh& m) const {
    const descry::Vector3 c = descry::surface_centroid(m);
    return descry::normalize_to_unit_range((m.V.rowwise() - c.transpose()).rowwise().norm());
  }
};

// A user's matcher: every node takes its most similar unmatched partner in the same interval.
double greedy_similarity(const descry::AttributedMrg& a, const descry::AttributedMrg& b,
                         const descry::AttributeSet& s) {
  double total = 0;
  for (std::size_t r = 0; r < a.resolutions.size(); ++r) {
    std::vector<char> used(b.resolutions[r].nodes.size(), 0);
    for (const auto& m : a.resolutions[r].nodes) {
      double best = 0;
      std::size_t arg = used.size();
      for (std::size_t j = 0; j < used.size(); ++j) {
        const auto& n = b.resolutions[r].nodes[j];
        if (used[j] || n.interval != m.interval) continue;
        double sim = 0, wsum = 0;
        for (std::size_t k = 0; k < s.size(); ++k) {
          sim += s.entries()[k].weight * s.entries()[k].similarity(m.attributes[k], n.attributes[k]);
          wsum += s.entries()[k].weight;
        }
        if (sim / wsum > best) best = sim / wsum, arg = j;
      }
      if (arg < used.size()) used[arg] = 1, total += best;
    }
  }
  return total / static_cast<double>(a.resolutions.size());
}

descry::AttributedMrg amrg(const descry::EigenMesh& m, const descry::AttributeSet& set) {
  return descry::build_amrg(m, CentroidDistance{}.values(m), 3, set);
}

// A "Y" of three round cones; `bend` moves one arm.
descry::EigenMesh make_y(double bend) {
  descry::synth::ImplicitSurface y;
  const auto at = descry::synth::Attachment::rigid(0);
  for (const descry::Vector3& tip :
       {descry::Vector3(0, 0, -1), descry::Vector3(0.7, 0, 0.7), descry::Vector3(-0.7, bend, 0.7)})
    y.primitives.push_back(descry::synth::round_cone({0, 0, 0}, tip, 0.2, 0.1, at, at, 0.05));
  return descry::synth::polygonize(y, {.cell = 0.04});
}

int main(int argc, char** argv) {
  const descry::EigenMesh A = argc > 2 ? descry::read_mesh(argv[1]) : make_y(0.0);
  const descry::EigenMesh B = argc > 2 ? descry::read_mesh(argv[2]) : make_y(0.4);
  descry::AttributeSet set = descry::hilaga_attributes(0.5, 0.7);  // a and l: 70 % of the weight
  set.add(BoundaryLength{}, 0.3);
  const auto ga = amrg(A, set), gb = amrg(B, set);
  const descry::AmrgMatch m = descry::match_amrg(ga, gb, set);
  std::printf("Hilaga/Tung matching: SIM = %.4f over %zu pairs; per resolution:", m.similarity,
              m.pairs.size());
  for (double s : m.per_resolution) std::printf(" %.3f", s);
  std::printf("\ngreedy matcher:       SIM = %.4f\n", greedy_similarity(ga, gb, set));
  for (const auto& p : m.pairs)
    if (p.resolution == 3) std::printf("  r=3 node %d <-> %d  sim %.4f\n", p.first, p.second, p.similarity);
}
