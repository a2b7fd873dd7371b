// SPDX-License-Identifier: MPL-2.0
// `descry reeb MESH [--morse integral-geodesic|fiedler|height] [--resolution R] [--levels K]
//  [--variant mrg|srg] [-o FILE] [--json]`: the Reeb graph of a Morse function on a mesh.
//   mrg: Hilaga's multi-resolution region graph, 2^R intervals (or K with --levels), r = 0..R;
//   srg: the Spectral Reeb Graph (srg/spectral_reeb_graph.hpp): the contour graph at K levels
//        (default 32), pruned; nodes/edges/endpoints are the pruned skeleton's.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/morse/eigenfunction.hpp>
#include <descry/morse/height.hpp>
#include <descry/morse/integral_geodesic.hpp>
#include <descry/reeb/build_reeb_graph.hpp>
#include <descry/reeb/export.hpp>
#include <descry/srg/spectral_reeb_graph.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"

namespace descry::cli {

struct ReebArgs {
  std::string mesh;
  std::string morse;  // empty: integral-geodesic for mrg, fiedler for srg
  int resolution = 4;
  int levels = 0;
  std::string variant = "mrg";
  std::string output;
  double mu_coeff = 0.005;
  std::string normalization = "range";
  bool json = false;
};

inline VertexField reeb_morse_values(const ReebArgs& a, const EigenMesh& mesh) {
  if (a.morse == "height") return Normalized<HeightFunction>{}.values(mesh);
  if (a.morse == "fiedler") return Normalized<EigenFunction>{}.values(mesh);
  IntegralGeodesic<DijkstraGeodesics> mu;
  mu.options.c = a.mu_coeff;
  mu.options.normalization = a.normalization == "hilaga" ? MuNormalization::hilaga : MuNormalization::range;
  return mu.values(mesh);
}

inline void write_reeb_output(const std::string& path, const ReebGraph& g) {
  if (std::filesystem::path(path).extension() == ".json")
    write_json(path, g);
  else
    write_polyline(path, to_polyline(g.finest()));
}

struct ReebSummary {
  Index nodes = 0, edges = 0, loops = 0, components = 0, endpoints = 0;
  std::vector<Index> levels;
  bool too_coarse = false;
  Index genus_sum = 0, raw_nodes = -1;
};

inline ReebSummary run_mrg(const ReebArgs& a, const EigenMesh& mesh, const VertexField& f) {
  ReebGraphOptions o;
  o.resolution = a.resolution;
  if (a.levels > 0) {
    for (int k = 1; k < a.levels; ++k) o.cuts.push_back(static_cast<double>(k) / a.levels);
    if (o.cuts.empty()) o.resolution = 0;
  }
  const ReebGraph g = build_reeb_graph(mesh, f, o);
  if (!a.output.empty()) write_reeb_output(a.output, g);
  ReebSummary s;
  const ReebResolution& fine = g.finest();
  s.nodes = static_cast<Index>(fine.nodes.size());
  s.edges = static_cast<Index>(fine.edges.size());
  s.loops = first_betti_number(fine);
  s.components = graph_components(fine);
  for (Index n = 0; n < s.nodes; ++n) s.endpoints += degree(fine, n) == 1;
  for (const auto& r : g.resolutions) s.levels.push_back(static_cast<Index>(r.nodes.size()));
  s.too_coarse = g.too_coarse;
  for (const auto& n : fine.nodes) s.genus_sum += n.genus;
  return s;
}

inline ReebSummary run_srg(const ReebArgs& a, const EigenMesh& mesh, const VertexField& f) {
  SpectralReebGraphOptions o;
  if (a.levels > 0) o.levels = a.levels;
  const SpectralReebGraph srg = spectral_reeb_graph(mesh, f, o);
  const SkeletonGraph& sk = srg.skeleton;
  if (!a.output.empty()) {
    if (std::filesystem::path(a.output).extension() == ".json")
      throw InvalidArgument("-o: the srg variant writes .obj or .ply polylines");
    GraphPolyline p;
    for (const auto& n : sk.nodes) p.points.push_back(n.position);
    for (const auto& e : sk.edges) p.segments.emplace_back(e.a, e.b);
    write_polyline(a.output, p);
  }
  ReebSummary s;
  s.nodes = sk.num_nodes();
  s.edges = sk.num_edges();
  s.components = descry::detail::count_graph_components(
      s.nodes, sk.edges, [](const SkeletonEdge& e) { return e.a; },
      [](const SkeletonEdge& e) { return e.b; });
  s.loops = s.edges - s.nodes + s.components;
  s.endpoints = static_cast<Index>(endpoints(sk).size());
  s.levels.push_back(s.nodes);
  s.raw_nodes = srg.raw_nodes;
  return s;
}

inline void run_reeb(const ReebArgs& a) {
  const bool srg = a.variant == "srg";
  if (srg && !a.output.empty() && std::filesystem::path(a.output).extension() == ".json")
    throw InvalidArgument("-o: the srg variant writes .obj or .ply polylines");
  // The cuts (one double each) and at least one region node per interval, at every resolution.
  const std::uint64_t intervals =
      a.levels > 0 ? static_cast<std::uint64_t>(a.levels) : (std::uint64_t{1} << a.resolution);
  budget().require(
      ResourceBudget::product({intervals, 8 + 2 * 128}),
      a.levels > 0 ? "--levels " + std::to_string(a.levels) : "--resolution " + std::to_string(a.resolution));
  ReebArgs args = a;
  if (args.morse.empty()) args.morse = srg ? "fiedler" : "integral-geodesic";
  const EigenMesh mesh = read_mesh(a.mesh);
  const auto t0 = std::chrono::steady_clock::now();
  const VertexField f = reeb_morse_values(args, mesh);
  for (Index v = 0; v < f.size(); ++v)
    if (!std::isfinite(f[v]))
      throw NumericalError("the Morse function (" + args.morse + ") is not finite at vertex " +
                           std::to_string(v) + " (a degenerate or too extreme mesh)");
  const auto t1 = std::chrono::steady_clock::now();
  const ReebSummary s = srg ? run_srg(a, mesh, f) : run_mrg(a, mesh, f);
  const auto t2 = std::chrono::steady_clock::now();
  const double morse_s = std::chrono::duration<double>(t1 - t0).count();
  const double build_s = std::chrono::duration<double>(t2 - t1).count();
  {
    json j;
    j["variant"] = a.variant;
    j["morse"] = args.morse;
    j["nodes"] = s.nodes;
    j["edges"] = s.edges;
    j["loops"] = s.loops;
    j["components"] = s.components;
    j["endpoints"] = s.endpoints;
    j["levels"] = s.levels;
    if (!srg) {
      j["too_coarse"] = s.too_coarse;
      j["genus_in_nodes"] = s.genus_sum;
    } else {
      j["raw_nodes"] = s.raw_nodes;
    }
    j["morse_seconds"] = morse_s;
    j["graph_seconds"] = build_s;
    if (!a.output.empty()) j["output"] = a.output;
    check_finite(j);
    if (a.json) {
      print_json(j);
      return;
    }
  }
  std::cout << a.mesh << ": " << a.variant << " Reeb graph of " << args.morse << " (" << mesh.V.rows()
            << " vertices)\n"
            << "  " << s.nodes << " nodes, " << s.edges << " edges, " << s.loops << " loop"
            << (s.loops == 1 ? "" : "s") << ", " << s.components << " component"
            << (s.components == 1 ? "" : "s") << ", " << s.endpoints << " endpoints\n  nodes per resolution:";
  for (Index n : s.levels) std::cout << ' ' << n;
  std::cout << "\n  morse function " << morse_s << " s, graph " << build_s << " s\n";
  if (s.too_coarse)
    std::cout
        << "  note: a region holds a handle inside one interval (resolution too coarse to show its loop)\n";
  if (!a.output.empty()) std::cout << "  written to " << a.output << "\n";
}

}  // namespace descry::cli

