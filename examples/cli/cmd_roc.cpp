// SPDX-License-Identifier: MPL-2.0
// `descry roc DATABASE --descriptor NAME [--window NT | --windows 0,2,5,9] [--gt-threshold NU]
//  [--exclude-band B | --exclude-window] [--people N] [--motions a,b] [--csv ROC.csv] [--json]`:
// the ROC curve and AUC of a descriptor's self-similarity against ground truth over a whole
// synthetic database (Figure 6 of Huang, Tung et al.), pooled over all people and motions.
//
// DATABASE holds one folder per sequence, DATABASE/<person>/<motion>/ with its frames (any
// depth works: every folder holding mesh files is a sequence). Ground truth per sequence: the
// static matrix d_ij (metres, mean corresponding-vertex distance after removing translation and
// the best rotation about the vertical axis) from <seq>/sequence.json when it has one, else
// computed from the frames by synth::ground_truth_matrix (which needs one connectivity). Binary ground truth
// (eq. 12): similar when d_ij / d_max < NU (d_max: the largest d of the database), or d_ij < M
// metres with --gt-distance M; with a time
// filter the same filter is applied to d first (temporal ground truth; docs/algorithms.md,
// "Ground truth and temporal windows").

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <descry/io/read_mesh.hpp>
#include <descry/sequence/csv.hpp>
#include <descry/sequence/roc.hpp>
#include <descry/synth/ground_truth.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"
#include "sequence_common.hpp"

namespace descry::cli {

/// A sequence folder of a database and its place (person, motion) in it.
struct DatabaseSequence {
  std::filesystem::path dir;
  std::string person, motion;
};

/// Every folder under `root` holding mesh files, in natural order of the relative path.
inline std::vector<DatabaseSequence> find_sequences(const std::filesystem::path& root) {
  std::error_code ec;
  if (!std::filesystem::is_directory(root, ec)) throw IoError(root.string(), "", "not a folder");
  std::vector<DatabaseSequence> out;
  for (auto it = std::filesystem::recursive_directory_iterator(root, ec);
       it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) break;
    if (!it->is_directory() || it.depth() > 3) continue;
    bool has_mesh = false;
    for (const auto& e : std::filesystem::directory_iterator(it->path(), ec)) {
      std::string ext = e.path().extension().string();
      for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      if (e.is_regular_file() && (ext == ".off" || ext == ".obj" || ext == ".ply")) {
        has_mesh = true;
        break;
      }
    }
    if (!has_mesh) continue;
    const auto rel = std::filesystem::relative(it->path(), root);
    DatabaseSequence s{it->path(), "", ""};
    auto p = rel.begin();
    s.person = p != rel.end() ? p->string() : "";
    s.motion = std::distance(rel.begin(), rel.end()) > 1 ? std::next(p)->string() : s.person;
    out.push_back(s);
  }
  if (out.empty()) throw IoError(root.string(), "", "no sequence folders (folders of mesh files) found");
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return natural_less(a.dir.generic_string(), b.dir.generic_string());
  });
  return out;
}

