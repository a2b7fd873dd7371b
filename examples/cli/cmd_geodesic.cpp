// SPDX-License-Identifier: MPL-2.0
// `descry geodesic MESH --source I[,J,...] [--backend dijkstra|heat|fmm] [--radius R] [-o FILE] [--json]`:
// geodesic distances from one or more source vertices.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <descry/geodesic/backend.hpp>
#include <descry/io/read_mesh.hpp>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"

namespace descry::cli {

struct GeodesicArgs {
  std::string mesh;
  std::string sources;
  std::string backend = "dijkstra";
  double radius = std::numeric_limits<double>::infinity();
  std::string output;
  bool json = false;
};

inline void run_geodesic(const GeodesicArgs& a) {
  // Checked here rather than by CLI11, so a bad value is a one-line `descry: error:` with exit 1.
  const GeodesicMethod method = parse_geodesic_method(a.backend);
  const std::vector<Index> sources = parse_list<Index>(a.sources, "--source", non_negative());
  const EigenMesh mesh = read_mesh(a.mesh);
  check_sources(sources, num_vertices(mesh), "--source");
  const auto t0 = std::chrono::steady_clock::now();
  const VertexField d =
      visit_backend(method, mesh, [&](const auto& b) { return b.distance(sources, a.radius); });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // max and mean over the reachable vertices only (+inf marks the others: other components or
  // beyond --radius), so one stray component does not turn the summary into inf.
  double max = 0, sum = 0;
  Index reachable = 0;
  for (Index v = 0; v < d.size(); ++v)
    if (std::isfinite(d[v])) {
      max = std::max(max, d[v]);
      sum += d[v];
      ++reachable;
    }
  const double mean = reachable ? sum / reachable : 0.0;

  json j;
  {
    j["backend"] = geodesic_method_name(method);
    j["sources"] = sources;
    j["max"] = max;
    j["mean"] = mean;
    j["vertices"] = d.size();
    j["reachable"] = reachable;
    j["seconds"] = seconds;
    if (std::isfinite(a.radius)) j["radius"] = a.radius;
    if (!a.output.empty()) j["output"] = a.output;
    check_finite(j);
  }
  for (Index v = 0; v < d.size(); ++v)
    if (std::isnan(d[v]) || d[v] < 0)
      throw NumericalError("the distance of vertex " + std::to_string(v) +
                           " is not a finite non-negative number");
  if (!a.output.empty())
    write_output(
        a.output,
        [&](std::ostream& os) {
          os << std::setprecision(17);
          for (Index v = 0; v < d.size(); ++v) {
            if (std::isfinite(d[v]))
              os << d[v] << "\n";
            else
              os << "inf\n";
          }
        },
        std::ios::out);
  if (a.json) {
    print_json(j);
    return;
  }
  auto& o = std::cout;
  o << std::setprecision(6);
  o << a.mesh << ": " << geodesic_method_name(method) << " geodesics from " << sources.size() << " source"
    << (sources.size() == 1 ? "" : "s") << " (" << seconds << " s)\n";
  o << "  reachable " << reachable << " of " << d.size() << " vertices; over those: max " << max
    << " m, mean " << mean << " m\n";
  if (!a.output.empty())
    o << "  distances written to " << a.output << " (one per vertex, 'inf' if unreachable)\n";
}

}  // namespace descry::cli

void register_cmd_geodesic(CLI::App& app) {
  auto args = std::make_shared<descry::cli::GeodesicArgs>();
  CLI::App* sub = app.add_subcommand("geodesic",
                                     "Geodesic distances from source vertices (multi-source: distance to "
                                     "the nearest source; unreachable vertices are inf)");
  sub->add_option("mesh", args->mesh, "mesh file")->required();
  sub->add_option("--source", args->sources, "source vertex indices, comma separated (0-based)")->required();
  sub->add_option("--backend", args->backend,
                  "dijkstra (default; edge graph, exact graph distances), heat, or fmm "
                  "(fast marching, first-order accurate)");
  descry::cli::add_number(sub, "--radius", args->radius, descry::cli::non_negative(),
                          "stop at this distance in metres (farther vertices are inf)");
  sub->add_option("-o,--output", args->output, "write one distance per vertex per line to this file");
  sub->add_flag("--json", args->json,
                "machine-readable output on stdout: backend, sources, max, mean (max and mean "
                "over reachable vertices)");
  sub->callback([args] { descry::cli::run_geodesic(*args); });
}
