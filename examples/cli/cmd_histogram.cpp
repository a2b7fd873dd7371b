// SPDX-License-Identifier: MPL-2.0
// `descry histogram MESH [--grid N | --cell M] [--bins R,T,P] [--rmax M]
//   [--binning spherical|shell|sector|cylindrical] [--winding|--auto-inside] [--scale-normalised]
//   [--up X,Y,Z] [-o FILE] [--json]`: the volumetric shape histogram SHvr of one mesh.

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <descry/histogram/shape_histogram_descriptor.hpp>
#include <descry/io/read_mesh.hpp>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"
#include "estimates.hpp"

namespace descry::cli {

struct HistogramArgs {
  std::string mesh;
  Index grid = 200;
  double cell = 0.0;
  std::string bins = "5,10,20";
  double rmax = 1.5;
  std::string binning = "spherical";
  bool winding = false, automatic = false, scale = false;
  std::string up = "0,0,1";
  std::string output;
  bool json = false;
};

inline void run_histogram(const HistogramArgs& a) {
  ShapeHistogramDescriptorOptions o;
  o.binning = parse_binning_kind(a.binning);
  const auto b = parse_list<Index>(a.bins, "--bins", between(1, 100000), 3);
  o.bins = {b[0], b[1], b[2]};
  o.r_max = a.rmax;
  if (a.cell > 0) {
    o.histogram.grid.placement = GridPlacement::fixed_cell;
    o.histogram.grid.cell_size = a.cell;
  } else {
    o.histogram.grid.resolution = a.grid;
  }
  if (a.winding && a.automatic) throw InvalidArgument("--winding and --auto-inside exclude each other");
  if (a.winding) o.histogram.voxelize.method = InsideTest::winding;
  if (a.automatic) o.histogram.voxelize.method = InsideTest::automatic;
  o.histogram.scale_normalised = a.scale;
  const auto u = parse_list<double>(a.up, "--up", any_number(), 3);
  o.histogram.up = Vector3(u[0], u[1], u[2]);
  if (!(o.histogram.up.norm() > 0) || !std::isfinite(o.histogram.up.norm()))
    throw InvalidArgument("--up: '" + a.up + "' is not a direction (zero or too long a vector)");
  const ShapeHistogramDescriptor desc(o);
  // SH, SH* and the rotation table, plus their JSON when printed or written.
  std::uint64_t bytes = shvr_value_bytes(o);
  if (a.json || !a.output.empty()) bytes = add_bytes(bytes, json_numbers_bytes(bytes / 16));
  budget().require(bytes, "--bins " + a.bins);

  const EigenMesh mesh = read_mesh(a.mesh);
  const auto t0 = std::chrono::steady_clock::now();
  VoxelGridOptions go = o.histogram.grid;
  go.up = o.histogram.up;
  check_nonempty(mesh, "histogram");
  const VoxelGrid grid = make_voxel_grid(mesh, go);
  // Voxelisation keeps about 40 bytes per column of the grid (spans and their index; measured
  // 1.46 GB for 6305 x 6573 columns).
  budget().require(ResourceBudget::product({static_cast<std::uint64_t>(grid.dims[0]),
                                            static_cast<std::uint64_t>(grid.dims[1]), 40}),
                   "the voxel grid of " + std::to_string(grid.dims[0]) + " x " +
                       std::to_string(grid.dims[1]) + " x " + std::to_string(grid.dims[2]) + " cells" +
                       (a.cell > 0 ? " (--cell " + format_number(a.cell) + ")"
                                   : " (--grid " + std::to_string(a.grid) + ")"));
  const VoxelSpans vox = voxelize(mesh, grid, o.histogram.voxelize);
  const auto t1 = std::chrono::steady_clock::now();
  const auto value = std::visit(
      [&](const auto& bin) {
        return ShapeHistogramDescriptor::make_value(shape_histogram(vox, bin, o.histogram));
      },
      desc.binning());
  const auto t2 = std::chrono::steady_clock::now();
  const double t_vox = std::chrono::duration<double>(t1 - t0).count();
  const double t_hist = std::chrono::duration<double>(t2 - t1).count();

  auto to_json = [&](bool with_fine) {
    // Everything printed or written is finite (a mesh near 1e308 overflows the volume).
    json j;
    j["mesh"] = a.mesh;
    j["binning"] = value.binning;
    j["bins"] = value.counts;
    j["occupied"] = value.occupied;
    j["overflow"] = value.overflow;
    j["centre"] = to_json_vec(value.centre);
    j["grid"] = vox.grid.dims;
    j["cell"] = vox.grid.cell;
    j["volume"] = vox.volume();
    j["inside_test"] = vox.used_winding ? "winding" : "closed";
    j["fine_azimuth_bins"] = value.counts[2] * value.fine_per_coarse;
    j["seconds"] = {{"voxelize", t_vox}, {"histogram", t_hist}};
    j["histogram"] = value.coarse;
    if (with_fine) j["fine"] = value.fine;
    check_finite(j);
    return j;
  };
  json j = to_json(false);
  if (!a.output.empty()) {
    const bool as_json = a.output.size() >= 5 && a.output.substr(a.output.size() - 5) == ".json";
    if (as_json) {
      const std::string text = to_json(true).dump() + "\n";
      write_output(
          a.output, [&](std::ostream& os) { os << text; }, std::ios::out);
    } else {
      write_output(a.output, [&](std::ostream& os) { desc.write(os, value); });
    }
  }
  if (a.json) {
    if (!a.output.empty()) j["output"] = a.output;
    print_json(j);
    return;
  }
  auto& out = std::cout;
  out << std::setprecision(6);
  out << a.mesh << ": " << value.binning << " shape histogram, " << value.occupied << " occupied voxels of "
      << vox.grid.dims[0] << "x" << vox.grid.dims[1] << "x" << vox.grid.dims[2] << " (cell " << vox.grid.cell
      << " m, volume " << vox.volume() << " m^3, " << (vox.used_winding ? "winding number" : "closed")
      << ")\n";
  out << "  centre " << value.centre.x() << " " << value.centre.y() << " " << value.centre.z()
      << "; overflow " << value.overflow << " voxels beyond the bins\n";
  out << "  voxelised in " << t_vox * 1e3 << " ms, binned in " << t_hist * 1e3 << " ms\n";
  if (!a.output.empty()) out << "  written to " << a.output << "\n";
}

}  // namespace descry::cli

