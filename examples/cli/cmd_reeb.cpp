// SPDX-License-Identifier: MPL-2.0
// `descry reeb MESH|FOLDER [--morse integral-geodesic|fiedler|height] [--resolution R] [--levels K]
//  [--variant mrg|srg] [--normalization range|hilaga|fixed [--mu-lo L --mu-hi H]] [-o FILE]
//  [--min-leaf-area A] [--threads T] [--json]`: the Reeb graph of a Morse function on a mesh.
//   mrg: Hilaga's multi-resolution region graph, 2^R intervals (or K with --levels), r = 0..R;
//        --min-leaf-area first flattens the finest graph's leaves below that share of the area
//        (reeb/small_leaves.hpp, as the aMRG's min_leaf_area setting);
//   srg: the Spectral Reeb Graph (srg/spectral_reeb_graph.hpp): the contour graph at K levels
//        (default 32), pruned; nodes/edges/endpoints are the pruned skeleton's.
// On a folder of frames (a sequence, as `descry synth sequence` writes it) it reports each frame's
// finest graph (nodes, endpoints) and the topology-flip rate between consecutive frames: the
// share of frame pairs whose finest graphs differ in node or endpoint count (cut stability).
// --normalization fixed there without --mu-lo/--mu-hi takes the sequence's own range of the
// scale-free mu / A^1.5 as the reference shared by all frames.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <descry/core/parallel_for.hpp>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/morse/eigenfunction.hpp>
#include <descry/morse/height.hpp>
#include <descry/morse/integral_geodesic.hpp>
#include <descry/reeb/build_reeb_graph.hpp>
#include <descry/reeb/export.hpp>
#include <descry/reeb/small_leaves.hpp>
#include <descry/sequence/sequence.hpp>
#include <descry/srg/spectral_reeb_graph.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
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
  // The reference of --normalization fixed (scale-free mu / A^1.5); NaN: not given.
  double mu_lo = std::numeric_limits<double>::quiet_NaN(), mu_hi = std::numeric_limits<double>::quiet_NaN();
  double min_leaf_area = 0;
  unsigned threads = 0;
  bool json = false;
};

inline IntegralGeodesicOptions reeb_mu_options(const ReebArgs& a) {
  IntegralGeodesicOptions o;
  o.c = a.mu_coeff;
  o.threads = a.threads;
  if (a.normalization == "hilaga") o.normalization = MuNormalization::hilaga;
  if (a.normalization == "fixed") {
    o.normalization = MuNormalization::fixed;
    o.reference = {a.mu_lo, a.mu_hi};
  }
  return o;
}

/// The raw integral geodesic of one mesh (and its area), with the flags' c and threads.
inline IntegralGeodesicResult reeb_mu_raw(const ReebArgs& a, const EigenMesh& mesh) {
  IntegralGeodesicOptions raw = reeb_mu_options(a);
  raw.normalization = MuNormalization::none;
  return IntegralGeodesic<DijkstraGeodesics>{raw, {}}.compute(mesh);
}

/// The range of the scale-free mu / A^1.5 of a raw integral geodesic.
inline std::pair<double, double> scale_free_range(const IntegralGeodesicResult& r) {
  const VertexField s = IntegralGeodesic<DijkstraGeodesics>::scale_free(r.mu_raw, r.area);
  return {s.minCoeff(), s.maxCoeff()};
}

/// The Morse function's values; for the integral geodesic also the range of the scale-free
/// mu / A^1.5 into `mu_range` when given.
inline VertexField reeb_morse_values(const ReebArgs& a, const EigenMesh& mesh,
                                     std::pair<double, double>* mu_range = nullptr) {
  if (a.morse == "height") return Normalized<HeightFunction>{}.values(mesh);
  if (a.morse == "fiedler") return Normalized<EigenFunction>{}.values(mesh);
  const IntegralGeodesicResult r = reeb_mu_raw(a, mesh);
  if (mu_range) *mu_range = scale_free_range(r);
  return IntegralGeodesic<DijkstraGeodesics>::normalize(r.mu_raw, reeb_mu_options(a), r.area);
}

