// SPDX-License-Identifier: MPL-2.0
// `descry keyframes SEQ --descriptor NAME [--window NT] [--count K | --max-distortion D |
//  --lambda L] [--max-count K] [--csv RD.csv] [--json]`: key-frames summarising a sequence,
// with the rate-distortion curve.

#include <CLI/CLI.hpp>
#include <descry/sequence/csv.hpp>
#include <descry/sequence/keyframes.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "common.hpp"
#include "sequence_common.hpp"

namespace descry::cli {

struct KeyframesArgs {
  std::string seq;
  DescriptorArgs d;
  FilterArgs filter;
  KeyframeOptions k;
  std::string csv;
  bool json = false;
};

inline void run_keyframes(const KeyframesArgs& args) {
  const AnyDescriptor d = make_descriptor(args.d);
  const Sequence s = Sequence::from_folder(args.seq);
  const auto v = sequence_descriptors(d, s, args.d);
  const Eigen::MatrixXd S = apply_filter(frame_matrix(d, v, nullptr, args.d), args.filter);
  if (!S.allFinite()) throw NumericalError("the dissimilarity matrix has non-finite entries");
  const KeyframeResult r = select_keyframes(S, args.k);
  check_finite(json{{"distortion", r.distortion}, {"rate_distortion", r.rd_distortion}});
  if (!args.csv.empty()) {
    std::vector<double> k(r.rd_count.begin(), r.rd_count.end());
    write_csv_columns(args.csv, {"keyframes", "distortion"}, {k, r.rd_distortion});
  }
  json files = json::array();
  for (auto f : r.keyframes) files.push_back(s.frame(static_cast<std::size_t>(f)).filename().string());
  if (args.json) {
    json j;
    j["descriptor"] = d.name();
    j["sequence"] = s.name();
    j["frames"] = s.size();
    j["filter"] = filter_json(args.filter);
    j["keyframes"] = r.keyframes;
    j["files"] = files;
    j["segment_begin"] = r.segment_begin;
    j["distortion"] = r.distortion;
    j["rate_distortion"] = {{"count", r.rd_count}, {"distortion", r.rd_distortion}};
    print_json(j);
    return;
  }
  std::cout << s.name() << ": " << r.keyframes.size() << " key-frames of " << s.size() << " (" << d.name()
            << "), mean distortion " << r.distortion << "\n";
  for (std::size_t k = 0; k < r.keyframes.size(); ++k)
    std::cout << "  frame " << r.keyframes[k] << " (" << files[k].get<std::string>() << ") for frames "
              << r.segment_begin[k] << ".."
              << (k + 1 < r.keyframes.size() ? r.segment_begin[k + 1] - 1
                                             : static_cast<Eigen::Index>(s.size()) - 1)
              << "\n";
}

}  // namespace descry::cli

void register_cmd_keyframes(CLI::App& app) {
  auto args = std::make_shared<descry::cli::KeyframesArgs>();
  CLI::App* sub = app.add_subcommand(
      "keyframes",
      "Key-frames summarising a sequence: optimal contiguous segments and their medoids, with the "
      "rate-distortion curve (default K: the knee of the curve)");
  sub->add_option("seq", args->seq, "folder of frames")->required();
  descry::cli::add_descriptor_options(sub, args->d);
  descry::cli::add_filter_options(sub, args->filter);
  namespace c = descry::cli;
  const double frames = c::max_filter_frames;  // no sequence is longer
  auto* count =
      c::add_number(sub, "--count", args->k.count, c::between(1, frames), "exactly this many key-frames");
  auto* dist = c::add_number(sub, "--max-distortion", args->k.max_distortion, c::positive(),
                             "fewest key-frames with mean distortion <= this");
  auto* lambda = c::add_number(sub, "--lambda", args->k.lambda, c::non_negative(),
                               "minimise distortion + lambda * count");
  count->excludes(dist)->excludes(lambda);
  dist->excludes(lambda);
  auto* max_count = c::add_number(sub, "--max-count", args->k.max_count, c::between(1, frames),
                                  "compute the curve up to this many key-frames");
  c::add_number(sub, "--max-segment", args->k.max_segment_length, c::between(0, frames),
                "longest segment in frames (0: unlimited)");
  sub->add_option("--csv", args->csv, "write the rate-distortion curve (keyframes, distortion) as CSV");
  sub->add_flag("--json", args->json,
                "machine-readable output: keyframes, files, segment_begin, distortion, rate_distortion");
  sub->callback([args, count, max_count] {
    if (count->count() && max_count->count() && args->k.count > args->k.max_count)
      throw descry::InvalidArgument("--count " + std::to_string(args->k.count) + " is above --max-count " +
                                    std::to_string(args->k.max_count) +
                                    " (the curve is computed up to --max-count)");
    descry::cli::run_keyframes(*args);
  });
}
