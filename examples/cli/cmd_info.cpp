// SPDX-License-Identifier: MPL-2.0
// `descry info MESH [--json]`: counts, topology and measures of a mesh file.

#include <CLI/CLI.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/mesh/measures.hpp>
#include <descry/mesh/validate.hpp>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "common.hpp"

namespace descry::cli {

struct InfoArgs {
  std::string mesh;
  bool json = false;
};

inline void run_info(const InfoArgs& a) {
  const EigenMesh mesh = read_mesh(a.mesh);
  const MeshReport r = validate(mesh);
  const BoundingBox box = bounding_box(mesh);
  const double area = surface_area(mesh);
  const double volume = signed_volume(mesh);
  {
    json j;
    j["vertices"] = r.num_vertices;
    j["faces"] = r.num_faces;
    j["edges"] = r.num_edges;
    // chi = vertices - edges + topology_faces; the faces left out are listed separately.
    j["topology_faces"] = r.num_topology_faces;
    j["repeated_index_faces"] = r.repeated_index_faces.size();
    j["out_of_range_faces"] = r.out_of_range_faces.size();
    j["degenerate_faces"] = r.degenerate_faces.size();
    j["components"] = r.components.size();
    j["boundary_loops"] = r.boundary_loops.size();
    j["euler_characteristic"] = r.euler_characteristic;
    j["genus"] = r.genus;
    j["manifold"] = r.manifold;
    j["area"] = area;
    j["volume"] = volume;
    j["bbox_min"] = box.empty() ? json(nullptr) : to_json_vec(box.min);
    j["bbox_max"] = box.empty() ? json(nullptr) : to_json_vec(box.max);
    // Text and JSON print the same numbers: none may be NaN or inf (coordinates near 1e308).
    check_finite(j);
    if (a.json) {
      print_json(j);
      return;
    }
  }
  auto& o = std::cout;
  o << std::setprecision(6);
  o << a.mesh << "\n";
  o << "  vertices " << r.num_vertices << ", faces " << r.num_faces << ", edges " << r.num_edges << "\n";
  if (r.num_topology_faces != r.num_faces)
    o << "  " << r.num_faces - r.num_topology_faces << " faces left out of the topology ("
      << r.repeated_index_faces.size() << " with a repeated vertex, " << r.out_of_range_faces.size()
      << " with an index out of range): Euler "
      << "characteristic, components and genus count the other " << r.num_topology_faces << "\n";
  o << "  components " << r.components.size() << ", boundary loops " << r.boundary_loops.size()
    << ", Euler characteristic " << r.euler_characteristic << ", genus (closed components) " << r.genus
    << "\n";
  o << "  " << (r.closed ? "closed" : "open") << ", " << (r.manifold ? "manifold" : "non-manifold") << ", "
    << (r.consistently_oriented
            ? "consistently oriented"
            : (r.orientable ? "orientable but inconsistently oriented" : "not orientable"))
    << "\n";
  o << "  area " << area << " m^2, signed volume " << volume << " m^3\n";
  if (!box.empty())
    o << "  bbox [" << box.min.x() << ", " << box.min.y() << ", " << box.min.z() << "] .. [" << box.max.x()
      << ", " << box.max.y() << ", " << box.max.z() << "]\n";
  auto line = [&](std::size_t n, const char* what) {
    if (n) o << "  warning: " << n << " " << what << "\n";
  };
  line(r.degenerate_faces.size(), "degenerate faces");
  line(r.duplicate_faces.size(), "duplicate faces");
  line(r.duplicate_vertices.size(), "duplicate vertices");
  line(r.unreferenced_vertices.size(), "unreferenced vertices");
  line(r.non_manifold_edges.size(), "non-manifold edges");
  line(r.non_manifold_vertices.size(), "non-manifold vertices");
  line(r.misoriented_edges.size(), "inconsistently oriented edges");
}

}  // namespace descry::cli

void register_cmd_info(CLI::App& app) {
  auto args = std::make_shared<descry::cli::InfoArgs>();
  CLI::App* sub = app.add_subcommand("info",
                                     "Counts, topology (components, boundary loops, Euler characteristic, "
                                     "genus, manifoldness) and measures (area, volume, box) of a mesh");
  sub->add_option("mesh", args->mesh, "mesh file (.off, .obj, .ply, .stl)")->required();
  sub->add_flag("--json", args->json, "machine-readable output on stdout");
  sub->callback([args] { descry::cli::run_info(*args); });
}
