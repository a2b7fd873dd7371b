// SPDX-License-Identifier: MPL-2.0
// `descry roc DATABASE --descriptor NAME [--window NT | --windows 0,2,5,9] [--gt-threshold NU]
//  [--gt-thresholds 0.02,0.1 --gt-distances 0.01,0.05] [--exclude-band B | --exclude-window]
//  [--people N | 7-13 | 0,2,5] [--motions a,b] [--pairs within|cross|all] [--csv ROC.csv] [--json]`:
// the ROC curve and AUC of a descriptor's self-similarity against ground truth over a whole
// synthetic database (Figure 6 of Huang, Tung et al.), pooled over all people and motions.
// --pairs cross evaluates instead every pair of frames of two different motions of one person
// (ground truth from the corresponded vertices, d_max over the evaluated pairs); the levels of
// --gt-thresholds / --gt-distances are evaluated for every N_t from the same matrices.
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

/// The vertices of every frame of a sequence, for a ground truth from the frames' correspondence.
/// \throws InvalidArgument "DIR: frames differ in vertex count; WHY" when they are not corresponded.
inline std::vector<VertexMatrix> sequence_vertices(const Sequence& seq, const std::filesystem::path& dir,
                                                   const std::string& why) {
  std::vector<VertexMatrix> frames;
  for (const auto& f : seq.frames()) {
    frames.push_back(read_mesh(f).V);
    if (frames.back().rows() != frames.front().rows())
      throw InvalidArgument(dir.string() + ": frames differ in vertex count; " + why);
  }
  return frames;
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
  return synth::ground_truth_matrix(sequence_vertices(
      seq, dir, "the ground truth needs corresponded frames or a sequence.json holding it"));
}

/// The people `--people` chooses, as indices into the database's people (their folders in
/// natural order): "N" the first N people; otherwise a comma-separated list of indices and
/// inclusive ranges ("7-13", "0,2,5", "0-2,9"), each person at most once.
/// \throws InvalidArgument naming --people for a malformed value, an empty range, a repeated
/// person or an index beyond the database's `count` people.
inline std::vector<int> parse_people(const std::string& s, int count, const std::string& database) {
  std::vector<int> out;
  if (s.empty() || s.find_first_of(",-") == std::string::npos || s[0] == '-' || s[0] == '+') {
    const int n = parse_number<int>(s, "--people", at_least(1));
    if (n > count)
      throw InvalidArgument("--people: " + std::to_string(n) + " people asked for, " + database + " has " +
                            std::to_string(count));
    for (int i = 0; i < n; ++i) out.push_back(i);
    return out;
  }
  const Range index = between(0, std::max(count - 1, 0));
  const std::string in = " (in '" + s + "'; " + database + " has " + std::to_string(count) +
                         " people, indices 0-" + std::to_string(count - 1) + ")";
  for (const std::string& tok : parse_names(s, "--people")) {
    const std::size_t dash = tok.find('-');
    int a = 0, b = 0;
    try {
      a = parse_number<int>(tok.substr(0, dash), "--people", index);
      b = dash == std::string::npos ? a : parse_number<int>(tok.substr(dash + 1), "--people", index);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(e.what() + in);
    }
    if (b < a)
      throw InvalidArgument("--people: the range '" + tok + "' is empty (its start is above its end)");
    for (int i = a; i <= b; ++i) {
      if (std::find(out.begin(), out.end(), i) != out.end())
        throw InvalidArgument("--people: person " + std::to_string(i) + " is chosen twice in '" + s + "'");
      out.push_back(i);
    }
  }
  return out;
}

/// One ground-truth level of a sweep: similar when d / d_max < value, or d < value metres.
struct GtLevel {
  bool metres = false;
  double value = 0;
};

/// Which frame pairs are evaluated: within one sequence (the paper's protocol, the default),
/// across the motions of one person, or both.
enum class PairSet { within, cross, all };

