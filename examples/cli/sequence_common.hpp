// SPDX-License-Identifier: MPL-2.0
#pragma once
// Helpers shared by the sequence subcommands (distance, matrix, roc, retrieve, transitions,
// keyframes, query): descriptor selection from the registry, the stderr progress bar, and
// sequence descriptors with threads and an optional disk cache.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <descry/descriptor/any_descriptor.hpp>
#include <descry/descriptor/registry.hpp>
#include <descry/sequence/descriptor_cache.hpp>
#include <descry/sequence/sequence.hpp>
#include <descry/sequence/similarity_matrix.hpp>
#include <descry/sequence/temporal_filter.hpp>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "common.hpp"

namespace descry::cli {

/// Options every sequence subcommand shares.
struct DescriptorArgs {
  std::string descriptor;
  std::string metric;                 // forwarded as setting "metric" when given
  std::vector<std::string> settings;  // KEY=VALUE
  unsigned threads = 0;
  std::string cache;
  bool quiet = false;
};

/// The registry `--descriptor NAME` is looked up in: the one given to `run()` (descry's own
/// descriptors for the `descry` program, plus whatever a user's program registered).
/// Defined in descriptors.cpp, the one translation unit that sees every descriptor type.
const DescriptorRegistry& active_registry();
/// "amrg|extent|..." for help texts.
std::string descriptor_names();
/// The descriptor of the options; its value size is checked against the budget (an SHvr of
/// --set bins=400,400,400 is refused here, before any frame is read).
/// \throws InvalidArgument for an unknown name, a bad --set or a value beyond the budget.
AnyDescriptor make_descriptor(const DescriptorArgs& a);
/// Bytes one value of `d` takes in memory, where known from its options (0: small or unknown).
std::uint64_t descriptor_value_bytes(const AnyDescriptor& d);

inline void add_descriptor_options(CLI::App* sub, DescriptorArgs& a) {
  sub->add_option("--descriptor", a.descriptor, "descriptor: " + descriptor_names())->required();
  sub->add_option("--metric", a.metric,
                  "distance of the descriptor where it has a choice (shvr: l1|l2|chi2)");
  sub->add_option("--set", a.settings, "descriptor setting KEY=VALUE (repeatable)");
  add_number(sub, "--threads", a.threads, between(0, 1024), "worker threads (default: all cores)");
  sub->add_option("--cache", a.cache, "folder caching descriptors on disk between runs");
  sub->add_flag("--quiet", a.quiet, "no progress bar on stderr");
}

/// The --cache folder, created now, so that an unusable path is refused before any work (and
/// alike by every subcommand). Null without --cache. \throws IoError naming the folder.
inline std::unique_ptr<DescriptorCache> open_cache(const DescriptorArgs& a) {
  if (a.cache.empty()) return nullptr;
  std::error_code ec;
  std::filesystem::create_directories(a.cache, ec);
  if (ec) throw IoError(a.cache, "", "--cache: cannot create the cache folder: " + ec.message());
  if (!std::filesystem::is_directory(a.cache, ec)) throw IoError(a.cache, "", "--cache: not a folder");
  if (::access(a.cache.c_str(), W_OK | X_OK) != 0)
    throw IoError(a.cache, "", std::string("--cache: the folder cannot be written: ") + std::strerror(errno));
  return std::make_unique<DescriptorCache>(a.cache);
}

/// Descriptors of all frames of a folder, with progress bar and optional cache; their memory is
/// checked against the budget first.
inline std::vector<AnyDescriptorValue> sequence_descriptors(const AnyDescriptor& d, const Sequence& seq,
                                                            const DescriptorArgs& a) {
  budget().require(
      seq.size(), descriptor_value_bytes(d),
      "the " + d.name() + " descriptors of the " + std::to_string(seq.size()) + " frames of " + seq.name());
  const std::unique_ptr<DescriptorCache> cache = open_cache(a);
  ProgressBar bar(d.name() + " " + seq.name(), !a.quiet);
  return seq.descriptors(d, {.threads = a.threads, .progress = bar.callback(), .cache = cache.get()});
}

/// Bytes of the frame-to-frame matrices of a rows x cols comparison: the matrix and its filtered
/// copy (the filter's own work row), plus its JSON when printed with --values.
inline std::uint64_t frame_matrix_bytes(std::uint64_t rows, std::uint64_t cols, bool as_json = false) {
  std::uint64_t b = ResourceBudget::product({3, rows, cols, sizeof(double)});
  if (as_json) b = add_bytes(b, json_numbers_bytes(ResourceBudget::product({rows, cols})));
  return b;
}

/// Frame-to-frame matrix of two descriptor lists (self-similarity when `b` is null), its size
/// checked against the budget first.
inline Eigen::MatrixXd frame_matrix(const AnyDescriptor& d, const std::vector<AnyDescriptorValue>& a,
                                    const std::vector<AnyDescriptorValue>* b, const DescriptorArgs& args,
                                    const std::string& label = "pairs") {
  const std::size_t cols = b ? b->size() : a.size();
  budget().require(frame_matrix_bytes(a.size(), cols),
                   "a " + std::to_string(a.size()) + " x " + std::to_string(cols) + " dissimilarity matrix");
  ProgressBar bar(label, !args.quiet);
  const SimilarityOptions o{.threads = args.threads, .progress = bar.callback()};
  if (!b) return self_similarity_matrix(d, std::span<const AnyDescriptorValue>(a), o);
  return similarity_matrix(d, std::span<const AnyDescriptorValue>(a), std::span<const AnyDescriptorValue>(*b),
                           o);
}

/// Temporal-filter options: --window N_t (box, eq. 11) or --gaussian SIGMA, not both.
struct FilterArgs {
  int window = 0;
  double gaussian = 0;
};
/// Largest --window / --gaussian: a million frames (ten hours of 25 Hz video) each side.
inline constexpr double max_filter_frames = 1e6;
inline void add_filter_options(CLI::App* sub, FilterArgs& f) {
  CLI::Option* w = add_number(sub, "--window", f.window, between(0, max_filter_frames),
                              "temporal box filter half-width N_t (eq. 11, window 2 N_t + 1; 0: none)");
  add_number(sub, "--gaussian", f.gaussian, positive().at_most(max_filter_frames),
             "Gaussian temporal filter of this sigma in frames instead of the box")
      ->excludes(w);
}
/// Half-width of the filter in frames (the Gaussian's is ceil(3 sigma)).
inline int filter_half_width(const FilterArgs& f) {
  return f.gaussian > 0 ? static_cast<int>(std::ceil(3 * f.gaussian)) : f.window;
}
inline Eigen::MatrixXd apply_filter(const Eigen::MatrixXd& S, const FilterArgs& f) {
  if (f.gaussian > 0) return GaussianFilter{f.gaussian}.apply(S);
  return BoxFilter{f.window}.apply(S);
}
inline json filter_json(const FilterArgs& f) {
  json j;
  if (f.gaussian > 0) {
    j["type"] = "gaussian";
    j["sigma"] = f.gaussian;
  } else {
    j["type"] = "box";
    j["window"] = f.window;
  }
  return j;
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

inline json matrix_to_json(const Eigen::MatrixXd& M) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    json r = json::array();
    for (Eigen::Index j = 0; j < M.cols(); ++j) r.push_back(M(i, j));
    rows.push_back(r);
  }
  return rows;
}

/// The --dry-run prediction of a sequence command: frames, descriptor extractions, matrix pairs
/// and memory, as JSON (and one line of text).
struct WorkPrediction {
  std::uint64_t frames = 0, extractions = 0, pairs = 0, bytes = 0;
  json extra = json::object();
  json to_json() const {
    json j = extra;
    j["dry_run"] = true;
    j["frames"] = frames;
    j["descriptor_extractions"] = extractions;
    j["matrix_pairs"] = pairs;
    j["predicted_bytes"] = bytes;
    j["predicted_memory"] = ResourceBudget::human(bytes);
    j["memory_budget"] = ResourceBudget::human(budget().bytes);
    j["within_budget"] = bytes <= budget().bytes;
    return j;
  }
  void print(bool as_json) const {
    if (as_json) {
      print_json(to_json());
      return;
    }
    std::cout << "dry run: " << frames << " frames, " << extractions << " descriptor extractions, " << pairs
              << " matrix pairs, about " << ResourceBudget::human(bytes) << " (budget "
              << ResourceBudget::human(budget().bytes) << ")\n";
  }
};

}  // namespace descry::cli
