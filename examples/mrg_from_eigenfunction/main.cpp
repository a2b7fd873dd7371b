// SPDX-License-Identifier: MPL-2.0
// Hilaga's multi-resolution Reeb graph built from the Laplace-Beltrami Fiedler function phi_2
// instead of the integral geodesic mu: only the Morse function changes.
//   example_mrg_from_eigenfunction MESH.off [R]
#include <descry/io/read_mesh.hpp>
#include <descry/morse/eigenfunction.hpp>
#include <descry/reeb/build_reeb_graph.hpp>
#include <descry/reeb/export.hpp>
#include <iostream>
#include <string>

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: " << argv[0] << " MESH.off [R]\n";
    return 1;
  }
  const descry::EigenMesh mesh = descry::read_mesh(argv[1]);
  const descry::Index R = argc > 2 ? std::stoi(argv[2]) : 4;

  // phi_2 rescaled to [0, 1] so that the 2^R uniform intervals cover it.
  const descry::Normalized<descry::EigenFunction> phi2{{.k = 2}};
  const descry::ReebGraph mrg = descry::build_reeb_graph(mesh, phi2, {.resolution = R});

  for (const auto& res : mrg.resolutions)
    std::cout << "r = " << res.resolution << ": " << res.nodes.size() << " nodes, " << res.edges.size()
              << " edges, " << descry::first_betti_number(res) << " loops"
              << (res.too_coarse ? " (too coarse)" : "") << "\n";
  descry::write_json("mrg_phi2.json", mrg);
  descry::write_polyline("mrg_phi2.ply", descry::to_polyline(mrg.finest()));
  std::cout << "wrote mrg_phi2.json and mrg_phi2.ply\n";
}