struct RocArgs {
  std::string database;
  DescriptorArgs d;
  int window = 0;
  std::string windows;
  double gt_threshold = 0.1;
  double gt_distance = 0;
  std::string gt_thresholds, gt_distances;
  int exclude_band = 0;
  bool exclude_window = false;
  std::string people;
  std::string motions;
  std::string pairs = "within";
  std::string csv;
  int points = 101;
  bool json = false, dry_run = false, motions_given = false, windows_given = false, people_given = false;
  bool gt_thresholds_given = false, gt_distances_given = false, pairs_given = false;
};

/// A (dissimilarity, ground truth) matrix pair: one sequence's self-similarity, or the frames of
/// one motion against another motion of the same person (`cross`: every entry counts).
struct RocBlock {
  Eigen::MatrixXd S, G;
  bool cross = false;
};

/// The sequences of the chosen people and motions, and the chosen people's names.
struct RocSelection {
  std::vector<DatabaseSequence> seqs;
  std::vector<std::string> people;
  bool listed = false;  // --people given as indices or ranges
};

inline RocSelection select_sequences(const RocArgs& args) {
  const std::vector<DatabaseSequence> all = find_sequences(args.database);
  std::vector<std::string> everyone, motions_keep;
  for (const auto& s : all)
    if (std::find(everyone.begin(), everyone.end(), s.person) == everyone.end()) everyone.push_back(s.person);
  if (args.motions_given) {
    motions_keep = parse_names(args.motions, "--motions");
    for (const std::string& m : motions_keep)
      if (std::none_of(all.begin(), all.end(), [&](const DatabaseSequence& s) { return s.motion == m; }))
        throw InvalidArgument("--motions: no sequence of motion '" + m + "' in " + args.database);
  }
  RocSelection r;
  std::vector<int> chosen;
  if (args.people_given) {
    r.listed = args.people.find_first_of(",-") != std::string::npos && args.people[0] != '-' &&
               args.people[0] != '+';
    chosen = parse_people(args.people, static_cast<int>(everyone.size()), args.database);
  } else {
    for (int i = 0; i < static_cast<int>(everyone.size()); ++i) chosen.push_back(i);
  }
  for (int i : chosen) r.people.push_back(everyone[static_cast<std::size_t>(i)]);
  for (const auto& s : all) {
    if (std::find(r.people.begin(), r.people.end(), s.person) == r.people.end()) continue;
    if (!motions_keep.empty() &&
        std::find(motions_keep.begin(), motions_keep.end(), s.motion) == motions_keep.end())
      continue;
    r.seqs.push_back(s);
  }
  if (r.seqs.empty()) throw InvalidArgument("no sequence of the database matches --people / --motions");
  return r;
}

/// The ground-truth levels of --gt-thresholds and --gt-distances, in that order.
inline std::vector<GtLevel> gt_levels(const RocArgs& args) {
  std::vector<GtLevel> out;
  if (args.gt_thresholds_given)
    for (double v : parse_list<double>(args.gt_thresholds, "--gt-thresholds", positive().at_most(1)))
      out.push_back({false, v});
  if (args.gt_distances_given)
    for (double v : parse_list<double>(args.gt_distances, "--gt-distances", positive()))
      out.push_back({true, v});
  return out;
}

inline PairSet pair_set(const RocArgs& args) {
  if (args.pairs == "cross") return PairSet::cross;
  if (args.pairs == "all") return PairSet::all;
  return PairSet::within;
}

/// Index ranges [begin, end) of the sequences of each person (contiguous: seqs are sorted by path
/// and the person is its first component).
inline std::vector<std::pair<std::size_t, std::size_t>> person_groups(
    const std::vector<DatabaseSequence>& seqs) {
  std::vector<std::pair<std::size_t, std::size_t>> g;
  for (std::size_t k = 0; k < seqs.size(); ++k)
    if (g.empty() || seqs[g.back().first].person != seqs[k].person)
      g.push_back({k, k + 1});
    else
      g.back().second = k + 1;
  return g;
}

