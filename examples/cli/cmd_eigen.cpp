// SPDX-License-Identifier: MPL-2.0
// `descry eigen MESH [--k K] [--mass voronoi|barycentric] [-o FILE] [--json]`: the k smallest
// Laplace-Beltrami eigenpairs (C phi = lambda R phi, cotangent stiffness, lumped mass).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <descry/io/read_mesh.hpp>
#include <descry/spectral/laplace_beltrami_eigs.hpp>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"

namespace descry::cli {

// --k and --mass are taken as text and checked in the callback, so a bad value is a one-line
// `descry: error:` with exit status 1 like every other bad input (CLI11's own checks exit 105).
struct EigenArgs {
  std::string mesh;
  std::string k = "3";
  std::string mass = "voronoi";
  std::string output;
  bool json = false;
};

/// --k: one integer >= 1. \throws InvalidArgument naming the bad value.
inline int parse_eigen_count(const std::string& text) { return parse_number<int>(text, "--k", at_least(1)); }

/// --mass: voronoi or barycentric (any case). \throws InvalidArgument naming the bad value.
inline MassType parse_mass_type(const std::string& text) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower == "voronoi") return MassType::voronoi;
  if (lower == "barycentric") return MassType::barycentric;
  throw InvalidArgument("--mass: unknown mass '" + text + "' (valid: voronoi, barycentric)");
}

/// Writes the eigenvectors one vertex per line, k numbers per line, full precision.
inline void write_eigenvectors(const std::string& path, const Eigen::MatrixXd& Phi) {
  if (!Phi.allFinite())
    throw NumericalError("the eigenvectors are not all finite numbers; nothing written to " + path);
  write_output(
      path,
      [&](std::ostream& f) {
        f << std::setprecision(17);
        for (Eigen::Index i = 0; i < Phi.rows(); ++i) {
          for (Eigen::Index j = 0; j < Phi.cols(); ++j) f << (j ? " " : "") << Phi(i, j);
          f << "\n";
        }
      },
      std::ios::out);
}

inline void run_eigen(const EigenArgs& a) {
  const int k = parse_eigen_count(a.k);
  const MassType mass = parse_mass_type(a.mass);
  const EigenMesh mesh = read_mesh(a.mesh);
  // The eigenvectors (#V x k doubles) and the solver's Lanczos basis (a few times as many).
  budget().require(ResourceBudget::product({static_cast<std::uint64_t>(num_vertices(mesh)),
                                            static_cast<std::uint64_t>(k) + 20, 4 * sizeof(double)}),
                   "--k " + a.k + " eigenvectors of " + std::to_string(num_vertices(mesh)) + " vertices");
  const auto r = laplace_beltrami_eigs(mesh, {.k = k, .mass = mass});
  json j;
  {
    j["mesh"] = a.mesh;
    j["vertices"] = num_vertices(mesh);
    j["k"] = k;
    j["mass"] = mass == MassType::voronoi ? "voronoi" : "barycentric";
    j["eigenvalues"] = to_json_vec(r.eigenvalues);
    j["converged"] = r.converged;
    j["zero_multiplicity"] = r.zero_multiplicity;
    j["components"] = r.num_components;
    j["output"] = a.output.empty() ? json(nullptr) : json(a.output);
    check_finite(j);
  }
  if (!a.output.empty()) write_eigenvectors(a.output, r.eigenvectors);
  if (a.json) {
    print_json(j);
    return;
  }
  auto& o = std::cout;
  o << std::setprecision(10);
  o << a.mesh << ": " << k << " smallest Laplace-Beltrami eigenvalues (1/m^2, "
    << (mass == MassType::voronoi ? "mixed Voronoi" : "barycentric") << " mass)\n";
  for (Eigen::Index i = 0; i < r.eigenvalues.size(); ++i) o << "  " << i << "  " << r.eigenvalues[i] << "\n";
  o << "  components " << r.num_components << ", zero eigenvalue multiplicity " << r.zero_multiplicity
    << "\n";
  if (!a.output.empty()) o << "  eigenvectors (one vertex per line) written to " << a.output << "\n";
}

}  // namespace descry::cli

void register_cmd_eigen(CLI::App& app) {
  auto args = std::make_shared<descry::cli::EigenArgs>();
  CLI::App* sub = app.add_subcommand(
      "eigen",
      "The k smallest Laplace-Beltrami eigenpairs (cotangent stiffness, lumped mass; R-orthonormal, "
      "ascending, sign: largest entry positive)");
  sub->add_option("mesh", args->mesh, "mesh file (.off, .obj, .ply, .stl)")->required();
  sub->add_option("--k", args->k, "number of eigenpairs, 1 <= K <= #V (default 3)")->type_name("INT");
  sub->add_option("--mass", args->mass, "vertex areas: voronoi (mixed, default) or barycentric")
      ->type_name("TEXT");
  sub->add_option("-o,--output", args->output,
                  "write the eigenvectors: one vertex per line, k numbers per line");
  sub->add_flag("--json", args->json, "machine-readable output on stdout");
  sub->callback([args] { descry::cli::run_eigen(*args); });
}
