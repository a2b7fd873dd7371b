// SPDX-License-Identifier: MPL-2.0
// A Spectral Reeb Graph built from Hilaga's integral geodesic mu instead of phi_2, compared with
// the phi_2 one, with the stock endpoint matcher and a user's own (pair endpoints by area rank).
//
//   example_srg_from_mu [MESH]      (default: a generated star with five arms)

#include <algorithm>
#include <cstdio>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/morse/integral_geodesic.hpp>
#include <descry/srg/endpoint_dissimilarity.hpp>
#include <descry/srg/spectral_reeb_graph.hpp>
#include <descry/synth/polygonize.hpp>
#include <numeric>

// A user's matcher: sort both endpoint sets by relative area and pair them in that order.
struct SortedByArea {
  static std::string name() { return "sorted-area"; }
  descry::EndpointMatch operator()(const descry::EndpointFeatures& a,
                                   const descry::EndpointFeatures& b) const {
    auto order = [](const descry::EndpointFeatures& f) {
      std::vector<descry::Index> o(static_cast<std::size_t>(f.size()));
      std::iota(o.begin(), o.end(), 0);
      std::sort(o.begin(), o.end(), [&](auto i, auto j) { return f.w(i, 0) > f.w(j, 0); });
      return o;
    };
    const auto oa = order(a), ob = order(b);
    descry::EndpointMatch m;
    for (std::size_t k = 0; k < std::max(oa.size(), ob.size()); ++k) {
      const descry::Index i = k < oa.size() ? oa[k] : -1, j = k < ob.size() ? ob[k] : -1;
      m.distance += i < 0 ? b.w.row(j).norm() : j < 0 ? a.w.row(i).norm() : (a.w.row(i) - b.w.row(j)).norm();
      m.pairs.emplace_back(i, j);
    }
    return m;
  }
};
static_assert(descry::EndpointMatcher<SortedByArea>);

int main(int argc, char** argv) {
  descry::EigenMesh mesh;
  if (argc > 1) {
    mesh = descry::read_mesh(argv[1]);
  } else {
    descry::synth::ImplicitSurface star;
    const auto at = descry::synth::Attachment::rigid(0);
    for (int k = 0; k < 5; ++k) {
      const double a = 2 * 3.14159265 * k / 5, len = 0.8 + 0.15 * k;
      star.primitives.push_back(descry::synth::round_cone(
          {0, 0, 0}, {len * std::cos(a), len * std::sin(a), 0}, 0.14, 0.06, at, at, 0.05));
    }
    mesh = descry::synth::polygonize(star, {.cell = 0.04});
  }
  // The only change from the paper's SRG: the Morse function.
  const descry::IntegralGeodesic<descry::DijkstraGeodesics> mu;
  const descry::SpectralReebGraph from_mu = descry::spectral_reeb_graph(mesh, mu);
  const descry::SpectralReebGraph from_phi2 = descry::spectral_reeb_graph(mesh);

  for (const auto* g : {&from_mu, &from_phi2}) {
    std::printf("%s: %d skeleton nodes (from %d), %d endpoints\n", g == &from_mu ? "mu  " : "phi2",
                g->skeleton.num_nodes(), g->raw_nodes, g->features.size());
    for (descry::Index i = 0; i < g->features.size(); ++i)
      std::printf("  a = %.4f  dv = %.4f  dc = %.4f\n", g->features.w(i, 0), g->features.w(i, 1),
                  g->features.w(i, 2));
  }
  std::printf("D(mu, phi2): assignment %.4f, eq. 6 %.4f, sorted by area %.4f\n",
              descry::AssignmentMatching{}(from_mu.features, from_phi2.features).distance,
              descry::AllPairsSum{}(from_mu.features, from_phi2.features).distance,
              SortedByArea{}(from_mu.features, from_phi2.features).distance);
}