/// The work of a run predicted from the folders before any frame is read: per sequence its
/// descriptors (one sequence at a time; one person at a time with cross pairs), its matrix and
/// ground truth and their filtered copies; cross pairs add a matrix pair per two motions of a
/// person and the person's vertices. Prints it for --dry-run (returns false), else checks it
/// against the budget (returns true).
inline bool predict_roc_work(const RocArgs& args, const AnyDescriptor& d, const RocSelection& sel,
                             const std::vector<int>& windows, std::size_t levels) {
  const PairSet ps = pair_set(args);
  WorkPrediction w;
  std::uint64_t largest = 0, matrices = 0, group_frames = 0, scores = 0;
  std::vector<std::uint64_t> n(sel.seqs.size());
  for (std::size_t k = 0; k < sel.seqs.size(); ++k) {
    n[k] = list_frames(sel.seqs[k].dir).size();
    w.frames += n[k];
    largest = std::max(largest, n[k]);
    if (ps != PairSet::cross) {
      w.pairs += ResourceBudget::product({n[k], n[k] + 1}) / 2;
      matrices = add_bytes(matrices, ResourceBudget::product({2, n[k], n[k], sizeof(double)}));
    }
  }
  if (ps != PairSet::within)
    for (const auto& [b, e] : person_groups(sel.seqs)) {
      std::uint64_t f = 0;
      for (std::size_t a = b; a < e; ++a) {
        f += n[a];
        for (std::size_t c = a + 1; c < e; ++c) {
          if (sel.seqs[a].motion == sel.seqs[c].motion) continue;
          w.pairs += ResourceBudget::product({n[a], n[c]});
          matrices = add_bytes(matrices, ResourceBudget::product({2, n[a], n[c], sizeof(double)}));
        }
      }
      group_frames = std::max(group_frames, f);
    }
  w.extractions = w.frames;
  const std::uint64_t descriptors =
      ResourceBudget::bytes_of(std::max(largest, group_frames), descriptor_value_bytes(d));
  const std::uint64_t work = ResourceBudget::product({4, largest, largest, sizeof(double)});
  w.bytes = add_bytes(add_bytes(descriptors, matrices), work);
  if (ps != PairSet::within)  // the vertices of one person's frames, for the cross ground truth
    w.bytes = add_bytes(w.bytes, ResourceBudget::product({group_frames, 1u << 16}));
  if (levels > 0) scores = ResourceBudget::product({levels, w.pairs, sizeof(double) + 1});
  w.bytes = add_bytes(w.bytes, scores);
  w.extra["descriptor"] = d.name();
  w.extra["database"] = args.database;
  w.extra["sequences"] = sel.seqs.size();
  w.extra["people"] = sel.people.size();
  w.extra["windows"] = windows;
  if (args.pairs_given) w.extra["pair_set"] = args.pairs;
  if (args.dry_run) {
    w.print(args.json);
    return false;
  }
  budget().require(w.bytes, "the matrices and ground truth of " + std::to_string(sel.seqs.size()) +
                                " sequences (" + std::to_string(w.frames) + " frames)");
  return true;
}

/// Checks one block's matrices; `where` names the sequence(s) in messages.
inline void check_block(const RocBlock& b, const std::string& where, const std::string& gt_file) {
  if (b.G.rows() != b.S.rows() || b.G.cols() != b.S.cols())
    throw InvalidArgument(where + ": ground truth and frames differ in size");
  if (!b.G.allFinite() || (b.G.array() < 0).any())
    throw IoError(gt_file, "", "the ground-truth distances are not all finite and >= 0");
  if (!b.S.allFinite()) throw NumericalError(where + ": the dissimilarity matrix has non-finite entries");
}