/// The static ground-truth distance matrix of a sequence: from sequence.json if it has one
/// (key ground_truth.distance, or gt_distance), else from the frames' correspondence.
inline Eigen::MatrixXd sequence_ground_truth(const Sequence& seq, const std::filesystem::path& dir) {
  const auto manifest = dir / "sequence.json";
  if (std::filesystem::exists(manifest)) {
    std::ifstream is(manifest);
    json j;
    try {
      j = json::parse(is);
    } catch (const std::exception& e) {
      throw IoError(manifest.string(), "", std::string("invalid JSON: ") + e.what());
    }
    const json* m = nullptr;
    if (j.contains("ground_truth") && j["ground_truth"].is_object() && j["ground_truth"].contains("distance"))
      m = &j["ground_truth"]["distance"];
    else if (j.contains("gt_distance"))
      m = &j["gt_distance"];
    if (m) {
      if (!m->is_array())
        throw IoError(manifest.string(), "", "the ground-truth matrix is not an array of rows");
      const auto n = static_cast<Eigen::Index>(m->size());
      Eigen::MatrixXd D(n, n);
      for (Eigen::Index i = 0; i < n; ++i) {
        if (!(*m)[static_cast<std::size_t>(i)].is_array() ||
            (*m)[static_cast<std::size_t>(i)].size() != static_cast<std::size_t>(n))
          throw IoError(manifest.string(), "", "ground-truth matrix is not square");
        for (Eigen::Index k = 0; k < n; ++k) {
          const json& e = (*m)[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
          if (!e.is_number())
            throw IoError(
                manifest.string(), "",
                "ground-truth entry (" + std::to_string(i) + ", " + std::to_string(k) + ") is not a number");
          D(i, k) = e.get<double>();
        }
      }
      if (static_cast<std::size_t>(n) != seq.size())
        throw IoError(
            manifest.string(), "",
            "ground truth has " + std::to_string(n) + " frames, the folder " + std::to_string(seq.size()));
      return D;
    }
  }
  std::vector<VertexMatrix> frames;
  for (const auto& f : seq.frames()) {
    frames.push_back(read_mesh(f).V);
    if (frames.back().rows() != frames.front().rows())
      throw InvalidArgument(dir.string() +
                            ": frames differ in vertex count; the ground truth needs corresponded "
                            "frames or a sequence.json holding it");
  }
  return synth::ground_truth_matrix(frames);
}

struct RocArgs {
  std::string database;
  DescriptorArgs d;
  int window = 0;
  std::string windows;
  double gt_threshold = 0.1;
  double gt_distance = 0;
  int exclude_band = 0;
  bool exclude_window = false;
  int people = 0;
  std::string motions;
  std::string csv;
  int points = 101;
  bool json = false, dry_run = false, motions_given = false, windows_given = false;
};

inline void run_roc(const RocArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const AnyDescriptor d = make_descriptor(args.d);
  std::vector<int> windows = !args.windows_given
                                 ? std::vector<int>{args.window}
                                 : parse_list<int>(args.windows, "--windows", between(0, max_filter_frames));
  // The resampled curve of every N_t: fpr, tpr and threshold, as doubles and as JSON.
  budget().require(ResourceBudget::product({windows.size(), static_cast<std::uint64_t>(args.points),
                                            3 * (sizeof(double) + 16 + 24)}),
                   "--points " + std::to_string(args.points));
  // Select sequences.
  std::vector<DatabaseSequence> all = find_sequences(args.database), seqs;
  std::vector<std::string> people, motions_keep;
  if (args.motions_given) {
    motions_keep = parse_names(args.motions, "--motions");
    for (const std::string& m : motions_keep)
      if (std::none_of(all.begin(), all.end(), [&](const DatabaseSequence& s) { return s.motion == m; }))
        throw InvalidArgument("--motions: no sequence of motion '" + m + "' in " + args.database);
  }
  for (const auto& s : all) {
    if (std::find(people.begin(), people.end(), s.person) == people.end()) {
      if (args.people > 0 && static_cast<int>(people.size()) >= args.people) continue;
      people.push_back(s.person);
    }
    if (!motions_keep.empty() &&
        std::find(motions_keep.begin(), motions_keep.end(), s.motion) == motions_keep.end())
      continue;
    seqs.push_back(s);
  }
  if (seqs.empty()) throw InvalidArgument("no sequence of the database matches --people / --motions");
  if (args.people > 0 && static_cast<int>(people.size()) < args.people)
    throw InvalidArgument("--people: " + std::to_string(args.people) + " people asked for, " + args.database +
                          " has " + std::to_string(people.size()));
  // The work, predicted from the folders before any frame is read: per sequence its descriptors
  // (one sequence at a time), its matrix and ground truth and their filtered copies.
  {
    WorkPrediction w;
    std::uint64_t largest = 0, matrices = 0;
    for (const auto& s : seqs) {
      const std::uint64_t n = list_frames(s.dir).size();
      w.frames += n;
      w.pairs += ResourceBudget::product({n, n + 1}) / 2;
      largest = std::max(largest, n);
      matrices = add_bytes(matrices, ResourceBudget::product({2, n, n, sizeof(double)}));
    }
    w.extractions = w.frames;
    const std::uint64_t descriptors = ResourceBudget::bytes_of(largest, descriptor_value_bytes(d));
    const std::uint64_t work = ResourceBudget::product({4, largest, largest, sizeof(double)});
    w.bytes = add_bytes(add_bytes(descriptors, matrices), work);
    w.extra["descriptor"] = d.name();
    w.extra["database"] = args.database;
    w.extra["sequences"] = seqs.size();
    w.extra["people"] = people.size();
    w.extra["windows"] = windows;
    if (args.dry_run) {
      w.print(args.json);
      return;
    }
    budget().require(w.bytes, "the matrices and ground truth of " + std::to_string(seqs.size()) +
                                  " sequences (" + std::to_string(w.frames) + " frames)");
  }
  // Descriptors and frame-to-frame matrices, ground truth.
  std::vector<Eigen::MatrixXd> S(seqs.size()), G(seqs.size());
  double t_desc = 0, t_mat = 0;
  std::size_t frames = 0;
  for (std::size_t k = 0; k < seqs.size(); ++k) {
    const Sequence seq = Sequence::from_folder(seqs[k].dir);
    frames += seq.size();
    auto ta = std::chrono::steady_clock::now();
    DescriptorArgs quiet = args.d;
    const auto v = sequence_descriptors(d, seq, quiet);
    t_desc += seconds_since(ta);
    ta = std::chrono::steady_clock::now();
    S[k] = frame_matrix(d, v, nullptr, args.d, seqs[k].person + "/" + seqs[k].motion);
    t_mat += seconds_since(ta);
    G[k] = sequence_ground_truth(seq, seqs[k].dir);
    if (G[k].rows() != S[k].rows())
      throw InvalidArgument(seqs[k].dir.string() + ": ground truth and frames differ in size");
    if (!G[k].allFinite() || (G[k].array() < 0).any())
      throw IoError((seqs[k].dir / "sequence.json").string(), "",
                    "the ground-truth distances are not all finite and >= 0");
    if (!S[k].allFinite())
      throw NumericalError(seqs[k].dir.string() + ": the dissimilarity matrix has non-finite entries");
  }
  const double d_max = database_max_dissimilarity(G);
  if (!(d_max > 0)) throw InvalidArgument("ground truth is zero everywhere: every frame has the same shape");
  // Similar when d / d_max < nu, or d < gt_distance metres when given.
  const double gt_scale = args.gt_distance > 0 ? 1.0 : d_max;
  const double gt_nu = args.gt_distance > 0 ? args.gt_distance : args.gt_threshold;
  json runs = json::array();
  RocCurve first;
  for (int w : windows) {
    const auto tr = std::chrono::steady_clock::now();
    RocAccumulator acc;
    const PairSelection sel{
        .upper_triangle = true,
        .exclude_band = args.exclude_window ? std::max(w, args.exclude_band) : args.exclude_band};
    for (std::size_t k = 0; k < seqs.size(); ++k) {
      const Eigen::MatrixXd St = BoxFilter{w}.apply(S[k]);
      const Eigen::MatrixXd Gt = BoxFilter{w}.apply(G[k]) / gt_scale;
      acc.add(St, classify_similar(Gt, gt_nu), sel);
    }
    const RocCurve full = acc.curve();
    const RocCurve c = full.resampled(static_cast<std::size_t>(args.points));
    json r;
    r["window"] = w;
    r["auc"] = full.auc;
    r["eer"] = full.equal_error_rate();
    r["tpr_at_fpr_0.1"] = full.tpr_at_fpr(0.1);
    r["positives"] = full.positives;
    r["negatives"] = full.negatives;
    r["pairs"] = acc.pairs();
    r["s_max"] = acc.s_max();
    r["exclude_band"] = sel.exclude_band;
    r["fpr"] = c.fpr;
    r["tpr"] = c.tpr;
    r["threshold"] = c.threshold;
    r["roc_seconds"] = seconds_since(tr);
    runs.push_back(r);
    if (runs.size() == 1) first = c;
    if (!args.csv.empty()) {
      std::filesystem::path p = args.csv;
      if (windows.size() > 1)
        p = p.parent_path() / (p.stem().string() + "_nt" + std::to_string(w) + p.extension().string());
      write_csv_columns(p, {"fpr", "tpr", "threshold"}, {c.fpr, c.tpr, c.threshold});
    }
  }
  json j = runs[0];
  j["descriptor"] = d.name();
  j["parameters"] = d.parameters();
  j["database"] = args.database;
  j["sequences"] = seqs.size();
  j["people"] = people.size();
  j["frames"] = frames;
  if (args.gt_distance > 0)
    j["gt_distance"] = args.gt_distance;
  else
    j["gt_threshold"] = args.gt_threshold;
  j["gt_max_distance"] = d_max;
  j["descriptor_seconds"] = t_desc;
  j["matrix_seconds"] = t_mat;
  j["seconds"] = seconds_since(t0);
  if (windows.size() > 1) j["runs"] = runs;
  check_finite(j);
  if (args.json) {
    print_json(j);
    return;
  }
  std::cout << "ROC of " << d.name() << " on " << seqs.size() << " sequences (" << frames << " frames, "
            << people.size() << " people), ground truth "
            << (args.gt_distance > 0 ? "d < " + format_number(args.gt_distance) + " m"
                                     : "d/d_max < " + format_number(args.gt_threshold))
            << "\n";
  for (const auto& r : runs)
    std::cout << "  N_t = " << r["window"] << ": AUC " << r["auc"].get<double>() << ", EER "
              << r["eer"].get<double>() << ", TPR at FPR 0.1 " << r["tpr_at_fpr_0.1"].get<double>() << " ("
              << r["positives"] << " similar / " << r["negatives"] << " dissimilar pairs)\n";
}

}  // namespace descry::cli

