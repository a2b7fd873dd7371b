// SPDX-License-Identifier: MPL-2.0
#pragma once
// `descry reeb MESH [--morse integral-geodesic|fiedler|height] [--resolution R] [--levels K]
//  [--variant mrg|srg] [-o FILE] [--json]`: the Reeb graph of a Morse function on a mesh.
//   mrg: Hilaga's multi-resolution region graph, 2^R intervals (or K with --levels), r = 0..R;
//   srg: the contour graph of the Spectral Reeb Graph at K levels (default 20), before pruning.

#include <CLI/CLI.hpp>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <descry/geodesic/dijkstra.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/morse/eigenfunction.hpp>
#include <descry/morse/height.hpp>
#include <descry/morse/integral_geodesic.hpp>
#include <descry/reeb/build_reeb_graph.hpp>
#include <descry/reeb/export.hpp>

#include "common.hpp"

namespace descry::cli {

struct ReebArgs {
  std::string mesh;
  std::string morse = "integral-geodesic";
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

inline void write_reeb_output(const std::string& path, const ReebGraph& g, bool srg) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".json") {
    write_json(path, g);
  } else {
    write_polyline(path, srg ? to_polyline(g.contours) : to_polyline(g.finest()));
  }
}

inline void run_reeb(const ReebArgs& a) {
  if (a.resolution < 0 || a.resolution > 12) throw InvalidArgument("--resolution must be in [0, 12]");
  if (a.levels < 0) throw InvalidArgument("--levels must be positive");
  const bool srg = a.variant == "srg";
  const EigenMesh mesh = read_mesh(a.mesh);
  const auto t0 = std::chrono::steady_clock::now();
  const VertexField f = reeb_morse_values(a, mesh);
  const auto t1 = std::chrono::steady_clock::now();
  ReebGraphOptions o;
  o.resolution = a.resolution;
  if (srg) {
    o.cuts = midpoint_cuts(a.levels > 0 ? a.levels : 20);
    o.multiresolution = false;
    o.contours = true;
  } else if (a.levels > 0) {
    for (int k = 1; k < a.levels; ++k) o.cuts.push_back(static_cast<double>(k) / a.levels);
    if (o.cuts.empty()) o.resolution = 0;
  }
  const ReebGraph g = build_reeb_graph(mesh, f, o);
  const auto t2 = std::chrono::steady_clock::now();
  if (!a.output.empty()) write_reeb_output(a.output, g, srg);

  Index nodes = 0, edges = 0, loops = 0, components = 0, endpoints = 0;
  std::vector<Index> levels;
  if (srg) {
    nodes = static_cast<Index>(g.contours.nodes.size());
    edges = static_cast<Index>(g.contours.edges.size());
    loops = first_betti_number(g.contours);
    components = graph_components(g.contours);
    for (Index d : degrees(g.contours)) endpoints += d == 1;
    levels.push_back(nodes);
  } else {
    const ReebResolution& fine = g.finest();
    nodes = static_cast<Index>(fine.nodes.size());
    edges = static_cast<Index>(fine.edges.size());
    loops = first_betti_number(fine);
    components = graph_components(fine);
    for (Index n = 0; n < nodes; ++n) endpoints += degree(fine, n) == 1;
    for (const auto& r : g.resolutions) levels.push_back(static_cast<Index>(r.nodes.size()));
  }
  const double morse_s = std::chrono::duration<double>(t1 - t0).count();
  const double build_s = std::chrono::duration<double>(t2 - t1).count();
  if (a.json) {
    json j;
    j["variant"] = a.variant;
    j["morse"] = a.morse;
    j["nodes"] = nodes;
    j["edges"] = edges;
    j["loops"] = loops;
    j["components"] = components;
    j["endpoints"] = endpoints;
    j["levels"] = levels;
    j["too_coarse"] = g.too_coarse;
    j["surface_components"] = g.surface_components;
    Index genus = 0;
    for (const auto& n : g.finest().nodes) genus += n.genus;
    j["surface_genus_sum"] = genus;
    j["morse_seconds"] = morse_s;
    j["build_seconds"] = build_s;
    if (!a.output.empty()) j["output"] = a.output;
    print_json(j);
    return;
  }
  std::cout << a.mesh << ": " << a.variant << " Reeb graph of " << a.morse << " (" << mesh.V.rows() << " vertices)\n"
            << "  " << nodes << " nodes, " << edges << " edges, " << loops << " loop" << (loops == 1 ? "" : "s")
            << ", " << components << " component" << (components == 1 ? "" : "s") << ", " << endpoints
            << " endpoints\n  nodes per resolution:";
  for (Index n : levels) std::cout << ' ' << n;
  std::cout << "\n  morse function " << morse_s << " s, graph " << build_s << " s\n";
  if (g.too_coarse)
    std::cout << "  note: a region holds a handle inside one interval (resolution too coarse to show its loop)\n";
  if (!a.output.empty()) std::cout << "  written to " << a.output << "\n";
}

}  // namespace descry::cli

inline void register_cmd_reeb(CLI::App& app) {
  auto args = std::make_shared<descry::cli::ReebArgs>();
  CLI::App* sub = app.add_subcommand("reeb", "Reeb graph of a Morse function: Hilaga's multi-resolution graph (mrg) "
                                             "or the Spectral Reeb Graph's contour graph (srg)");
  sub->add_option("mesh", args->mesh, "mesh file")->required();
  sub->add_option("--morse", args->morse, "integral-geodesic (Hilaga's mu_N, default), fiedler (phi_2), height (+Z)")
      ->check(CLI::IsMember({"integral-geodesic", "fiedler", "height"}));
  sub->add_option("--resolution", args->resolution, "R: 2^R intervals at the finest resolution (mrg, default 4)");
  sub->add_option("--levels", args->levels, "K: contour levels (srg, default 20) or intervals (mrg, overrides R)");
  sub->add_option("--variant", args->variant, "mrg (default) or srg")->check(CLI::IsMember({"mrg", "srg"}));
  sub->add_option("--mu-coeff", args->mu_coeff, "integral geodesic cover radius coefficient c (r = sqrt(c area))");
  sub->add_option("--normalization", args->normalization, "mu_N: range ((mu-min)/(max-min), default) or hilaga")
      ->check(CLI::IsMember({"range", "hilaga"}));
  sub->add_option("-o,--output", args->output, "write the graph: .json (all resolutions), .obj or .ply (polyline)");
  sub->add_flag("--json", args->json, "machine-readable summary: nodes, edges, loops, components, endpoints, levels");
  sub->callback([args] { descry::cli::run_reeb(*args); });
}