/// The matrices of the chosen pair set, person by person; timings and frame count added to the
/// out-parameters.
inline std::vector<RocBlock> roc_blocks(const RocArgs& args, const AnyDescriptor& d,
                                        const std::vector<DatabaseSequence>& seqs, double& t_desc,
                                        double& t_mat, std::size_t& frames) {
  const PairSet ps = pair_set(args);
  std::vector<RocBlock> blocks;
  for (const auto& [b, e] : person_groups(seqs)) {
    std::vector<std::vector<AnyDescriptorValue>> values(e - b);
    std::vector<std::vector<VertexMatrix>> vertices(e - b);
    for (std::size_t k = b; k < e; ++k) {
      const Sequence seq = Sequence::from_folder(seqs[k].dir);
      frames += seq.size();
      auto ta = std::chrono::steady_clock::now();
      DescriptorArgs quiet = args.d;
      auto v = sequence_descriptors(d, seq, quiet);
      t_desc += seconds_since(ta);
      if (ps != PairSet::cross) {
        ta = std::chrono::steady_clock::now();
        RocBlock blk;
        blk.S = frame_matrix(d, v, nullptr, args.d, seqs[k].person + "/" + seqs[k].motion);
        t_mat += seconds_since(ta);
        blk.G = sequence_ground_truth(seq, seqs[k].dir);
        check_block(blk, seqs[k].dir.string(), (seqs[k].dir / "sequence.json").string());
        blocks.push_back(std::move(blk));
      }
      if (ps != PairSet::within) {
        values[k - b] = std::move(v);
        vertices[k - b] = sequence_vertices(seq, seqs[k].dir, "--pairs cross needs corresponded frames");
      }
    }
    if (ps == PairSet::within) continue;
    for (std::size_t a = b; a < e; ++a)
      for (std::size_t c = a + 1; c < e; ++c) {
        if (seqs[a].motion == seqs[c].motion) continue;
        const std::string where = seqs[a].dir.string() + " x " + seqs[c].motion;
        if (vertices[a - b].front().rows() != vertices[c - b].front().rows())
          throw InvalidArgument(where +
                                ": the two motions differ in vertex count; --pairs cross needs frames "
                                "corresponded across the motions of a person");
        const auto ta = std::chrono::steady_clock::now();
        RocBlock blk;
        blk.cross = true;
        blk.S = frame_matrix(d, values[a - b], &values[c - b], args.d,
                             seqs[a].person + "/" + seqs[a].motion + " x " + seqs[c].motion);
        t_mat += seconds_since(ta);
        blk.G = synth::ground_truth_matrix(vertices[a - b], vertices[c - b]);
        check_block(blk, where, seqs[a].dir.string());
        blocks.push_back(std::move(blk));
      }
  }
  if (blocks.empty())
    throw InvalidArgument("--pairs " + args.pairs + ": no person has two motions among the chosen sequences");
  return blocks;
}

/// One ground-truth level's summary; without auc, eer and tpr_at_fpr_0.1 (and with `undefined`
/// saying why) when the level leaves one class empty.
inline json level_json(const GtLevel& l, const RocAccumulator& acc) {
  json e;
  e[l.metres ? "gt_distance" : "gt_threshold"] = l.value;
  const auto pos = acc.positives();
  const auto neg = static_cast<std::int64_t>(acc.pairs()) - pos;
  e["positives"] = pos;
  e["negatives"] = neg;
  if (pos == 0 || neg == 0) {  // no curve: the keys are left out (never null or NaN)
    e["undefined"] = pos == 0 ? "no similar pair at this level" : "no dissimilar pair at this level";
    return e;
  }
  const RocCurve c = acc.curve();
  e["auc"] = c.auc;
  e["eer"] = c.equal_error_rate();
  e["tpr_at_fpr_0.1"] = c.tpr_at_fpr(0.1);
  return e;
}

