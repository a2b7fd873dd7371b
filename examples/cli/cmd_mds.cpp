// SPDX-License-Identifier: MPL-2.0
// `descry mds MESH [--landmarks N] [--backend dijkstra|heat|fmm] [-o canonical.off] [--json]`:
// the MDS canonical form (bending-invariant signature) of a mesh.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <descry/io/read_mesh.hpp>
#include <descry/io/write_mesh.hpp>
#include <descry/mds/canonical_form.hpp>
#include <descry/mds/landmark_mds.hpp>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common.hpp"

namespace descry::cli {

// --landmarks and --backend are checked in the callback, so a bad value is a one-line
// `descry: error:` with exit status 1 like every other bad input (CLI11's own checks exit 105).
struct MdsArgs {
  std::string mesh;
  std::string landmarks;  // empty: automatic, 0: full MDS, > 0: landmark MDS with that many landmarks
  std::string backend = "fmm";
  std::string output;
  bool json = false, dry_run = false, quiet = false, landmarks_given = false;
};

inline const char* mds_method_name(MdsMethod m) {
  return m == MdsMethod::full ? "full" : (m == MdsMethod::landmark ? "landmark" : "automatic");
}

/// What canonical_form will do with these options on a mesh of `nv` vertices, predicted without
/// computing (the rules of mds/canonical_form.hpp and the costs of landmark_mds.hpp).
struct MdsPlan {
  MdsMethod method = MdsMethod::full;
  Index vertices = 0, landmarks = 0, samples = 0;
  std::uint64_t geodesic_queries = 0, bytes = 0;
};

inline MdsPlan plan_mds(const CanonicalFormOptions& o, Index nv, bool json_points) {
  MdsPlan p;
  p.vertices = nv;
  if (nv < 4)
    throw InvalidMeshError("mds: the canonical form needs at least 4 vertices, the mesh has " +
                           std::to_string(nv));
  const auto n = static_cast<std::uint64_t>(nv);
  const bool fits = full_mds_bytes(static_cast<std::size_t>(nv)) <= o.max_bytes;
  p.method = o.method;
  if (p.method == MdsMethod::automatic)
    p.method = (nv <= o.full_limit && fits) ? MdsMethod::full : MdsMethod::landmark;
  // The mesh's own fields: positions, the distance field of a query, the result points.
  std::uint64_t b = ResourceBudget::product({n, 8 * sizeof(double)});
  if (p.method == MdsMethod::full) {
    p.samples = o.keep_points;
    p.geodesic_queries = 1 + static_cast<std::uint64_t>(p.samples) + n;  // connectivity, samples, all sources
    b = add_bytes(b, full_mds_bytes(static_cast<std::size_t>(nv)));
  } else {
    p.landmarks = o.landmarks;
    if (p.landmarks < 4 || p.landmarks > nv)
      throw InvalidArgument("--landmarks: landmarks " + std::to_string(p.landmarks) + " outside [4, " +
                            std::to_string(nv) + "] (landmark MDS of a " + std::to_string(nv) +
                            "-vertex mesh)");
    p.samples = std::max(p.landmarks, o.keep_points);
    const LandmarkMdsOptions lo;
    const auto rows =
        distance_matrix_bytes(static_cast<std::size_t>(p.landmarks), static_cast<std::size_t>(nv));
    p.geodesic_queries = 1 + static_cast<std::uint64_t>(p.samples) +
                         static_cast<std::uint64_t>(p.landmarks) * (rows <= lo.row_cache_bytes ? 1 : 2);
    const unsigned threads = o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency());
    b = add_bytes(b,
                  landmark_mds_bytes(static_cast<std::size_t>(p.landmarks), n, threads, lo.row_cache_bytes));
  }
  if (json_points) b = add_bytes(b, json_numbers_bytes(3 * n));
  p.bytes = b;
  return p;
}