void register_cmd_roc(CLI::App& app) {
  auto args = std::make_shared<descry::cli::RocArgs>();
  CLI::App* sub = app.add_subcommand(
      "roc",
      "ROC curve and AUC of a descriptor against the ground truth of a synthetic database (all people and "
      "motions pooled)");
  sub->add_option("database", args->database, "database folder (DATABASE/<person>/<motion>/frames)")
      ->required();
  descry::cli::add_descriptor_options(sub, args->d);
  namespace c = descry::cli;
  auto* win = c::add_number(sub, "--window", args->window, c::between(0, c::max_filter_frames),
                            "temporal filter half-width N_t (eq. 11) for matrix and ground truth");
  sub->add_option("--windows", args->windows,
                  "several N_t at once, e.g. 0,2,5,9 (JSON key runs; descriptors "
                  "and matrices computed once)")
      ->excludes(win)
      ->each([args](const std::string&) { args->windows_given = true; });
  auto* thr =
      c::add_number(sub, "--gt-threshold", args->gt_threshold, c::positive().at_most(1),
                    "ground truth: similar when d / d_max < this (d: mean vertex distance, d_max over the "
                    "database)");
  c::add_number(sub, "--gt-distance", args->gt_distance, c::positive(),
                "ground truth: similar when d < this many metres (instead of --gt-threshold)")
      ->excludes(thr);
  c::add_number(sub, "--exclude-band", args->exclude_band, c::between(-1, c::max_filter_frames),
                "ignore pairs with |i - j| <= this (0: only the diagonal; -1: keep it)");
  sub->add_flag("--exclude-window", args->exclude_window,
                "ignore pairs with |i - j| <= N_t (overlapping windows)");
  c::add_number(sub, "--people", args->people, c::at_least(1), "use only the first N people");
  sub->add_option("--motions", args->motions, "use only these motions, comma separated")
      ->each([args](const std::string&) { args->motions_given = true; });
  sub->add_option("--csv", args->csv,
                  "write the curve (fpr, tpr, threshold); with --windows one file per N_t "
                  "(_ntN suffix)");
  c::add_number(sub, "--points", args->points, c::at_least(2), "points of the resampled curve in JSON/CSV");
  sub->add_flag("--dry-run", args->dry_run,
                "print the predicted work (sequences, frames, descriptor extractions, "
                "matrix pairs, memory) without computing");
  sub->add_flag("--json", args->json,
                "machine-readable output: auc, tpr, fpr, threshold, eer, positives, negatives, "
                "runs (with --windows), timings");
  sub->callback([args] { descry::cli::run_roc(*args); });
}