/// The JSON of one N_t: the main ground truth's curve and, with a sweep, its levels.
inline json roc_window(const RocArgs& args, const std::vector<RocBlock>& blocks, int w, double d_max,
                       const std::vector<GtLevel>& levels, RocCurve& resampled) {
  // Similar when d / d_max < nu, or d < gt_distance metres when given.
  const double gt_scale = args.gt_distance > 0 ? 1.0 : d_max;
  const double gt_nu = args.gt_distance > 0 ? args.gt_distance : args.gt_threshold;
  const auto tr = std::chrono::steady_clock::now();
  RocAccumulator acc;
  std::vector<RocAccumulator> level_acc(levels.size());
  const PairSelection within{
      .upper_triangle = true,
      .exclude_band = args.exclude_window ? std::max(w, args.exclude_band) : args.exclude_band};
  const PairSelection cross{.upper_triangle = false, .exclude_band = -1};
  for (const RocBlock& b : blocks) {
    const PairSelection& sel = b.cross ? cross : within;
    const Eigen::MatrixXd St = BoxFilter{w}.apply(b.S);
    const Eigen::MatrixXd Gf = BoxFilter{w}.apply(b.G);
    acc.add(St, classify_similar(Gf / gt_scale, gt_nu), sel);
    for (std::size_t l = 0; l < levels.size(); ++l)
      level_acc[l].add(St, classify_similar(levels[l].metres ? Gf : Gf / d_max, levels[l].value), sel);
  }
  const RocCurve full = acc.curve();
  resampled = full.resampled(static_cast<std::size_t>(args.points));
  json r;
  r["window"] = w;
  r["auc"] = full.auc;
  r["eer"] = full.equal_error_rate();
  r["tpr_at_fpr_0.1"] = full.tpr_at_fpr(0.1);
  r["positives"] = full.positives;
  r["negatives"] = full.negatives;
  r["pairs"] = acc.pairs();
  r["s_max"] = acc.s_max();
  r["exclude_band"] = within.exclude_band;
  r["fpr"] = resampled.fpr;
  r["tpr"] = resampled.tpr;
  r["threshold"] = resampled.threshold;
  if (!levels.empty()) {
    json t = json::array();
    for (std::size_t l = 0; l < levels.size(); ++l) t.push_back(level_json(levels[l], level_acc[l]));
    r["thresholds"] = t;
  }
  r["roc_seconds"] = seconds_since(tr);
  return r;
}

/// The text report of a run.
inline void print_roc_text(const RocArgs& args, const json& j, const json& runs, std::size_t frames) {
  std::cout << "ROC of " << j["descriptor"].get<std::string>() << " on " << j["sequences"] << " sequences ("
            << frames << " frames, " << j["people"] << " people), ground truth "
            << (args.gt_distance > 0 ? "d < " + format_number(args.gt_distance) + " m"
                                     : "d/d_max < " + format_number(args.gt_threshold))
            << (args.pairs_given ? ", pairs " + args.pairs : std::string()) << "\n";
  for (const auto& r : runs) {
    std::cout << "  N_t = " << r["window"] << ": AUC " << r["auc"].get<double>() << ", EER "
              << r["eer"].get<double>() << ", TPR at FPR 0.1 " << r["tpr_at_fpr_0.1"].get<double>() << " ("
              << r["positives"] << " similar / " << r["negatives"] << " dissimilar pairs)\n";
    if (!r.contains("thresholds")) continue;
    for (const auto& t : r["thresholds"]) {
      std::cout << "    "
                << (t.contains("gt_distance") ? "d < " + format_number(t["gt_distance"].get<double>()) + " m"
                                              : "d/d_max < " + format_number(t["gt_threshold"].get<double>()))
                << ": ";
      if (!t.contains("auc"))
        std::cout << "no AUC, " << t["undefined"].get<std::string>();
      else
        std::cout << "AUC " << t["auc"].get<double>() << ", EER " << t["eer"].get<double>();
      std::cout << " (" << t["positives"] << " similar / " << t["negatives"] << " dissimilar pairs)\n";
    }
  }
}