void register_cmd_histogram(CLI::App& app) {
  auto args = std::make_shared<descry::cli::HistogramArgs>();
  CLI::App* sub =
      app.add_subcommand("histogram", "Volumetric shape histogram SHvr (Huang et al. eq. 1-6) of a mesh");
  sub->add_option("mesh", args->mesh, "mesh file (closed, or use --winding)")->required();
  auto* grid = descry::cli::add_number(sub, "--grid", args->grid, descry::cli::between(1, 4096),
                                       "N_g: voxels per axis over the bounding cube (default 200)");
  descry::cli::add_number(sub, "--cell", args->cell, descry::cli::positive(),
                          "fixed voxel size in metres instead of --grid")
      ->excludes(grid);
  sub->add_option("--bins", args->bins,
                  "bin counts R,T,P (spherical r,theta,phi; shell uses R; sector T,P; "
                  "cylindrical rho,z,phi), default 5,10,20");
  descry::cli::add_number(
      sub, "--rmax", args->rmax, descry::cli::positive(),
      "outer radius of the bins in metres (cylindrical: radius and half-height), default 1.5");
  sub->add_option("--binning", args->binning, "spherical (default), shell, sector or cylindrical")
      ->check(CLI::IsMember({"spherical", "shell", "sector", "cylindrical"}));
  sub->add_flag("--winding", args->winding,
                "generalised winding number inside test (meshes that are not closed)");
  sub->add_flag("--auto-inside", args->automatic, "winding number only if the mesh is not closed");
  sub->add_flag("--scale-normalised", args->scale,
                "fit the bins to the shape (r_max = largest occupied radius)");
  sub->add_option("--up", args->up, "vertical axis X,Y,Z (default 0,0,1)");
  sub->add_option("-o,--output", args->output,
                  "write the descriptor: FILE.json as JSON with SH* ('fine'), any other "
                  "name as descry's binary shvr value");
  sub->add_flag("--json", args->json,
                "machine-readable output: bins, occupied, overflow, centre, histogram (SH "
                "normalised by N_o, flattened r-major), ...");
  sub->callback([args] { descry::cli::run_histogram(*args); });
}
