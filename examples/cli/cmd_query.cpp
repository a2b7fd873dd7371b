// SPDX-License-Identifier: MPL-2.0
// `descry query SEQ --frame I [--target SEQ_T] --descriptor NAME [--window NT] [--threshold T]
//  [--separation S] [--csv CURVE.csv] [--json]`: the similarity curve of one query frame against a
// sequence and its thresholded local minima (Figure 7 of Huang, Tung et al.).

#include <CLI/CLI.hpp>
#include <descry/sequence/csv.hpp>
#include <descry/sequence/query.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "common.hpp"
#include "sequence_common.hpp"

namespace descry::cli {

struct QueryArgs {
  std::string seq, target;
  int frame = 0;
  DescriptorArgs d;
  FilterArgs filter;
  QueryOptions q;
  std::string csv;
  bool json = false;
};

inline void run_query(const QueryArgs& args) {
  const AnyDescriptor d = make_descriptor(args.d);
  const Sequence sq = Sequence::from_folder(args.seq);
  if (args.frame < 0 || static_cast<std::size_t>(args.frame) >= sq.size())
    throw InvalidArgument("--frame " + std::to_string(args.frame) + " is outside the query sequence (0.." +
                          std::to_string(sq.size() - 1) + ")");
  const Sequence st = args.target.empty() ? sq : Sequence::from_folder(args.target);
  // Only the query frame's temporal window is needed: rows [frame - K, frame + K] against all
  // target frames; the truncated filter of that band equals the full matrix's row (see
  // temporal_filter.hpp: the window of row i only reaches rows i +- K).
  const int K = filter_half_width(args.filter);
  const int lo = std::max(0, args.frame - K),
            hi = std::min<int>(static_cast<int>(sq.size()) - 1, args.frame + K);
  std::vector<std::filesystem::path> band(sq.frames().begin() + lo, sq.frames().begin() + hi + 1);
  const Sequence sband(band, sq.name());
  const auto vq = sequence_descriptors(d, sband, args.d);
  const auto vt = sequence_descriptors(d, st, args.d);
  const Eigen::MatrixXd S = apply_filter(frame_matrix(d, vq, &vt, args.d), args.filter);
  const Eigen::VectorXd curve = S.row(args.frame - lo).transpose();
  if (!curve.allFinite()) throw NumericalError("the similarity curve has non-finite entries");
  const QueryResult r = query_matches(curve, args.q);
  if (!args.csv.empty()) {
    std::vector<double> idx, raw, norm;
    for (Eigen::Index j = 0; j < curve.size(); ++j) {
      idx.push_back(static_cast<double>(j));
      raw.push_back(curve(j));
      norm.push_back(r.curve(j));
    }
    write_csv_columns(args.csv, {"frame", "dissimilarity", "normalised"}, {idx, raw, norm});
  }
  json matches = json::array();
  for (auto m : r.matches) {
    json e;
    e["frame"] = m;
    e["file"] = st.frame(static_cast<std::size_t>(m)).filename().string();
    e["value"] = r.curve(m);
    matches.push_back(e);
  }
  check_finite(json{{"curve", to_json_vec(r.curve)}, {"matches", matches}});
  if (args.json) {
    json j;
    j["descriptor"] = d.name();
    j["query"] = sq.name();
    j["frame"] = args.frame;
    j["target"] = st.name();
    j["filter"] = filter_json(args.filter);
    j["threshold"] = args.q.threshold;
    j["curve"] = to_json_vec(r.curve);
    j["matches"] = matches;
    print_json(j);
    return;
  }
  std::cout << "query " << sq.name() << " frame " << args.frame << " against " << st.name() << " ("
            << d.name() << "): " << r.matches.size() << " match" << (r.matches.size() == 1 ? "" : "es")
            << " below " << args.q.threshold << "\n";
  for (const auto& e : matches)
    std::cout << "  frame " << e["frame"] << " (" << e["file"].get<std::string>()
              << "): " << e["value"].get<double>() << "\n";
}

}  // namespace descry::cli

void register_cmd_query(CLI::App& app) {
  auto args = std::make_shared<descry::cli::QueryArgs>();
  CLI::App* sub = app.add_subcommand(
      "query", "Similarity curve of one frame against a sequence and its local minima below a threshold");
  sub->add_option("seq", args->seq, "folder of frames holding the query frame")->required();
  namespace c = descry::cli;
  c::add_number(sub, "--frame", args->frame, c::non_negative(), "index of the query frame (0-based)")
      ->required();
  sub->add_option("--target", args->target, "folder of frames to search (default: the query's own sequence)");
  descry::cli::add_descriptor_options(sub, args->d);
  descry::cli::add_filter_options(sub, args->filter);
  c::add_number(sub, "--threshold", args->q.threshold, c::between(0, 1),
                "keep minima below this value of the curve normalised to [0, 1]");
  c::add_number(sub, "--separation", args->q.min_separation, c::between(0, c::max_filter_frames),
                "frames between two reported matches");
  c::add_number(sub, "--max-matches", args->q.max_matches, c::between(-1, c::max_filter_frames),
                "report at most this many (-1: all)");
  sub->add_option("--csv", args->csv, "write the curve (frame, dissimilarity, normalised) as CSV");
  sub->add_flag("--json", args->json,
                "machine-readable output: curve (normalised), matches [{frame, file, value}]");
  sub->callback([args] { descry::cli::run_query(*args); });
}