inline void run_roc(const RocArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const AnyDescriptor d = make_descriptor(args.d);
  std::vector<int> windows = !args.windows_given
                                 ? std::vector<int>{args.window}
                                 : parse_list<int>(args.windows, "--windows", between(0, max_filter_frames));
  const std::vector<GtLevel> levels = gt_levels(args);
  // The resampled curve of every N_t: fpr, tpr and threshold, as doubles and as JSON.
  budget().require(ResourceBudget::product({windows.size(), static_cast<std::uint64_t>(args.points),
                                            3 * (sizeof(double) + 16 + 24)}),
                   "--points " + std::to_string(args.points));
  const RocSelection sel = select_sequences(args);
  if (!predict_roc_work(args, d, sel, windows, levels.size())) return;
  double t_desc = 0, t_mat = 0;
  std::size_t frames = 0;
  const std::vector<RocBlock> blocks = roc_blocks(args, d, sel.seqs, t_desc, t_mat, frames);
  double d_max = 0;
  for (const RocBlock& b : blocks) d_max = std::max(d_max, database_max_dissimilarity({&b.G, 1}));
  if (!(d_max > 0)) throw InvalidArgument("ground truth is zero everywhere: every frame has the same shape");
  json runs = json::array();
  for (int w : windows) {
    RocCurve c;
    runs.push_back(roc_window(args, blocks, w, d_max, levels, c));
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
  j["sequences"] = sel.seqs.size();
  j["people"] = sel.people.size();
  if (sel.listed) j["people_chosen"] = sel.people;
  if (args.pairs_given) j["pair_set"] = args.pairs;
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
  print_roc_text(args, j, runs, frames);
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
  sub->add_option("--people", args->people,
                  "people to use: N = the first N; or indices (0-based, folders in natural order) and "
                  "inclusive ranges, e.g. 7-13 or 0,2,5 or 0-2,9")
      ->each([args](const std::string&) { args->people_given = true; });
  sub->add_option("--motions", args->motions, "use only these motions, comma separated")
      ->each([args](const std::string&) { args->motions_given = true; });
  sub->add_option("--gt-thresholds", args->gt_thresholds,
                  "also evaluate these ground-truth levels d / d_max < nu, e.g. 0.02,0.05,0.1,0.2 (JSON key "
                  "thresholds in every run; descriptors and matrices computed once)")
      ->each([args](const std::string&) { args->gt_thresholds_given = true; });
  sub->add_option(
         "--gt-distances", args->gt_distances,
         "also evaluate these absolute levels d < M metres, e.g. 0.01,0.02,0.05,0.1 (key thresholds)")
      ->each([args](const std::string&) { args->gt_distances_given = true; });
  sub->add_option("--pairs", args->pairs,
                  "frame pairs evaluated: within (default: the frames of one sequence), cross (frames of two "
                  "different motions of one person, all of them) or all (both)")
      ->check(CLI::IsMember({"within", "cross", "all"}))
      ->each([args](const std::string&) { args->pairs_given = true; });
  sub->add_option("--csv", args->csv,
                  "write the curve (fpr, tpr, threshold); with --windows one file per N_t "
                  "(_ntN suffix)");
  c::add_number(sub, "--points", args->points, c::at_least(2), "points of the resampled curve in JSON/CSV");
  sub->add_flag("--dry-run", args->dry_run,
                "print the predicted work (sequences, frames, descriptor extractions, "
                "matrix pairs, memory) without computing");
  sub->add_flag("--json", args->json,
                "machine-readable output: auc, tpr, fpr, threshold, eer, positives, negatives, "
                "runs (with --windows), thresholds (with --gt-thresholds/--gt-distances), timings");
  sub->callback([args] { descry::cli::run_roc(*args); });
}