void register_cmd_reeb(CLI::App& app) {
  auto args = std::make_shared<descry::cli::ReebArgs>();
  CLI::App* sub = app.add_subcommand("reeb",
                                     "Reeb graph of a Morse function: Hilaga's multi-resolution graph (mrg) "
                                     "or the Spectral Reeb Graph's contour graph (srg)");
  sub->add_option("mesh", args->mesh, "mesh file")->required();
  sub->add_option(
         "--morse", args->morse,
         "integral-geodesic (Hilaga's mu_N; default for mrg), fiedler (phi_2; default for srg), height (+Z)")
      ->check(CLI::IsMember({"integral-geodesic", "fiedler", "height"}));
  auto* res = descry::cli::add_number(sub, "--resolution", args->resolution, descry::cli::between(0, 12),
                                      "R: 2^R intervals at the finest resolution (mrg, default 4)");
  descry::cli::add_number(sub, "--levels", args->levels, descry::cli::at_least(1),
                          "K: contour levels (srg, default 32) or intervals (mrg, instead of R)")
      ->excludes(res);
  sub->add_option("--variant", args->variant, "mrg (default) or srg")->check(CLI::IsMember({"mrg", "srg"}));
  descry::cli::add_number(sub, "--mu-coeff", args->mu_coeff, descry::cli::positive().at_most(1),
                          "integral geodesic cover radius coefficient c (r = sqrt(c area))");
  sub->add_option("--normalization", args->normalization,
                  "mu_N: range ((mu-min)/(max-min), default) or hilaga")
      ->check(CLI::IsMember({"range", "hilaga"}));
  sub->add_option("-o,--output", args->output,
                  "write the graph: .json (mrg, all resolutions), .obj or .ply (polyline of the finest graph "
                  "or skeleton)");
  sub->add_flag("--json", args->json,
                "machine-readable summary: nodes, edges, loops, components, endpoints, levels");
  sub->callback([args] { descry::cli::run_reeb(*args); });
}