/// The flags' consistency: --mu-lo/--mu-hi belong to --normalization fixed (both, lo < hi; on
/// one mesh they are required), fixed to the integral geodesic (`a.morse` already resolved).
/// \throws InvalidArgument.
inline void check_reeb_normalization(const ReebArgs& a, bool folder) {
  const bool lo = !std::isnan(a.mu_lo), hi = !std::isnan(a.mu_hi);
  if (a.normalization != "fixed") {
    if (lo || hi)
      throw InvalidArgument(std::string(lo ? "--mu-lo" : "--mu-hi") +
                            ": applies to --normalization fixed only");
    return;
  }
  if (a.morse != "integral-geodesic")
    throw InvalidArgument("--normalization fixed: applies to --morse integral-geodesic only");
  if (lo != hi)
    throw InvalidArgument(std::string("--normalization fixed: ") + (lo ? "--mu-hi" : "--mu-lo") +
                          " is missing (give both or, on a folder, neither)");
  if (!lo && !folder)
    throw InvalidArgument(
        "--normalization fixed: give --mu-lo and --mu-hi (the reference range of mu / A^1.5) on one mesh; a "
        "sequence folder without them uses its own range");
  if (lo && !(a.mu_hi > a.mu_lo))
    throw InvalidArgument("--mu-hi: " + detail::show(a.mu_hi) + " must exceed --mu-lo " +
                          detail::show(a.mu_lo));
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
  Index flattened_leaves = 0;
};