inline void run_mds(const MdsArgs& a) {
  CanonicalFormOptions o;
  o.backend = parse_geodesic_method(a.backend);
  o.max_bytes = static_cast<std::size_t>(std::min<std::uint64_t>(budget().bytes, SIZE_MAX));
  if (a.landmarks_given) {
    const Index n = parse_number<Index>(a.landmarks, "--landmarks", non_negative());
    if (n == 0) o.method = MdsMethod::full;
    if (n > 0) {
      o.method = MdsMethod::landmark;
      o.landmarks = n;
    }
  }
  const EigenMesh mesh = read_mesh(a.mesh);
  const Index nv = num_vertices(mesh);
  const MdsPlan plan = plan_mds(o, nv, a.json);
  const std::string what =
      mds_method_name(plan.method) + std::string(" MDS of ") + std::to_string(nv) + " vertices";
  if (a.dry_run) {
    json j;
    j["dry_run"] = true;
    j["mesh"] = a.mesh;
    j["vertices"] = nv;
    j["faces"] = num_faces(mesh);
    j["backend"] = geodesic_method_name(o.backend);
    j["method"] = mds_method_name(plan.method);
    j["landmarks"] = plan.landmarks;
    j["samples"] = plan.samples;
    j["geodesic_queries"] = plan.geodesic_queries;
    j["geodesic_vertex_visits"] =
        ResourceBudget::product({plan.geodesic_queries, static_cast<std::uint64_t>(nv)});
    j["predicted_bytes"] = plan.bytes;
    j["predicted_memory"] = ResourceBudget::human(plan.bytes);
    j["memory_budget"] = ResourceBudget::human(budget().bytes);
    j["within_budget"] = plan.bytes <= budget().bytes;
    if (a.json) {
      print_json(j);
      return;
    }
    std::cout << a.mesh << ": dry run: " << what << " from " << geodesic_method_name(o.backend)
              << " geodesics";
    if (plan.landmarks) std::cout << ", " << plan.landmarks << " landmarks";
    std::cout << "; " << plan.geodesic_queries << " single-source geodesic queries over " << nv
              << " vertices; about " << ResourceBudget::human(plan.bytes) << " (budget "
              << ResourceBudget::human(budget().bytes) << ")\n";
    return;
  }
  budget().require(plan.bytes, what + (a.landmarks.empty() ? "" : " (--landmarks " + a.landmarks + ")"));
  const auto t0 = std::chrono::steady_clock::now();
  CanonicalForm cf;
  {
    ProgressTicker ticker("mds: " + what + ", " + std::to_string(plan.geodesic_queries) + " geodesic queries",
                          !a.quiet);
    cf = canonical_form(mesh, o);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!cf.points.allFinite())
    throw NumericalError("the canonical form has non-finite coordinates (a degenerate mesh)");

  if (!a.output.empty()) {
    // The canonical form as a mesh: same faces, embedded positions (all vertices are kept).
    EigenMesh out;
    out.V = cf.points;
    out.F = mesh.F;
    write_mesh(a.output, out);
  }
  const MdsResult& r = cf.mds;
  {
    json j;
    j["backend"] = geodesic_method_name(cf.backend);
    j["method"] = mds_method_name(cf.method_used);
    // The canonical form itself: one [x, y, z] (metres) per row of cf.vertices, i.e. per mesh
    // vertex in vertex order.
    json pts = json::array();
    for (Eigen::Index i = 0; i < cf.points.rows(); ++i)
      pts.push_back({cf.points(i, 0), cf.points(i, 1), cf.points(i, 2)});
    j["points"] = std::move(pts);
    j["vertices"] = cf.points.rows();
    j["landmarks"] = cf.landmarks.size();
    j["eigenvalues"] = to_json_vec(r.eigenvalues);
    j["negative_eigenvalues"] = to_json_vec(r.negative_eigenvalues);
    j["stress"] = r.stress;
    j["strain"] = r.strain;
    j["non_euclidean"] = r.non_euclidean;
    if (r.negative_mass >= 0) j["negative_mass"] = r.negative_mass;
    j["seconds"] = seconds;
    if (!a.output.empty()) j["output"] = a.output;
    check_finite(j);
    if (a.json) {
      print_json(j);
      return;
    }
  }
  auto& os = std::cout;
  os << std::setprecision(6);
  os << a.mesh << ": " << mds_method_name(cf.method_used) << " MDS canonical form of " << cf.points.rows()
     << " points from " << geodesic_method_name(cf.backend) << " geodesics";
  if (!cf.landmarks.empty()) os << " (" << cf.landmarks.size() << " landmarks)";
  os << ", " << seconds << " s\n";
  os << "  eigenvalues " << r.eigenvalues[0] << " " << r.eigenvalues[1] << " " << r.eigenvalues[2] << " m^2";
  if (r.negative_eigenvalues.size()) os << ", most negative " << r.negative_eigenvalues[0] << " m^2";
  os << "\n  stress (Kruskal-1) " << r.stress << ", strain |B - XX^T|/|B| " << r.strain << ", non-Euclidean "
     << r.non_euclidean << "\n";
  if (!a.output.empty()) os << "  canonical mesh written to " << a.output << "\n";
}

}  // namespace descry::cli

void register_cmd_mds(CLI::App& app) {
  auto args = std::make_shared<descry::cli::MdsArgs>();
  CLI::App* sub = app.add_subcommand("mds",
                                     "MDS canonical form (Elad & Kimmel): geodesic distances embedded in R^3 "
                                     "by classical or landmark MDS, centred on its principal axes");
  sub->add_option("mesh", args->mesh, "mesh file (one connected component)")->required();
  sub->add_option(
         "--landmarks", args->landmarks,
         "landmark MDS with N farthest-point landmarks (4 <= N <= #V); 0 = full MDS; default: full up to "
         "2000 vertices, else 150 landmarks")
      ->type_name("INT")
      ->each([args](const std::string&) { args->landmarks_given = true; });
  sub->add_option("--backend", args->backend, "geodesic backend: fmm (default), dijkstra or heat");
  sub->add_option("-o,--output", args->output,
                  "write the canonical form as a mesh (same faces), e.g. canonical.off");
  sub->add_flag("--dry-run", args->dry_run,
                "print the predicted work (method, landmarks, geodesic queries, memory) "
                "without computing");
  sub->add_flag("--quiet", args->quiet, "no progress on stderr");
  sub->add_flag("--json", args->json,
                "machine-readable output: points (the canonical form, [x, y, z] per vertex), "
                "vertices (their count), eigenvalues, stress, strain, ...");
  sub->callback([args] { descry::cli::run_mds(*args); });
}
