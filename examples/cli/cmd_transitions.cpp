// SPDX-License-Identifier: MPL-2.0
// `descry transitions A B --descriptor NAME [--window NT] [--count K] [--margin M]
//  [--separation S] [--a-range B:E] [--b-range B:E] [--json]`: the best frames to cut from
// sequence A to sequence B (minima of their temporal dissimilarity, §5 of Huang, Tung et al.).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <descry/sequence/transitions.hpp>
#include <iostream>
#include <memory>
#include <string>

#include "common.hpp"
#include "sequence_common.hpp"

namespace descry::cli {

struct TransitionsArgs {
  std::string a, b;
  DescriptorArgs d;
  FilterArgs filter{.window = 2};
  TransitionOptions t;
  std::string a_range, b_range;
  bool a_range_given = false, b_range_given = false;
  bool exclude_band_given = false;  // an explicit --exclude-band -1 means none, also for A = B
  bool json = false;
};

/// "BEGIN:END" (half-open, either side optional) of a sequence of `frames` frames into begin and
/// end (-1: to the last frame). \throws InvalidArgument for a malformed, empty or reversed range
/// or one beyond the sequence, naming the flag and the value typed.
inline void parse_range(const std::string& s, bool given, std::size_t frames, int& begin, int& end,
                        const std::string& flag) {
  if (!given) return;
  const auto c = s.find(':');
  if (c == std::string::npos || s.find(':', c + 1) != std::string::npos)
    throw InvalidArgument(flag + ": expected BEGIN:END (half-open, either side optional), got '" + s + "'");
  const Range frame_index = between(0, static_cast<double>(frames));
  begin = c == 0 ? 0 : parse_number<int>(s.substr(0, c), flag + " BEGIN", frame_index);
  end = c + 1 == s.size() ? -1 : parse_number<int>(s.substr(c + 1), flag + " END", frame_index);
  const int last = end < 0 ? static_cast<int>(frames) : end;
  if (begin >= last)
    throw InvalidArgument(flag + ": '" + s + "' holds no frame of the " + std::to_string(frames) +
                          "-frame sequence (BEGIN must be below END)");
}

inline void run_transitions(TransitionsArgs args) {
  const AnyDescriptor d = make_descriptor(args.d);
  const Sequence sa = Sequence::from_folder(args.a), sb = Sequence::from_folder(args.b);
  parse_range(args.a_range, args.a_range_given, sa.size(), args.t.a_begin, args.t.a_end, "--a-range");
  parse_range(args.b_range, args.b_range_given, sb.size(), args.t.b_begin, args.t.b_end, "--b-range");
  const std::size_t shortest = std::min(sa.size(), sb.size());
  if (2 * static_cast<std::size_t>(args.t.margin) >= shortest)
    throw InvalidArgument("--margin: " + std::to_string(args.t.margin) +
                          " frames at both ends leave no frame of a " + std::to_string(shortest) +
                          "-frame sequence");
  const bool same = std::filesystem::equivalent(args.a, args.b);
  const auto va = sequence_descriptors(d, sa, args.d);
  const auto vb = same ? va : sequence_descriptors(d, sb, args.d);
  const Eigen::MatrixXd S = apply_filter(frame_matrix(d, va, same ? nullptr : &vb, args.d), args.filter);
  if (same && !args.exclude_band_given) args.t.exclude_band = std::max(args.filter.window, 1);
  const auto found = find_transitions(S, args.t);
  if (!S.allFinite()) throw NumericalError("the dissimilarity matrix has non-finite entries");
  const double smax = S.size() ? S.maxCoeff() : 0.0;
  json list = json::array();
  for (const Transition& t : found) {
    json e;
    e["from_frame"] = t.i;
    e["to_frame"] = t.j;
    e["from_file"] = sa.frame(static_cast<std::size_t>(t.i)).filename().string();
    e["to_file"] = sb.frame(static_cast<std::size_t>(t.j)).filename().string();
    e["cost"] = t.cost;
    e["normalised_cost"] = smax > 0 ? t.cost / smax : 0.0;
    list.push_back(e);
  }
  check_finite(list);
  if (args.json) {
    json j;
    j["descriptor"] = d.name();
    j["sequence_a"] = sa.name();
    j["sequence_b"] = sb.name();
    j["filter"] = filter_json(args.filter);
    j["transitions"] = list;
    print_json(j);
    return;
  }
  std::cout << "transitions " << sa.name() << " -> " << sb.name() << " (" << d.name() << ", "
            << filter_json(args.filter).dump() << "):\n";
  for (const auto& e : list)
    std::cout << "  A frame " << e["from_frame"] << " (" << e["from_file"].get<std::string>()
              << ") -> B frame " << e["to_frame"] << " (" << e["to_file"].get<std::string>() << "), cost "
              << e["cost"].get<double>() << " (" << e["normalised_cost"].get<double>() << " of max)\n";
  if (list.empty()) std::cout << "  none in the allowed range\n";
}

}  // namespace descry::cli

void register_cmd_transitions(CLI::App& app) {
  auto args = std::make_shared<descry::cli::TransitionsArgs>();
  CLI::App* sub = app.add_subcommand(
      "transitions",
      "Best transition frames from sequence A to B: minima of the time-filtered dissimilarity");
  sub->add_option("seq_a", args->a, "folder of frames to leave")->required();
  sub->add_option("seq_b", args->b, "folder of frames to enter (may equal A: loops)")->required();
  descry::cli::add_descriptor_options(sub, args->d);
  descry::cli::add_filter_options(sub, args->filter);
  namespace c = descry::cli;
  const double frames = c::max_filter_frames;  // no sequence is longer
  c::add_number(sub, "--count", args->t.count, c::between(1, frames), "number of transitions, best first");
  c::add_number(sub, "--margin", args->t.margin, c::between(0, frames),
                "exclude this many frames at both ends of both sequences");
  c::add_number(sub, "--separation", args->t.min_separation, c::between(0, frames),
                "frames between two reported transitions");
  sub->add_option("--a-range", args->a_range,
                  "allowed frames of A, BEGIN:END (half-open, either side optional)")
      ->each([args](const std::string&) { args->a_range_given = true; });
  sub->add_option("--b-range", args->b_range, "allowed frames of B, BEGIN:END")
      ->each([args](const std::string&) { args->b_range_given = true; });
  c::add_number(sub, "--exclude-band", args->t.exclude_band, c::between(-1, frames),
                "exclude |i - j| <= this (default for A = B: max(window, 1); -1: none)")
      ->each([args](const std::string&) { args->exclude_band_given = true; });
  sub->add_flag("--json", args->json,
                "machine-readable output: transitions [{from_frame, to_frame, from_file, to_file, cost, "
                "normalised_cost}]");
  sub->callback([args] { descry::cli::run_transitions(*args); });
}