inline ReebSummary run_mrg(const ReebArgs& a, const EigenMesh& mesh, const VertexField& f) {
  ReebGraphOptions o;
  o.resolution = a.resolution;
  if (a.levels > 0) {
    for (int k = 1; k < a.levels; ++k) o.cuts.push_back(static_cast<double>(k) / a.levels);
    if (o.cuts.empty()) o.resolution = 0;
  }
  ReebSummary s;
  FlattenedLeaves fl = flatten_small_leaves(mesh, f, o, {.min_area = a.min_leaf_area});
  s.flattened_leaves = fl.flattened;
  const ReebGraph g = build_reeb_graph(mesh, fl.values, o);
  if (!a.output.empty()) write_reeb_output(a.output, g);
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

/// One frame of a sequence: its finest graph's counts and (integral geodesic) mu / A^1.5 range.
struct ReebFrame {
  Index nodes = 0, endpoints = 0;
  std::pair<double, double> mu_range{0, 0};
};

/// Counts of consecutive frame pairs whose finest graphs differ.
struct ReebFlips {
  std::size_t pairs = 0, nodes = 0, endpoints = 0, either = 0;
  static double rate(std::size_t n, std::size_t pairs) {
    return pairs ? static_cast<double>(n) / pairs : 0.0;
  }
};

inline ReebFlips count_flips(const std::vector<ReebFrame>& f) {
  ReebFlips c;
  for (std::size_t k = 1; k < f.size(); ++k) {
    const bool n = f[k].nodes != f[k - 1].nodes, e = f[k].endpoints != f[k - 1].endpoints;
    ++c.pairs;
    c.nodes += n;
    c.endpoints += e;
    c.either += n || e;
  }
  return c;
}

/// Runs `body`, naming `frame` in the message of any error of the Morse function or the graph.
template <class Body>
void for_frame(const std::filesystem::path& frame, Body&& body) {
  const std::string at = frame.string() + ": ";
  try {
    body();
  } catch (const InvalidMeshError& e) {
    throw InvalidMeshError(at + e.what(), e.elements());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(at + e.what());
  } catch (const ConvergenceError& e) {
    throw ConvergenceError(at + e.what());
  } catch (const NumericalError& e) {
    throw NumericalError(at + e.what());
  }
}

inline void check_finite_values(const VertexField& f, const std::string& morse) {
  for (Index v = 0; v < f.size(); ++v)
    if (!std::isfinite(f[v]))
      throw NumericalError("the Morse function (" + morse + ") is not finite at vertex " + std::to_string(v) +
                           " (a degenerate or too extreme mesh)");
}

/// The finest graph of every frame of `frames`, frames in parallel (each frame's integral geodesic
/// on one thread). With --normalization fixed and no reference, a first pass keeps every frame's
/// raw mu (its memory checked against the budget), the reference `ref` becomes the frames' common
/// range of mu / A^1.5, and a second pass re-reads the meshes and builds the graphs.
inline std::vector<ReebFrame> reeb_frames(ReebArgs one, const std::vector<std::filesystem::path>& frames,
                                          MuReference& ref) {
  const unsigned threads = one.threads;
  one.threads = 1;
  const bool ig = one.morse == "integral-geodesic";
  const bool deferred = one.normalization == "fixed" && std::isnan(one.mu_lo);
  std::vector<ReebFrame> out(frames.size());
  std::vector<std::pair<VertexField, Scalar>> kept(deferred ? frames.size() : 0);  // raw mu, area
  std::mutex m;
  std::uint64_t kept_bytes = 0;
  auto summarise = [&](std::size_t k, const EigenMesh& mesh, const VertexField& f) {
    check_finite_values(f, one.morse);
    const ReebSummary s = one.variant == "srg" ? run_srg(one, mesh, f) : run_mrg(one, mesh, f);
    out[k].nodes = s.nodes;
    out[k].endpoints = s.endpoints;
  };
  descry::detail::parallel_for(frames.size(), threads, [&](std::size_t k) {
    const EigenMesh mesh = read_mesh(frames[k]);
    for_frame(frames[k], [&] {
      if (!deferred) return summarise(k, mesh, reeb_morse_values(one, mesh, ig ? &out[k].mu_range : nullptr));
      IntegralGeodesicResult r = reeb_mu_raw(one, mesh);
      out[k].mu_range = scale_free_range(r);
      kept[k].second = r.area;
      std::lock_guard<std::mutex> lock(m);
      kept_bytes =
          add_bytes(kept_bytes, ResourceBudget::bytes_of(static_cast<std::uint64_t>(r.mu_raw.size()), 8));
      budget().require(kept_bytes,
                       "the integral geodesics of the " + std::to_string(frames.size()) + " frames");
      kept[k].first = std::move(r.mu_raw);
    });
  });
  if (!deferred) return out;
  ref = {out[0].mu_range.first, out[0].mu_range.second};
  for (const ReebFrame& f : out)
    ref = {std::min(ref.lo, f.mu_range.first), std::max(ref.hi, f.mu_range.second)};
  if (!(ref.hi > ref.lo))
    throw NumericalError("--normalization fixed: the frames' mu / A^1.5 is constant (" +
                         detail::show(ref.lo) + "), no range to use as the reference");
  IntegralGeodesicOptions o = reeb_mu_options(one);
  o.reference = ref;
  descry::detail::parallel_for(frames.size(), threads, [&](std::size_t k) {
    const EigenMesh mesh = read_mesh(frames[k]);
    for_frame(frames[k], [&] {
      summarise(k, mesh, IntegralGeodesic<DijkstraGeodesics>::normalize(kept[k].first, o, kept[k].second));
      kept[k] = {};
    });
  });
  return out;
}

/// `descry reeb FOLDER`: every frame's finest graph and the topology-flip rates.
inline void run_reeb_sequence(const ReebArgs& a) {
  if (!a.output.empty())
    throw InvalidArgument("-o: a sequence folder writes no graph file (run reeb on one frame)");
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<std::filesystem::path> frames = list_frames(a.mesh);
  MuReference ref{a.mu_lo, a.mu_hi};
  const std::vector<ReebFrame> f = reeb_frames(a, frames, ref);
  const ReebFlips c = count_flips(f);
  const bool ig = a.morse == "integral-geodesic", fixed = ig && a.normalization == "fixed";
  json j;
  j["sequence"] = a.mesh;
  j["variant"] = a.variant;
  j["morse"] = a.morse;
  if (a.levels > 0)
    j["intervals"] = a.levels;
  else
    j["resolution"] = a.resolution;
  if (ig) j["normalization"] = a.normalization;
  if (a.min_leaf_area > 0) j["min_leaf_area"] = a.min_leaf_area;
  if (fixed) {
    j["mu_reference"] = json::array({ref.lo, ref.hi});
    j["mu_reference_source"] = std::isnan(a.mu_lo) ? "sequence" : "given";
  }
  j["frames"] = f.size();
  j["pairs"] = c.pairs;
  json per = json::array();
  for (std::size_t k = 0; k < f.size(); ++k) {
    json fr;
    fr["file"] = frames[k].filename().string();
    fr["nodes"] = f[k].nodes;
    fr["endpoints"] = f[k].endpoints;
    if (ig) fr["mu_range"] = json::array({f[k].mu_range.first, f[k].mu_range.second});
    per.push_back(fr);
  }
  j["per_frame"] = per;
  auto lo_hi = [&](auto field) {
    Index lo = field(f[0]), hi = lo;
    for (const ReebFrame& x : f) lo = std::min(lo, field(x)), hi = std::max(hi, field(x));
    return json::array({lo, hi});
  };
  j["node_range"] = lo_hi([](const ReebFrame& x) { return x.nodes; });
  j["endpoint_range"] = lo_hi([](const ReebFrame& x) { return x.endpoints; });
  j["flips"] = c.either;
  j["node_flips"] = c.nodes;
  j["endpoint_flips"] = c.endpoints;
  j["flip_rate"] = ReebFlips::rate(c.either, c.pairs);
  j["node_flip_rate"] = ReebFlips::rate(c.nodes, c.pairs);
  j["endpoint_flip_rate"] = ReebFlips::rate(c.endpoints, c.pairs);
  j["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  check_finite(j);
  if (a.json) return print_json(j);
  std::cout << a.mesh << ": " << f.size() << " frames, " << a.variant << " Reeb graph of " << a.morse;
  if (ig) std::cout << " (" << a.normalization << ")";
  std::cout << "\n";
  for (std::size_t k = 0; k < f.size(); ++k)
    std::cout << "  " << frames[k].filename().string() << ": " << f[k].nodes << " nodes, " << f[k].endpoints
              << " endpoints\n";
  if (fixed) std::cout << "  reference mu / A^1.5: [" << ref.lo << ", " << ref.hi << "]\n";
  std::cout << "  nodes " << j["node_range"][0] << "-" << j["node_range"][1] << ", endpoints "
            << j["endpoint_range"][0] << "-" << j["endpoint_range"][1] << "\n  flip rate "
            << j["flip_rate"].get<double>() << " (" << c.either << " of " << c.pairs
            << " consecutive pairs; node " << j["node_flip_rate"].get<double>() << ", endpoint "
            << j["endpoint_flip_rate"].get<double>() << ")\n";
}

inline void run_reeb(const ReebArgs& a) {
  const bool srg = a.variant == "srg";
  if (srg && !a.output.empty() && std::filesystem::path(a.output).extension() == ".json")
    throw InvalidArgument("-o: the srg variant writes .obj or .ply polylines");
  if (srg && a.min_leaf_area > 0) throw InvalidArgument("--min-leaf-area: applies to --variant mrg only");
  // The cuts (one double each) and at least one region node per interval, at every resolution.
  const std::uint64_t intervals =
      a.levels > 0 ? static_cast<std::uint64_t>(a.levels) : (std::uint64_t{1} << a.resolution);
  budget().require(
      ResourceBudget::product({intervals, 8 + 2 * 128}),
      a.levels > 0 ? "--levels " + std::to_string(a.levels) : "--resolution " + std::to_string(a.resolution));
  std::error_code ec;
  const bool folder = std::filesystem::is_directory(a.mesh, ec);
  ReebArgs args = a;
  if (args.morse.empty()) args.morse = srg ? "fiedler" : "integral-geodesic";
  check_reeb_normalization(args, folder);
  if (folder) return run_reeb_sequence(args);
  const EigenMesh mesh = read_mesh(a.mesh);
  const auto t0 = std::chrono::steady_clock::now();
  const VertexField f = reeb_morse_values(args, mesh);
  check_finite_values(f, args.morse);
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
      if (a.min_leaf_area > 0) {
        j["min_leaf_area"] = a.min_leaf_area;
        j["flattened_leaves"] = s.flattened_leaves;
      }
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
  sub->add_option("mesh", args->mesh,
                  "mesh file, or a folder of frames (a sequence: .off/.obj/.ply in natural name order), for "
                  "which it reports each frame's finest graph and the topology-flip rate")
      ->required();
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
                  "mu_N: range ((mu-min)/(max-min), eq. 9, default), hilaga ((mu-min)/max) or fixed "
                  "(clamp((mu/A^1.5 - lo)/(hi - lo), 0, 1) with --mu-lo/--mu-hi; on a folder without "
                  "them, the sequence's own range)")
      ->check(CLI::IsMember({"range", "hilaga", "fixed"}));
  descry::cli::add_number(sub, "--mu-lo", args->mu_lo, descry::cli::any_number(),
                          "fixed: the reference's lower end, in units of the scale-free mu / A^1.5");
  descry::cli::add_number(sub, "--mu-hi", args->mu_hi, descry::cli::any_number(),
                          "fixed: the reference's upper end (> --mu-lo)");
  descry::cli::add_number(
      sub, "--min-leaf-area", args->min_leaf_area, descry::cli::non_negative().below(1),
      "mrg: flatten the finest graph's leaves smaller than this share of the surface area "
      "onto their cut before building (0, the default: off)");
  descry::cli::add_number(sub, "--threads", args->threads, descry::cli::between(0, 1024),
                          "worker threads (default: all cores): the integral geodesic's, or on a folder "
                          "the frames'");
  sub->add_option("-o,--output", args->output,
                  "write the graph: .json (mrg, all resolutions), .obj or .ply (polyline of the finest graph "
                  "or skeleton)");
  sub->add_flag("--json", args->json,
                "machine-readable summary: nodes, edges, loops, components, endpoints, levels; on a folder: "
                "frames, pairs, per_frame (file, nodes, endpoints, mu_range), node_range, endpoint_range, "
                "flips, node_flips, endpoint_flips, flip_rate, node_flip_rate, endpoint_flip_rate");
  sub->callback([args] { descry::cli::run_reeb(*args); });
}
