// SPDX-License-Identifier: MPL-2.0
#pragma once
// Helpers shared by the sequence subcommands (distance, matrix, roc, retrieve, transitions,
// keyframes, query): descriptor selection from the registry, the stderr progress bar, and
// sequence descriptors with threads and an optional disk cache.

#include <CLI/CLI.hpp>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <descry/descriptor/registry.hpp>
#include <descry/sequence/descriptor_cache.hpp>
#include <descry/sequence/sequence.hpp>
#include <descry/sequence/similarity_matrix.hpp>
#include <descry/sequence/temporal_filter.hpp>

#include "common.hpp"

namespace descry::cli {

/// Options every sequence subcommand shares.
struct DescriptorArgs {
  std::string descriptor;
  std::string metric;               // forwarded as setting "metric" when given
  std::vector<std::string> settings;  // KEY=VALUE
  unsigned threads = 0;
  std::string cache;
  bool quiet = false;
};

inline void add_descriptor_options(CLI::App* sub, DescriptorArgs& a) {
  std::string names;
  for (const auto& n : builtin_descriptors().names()) names += (names.empty() ? "" : "|") + n;
  sub->add_option("--descriptor", a.descriptor, "descriptor: " + names)->required();
  sub->add_option("--metric", a.metric, "distance of the descriptor where it has a choice (shvr: l1|l2|chi2)");
  sub->add_option("--set", a.settings, "descriptor setting KEY=VALUE (repeatable)");
  sub->add_option("--threads", a.threads, "worker threads (default: all cores)");
  sub->add_option("--cache", a.cache, "folder caching descriptors on disk between runs");
  sub->add_flag("--quiet", a.quiet, "no progress bar on stderr");
}

inline AnyDescriptor make_descriptor(const DescriptorArgs& a) {
  DescriptorSettings s;
  for (const auto& kv : a.settings) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw InvalidArgument("--set: expected KEY=VALUE, got '" + kv + "'");
    s[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  if (!a.metric.empty()) s["metric"] = a.metric;
  return builtin_descriptors().create(a.descriptor, s);
}

/// A progress bar on stderr, drawn only when stderr is a terminal and the run has lasted more
/// than half a second (so quick runs and logs stay clean). Thread-safe, throttled to 10 Hz.
class ProgressBar {
 public:
  ProgressBar(std::string label, bool enabled)
      : label_(std::move(label)), enabled_(enabled && isatty(STDERR_FILENO)), start_(clock::now()) {}
  ~ProgressBar() { finish(); }
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(std::size_t done, std::size_t total) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = clock::now();
    if (now - start_ < std::chrono::milliseconds(500) || (done < total && now - last_ < std::chrono::milliseconds(100)))
      return;
    last_ = now;
    const int width = 30, fill = total ? static_cast<int>(width * done / total) : width;
    std::fprintf(stderr, "\r%s [%s%s] %zu/%zu", label_.c_str(), std::string(static_cast<std::size_t>(fill), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - fill), ' ').c_str(), done, total);
    std::fflush(stderr);
    drawn_ = true;
  }
  ProgressCallback callback() {
    return [this](std::size_t d, std::size_t t) { update(d, t); };
  }
  void finish() {
    if (drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  using clock = std::chrono::steady_clock;
  std::string label_;
  bool enabled_;
  clock::time_point start_, last_{};
  std::mutex mutex_;
  bool drawn_ = false;
};

/// Descriptors of all frames of a folder, with progress bar and optional cache.
inline std::vector<AnyDescriptorValue> sequence_descriptors(const AnyDescriptor& d, const Sequence& seq,
                                                            const DescriptorArgs& a) {
  std::unique_ptr<DescriptorCache> cache;
  if (!a.cache.empty()) cache = std::make_unique<DescriptorCache>(a.cache);
  ProgressBar bar(d.name() + " " + seq.name(), !a.quiet);
  return seq.descriptors(d, {.threads = a.threads, .progress = bar.callback(), .cache = cache.get()});
}

/// Frame-to-frame matrix of two descriptor lists (self-similarity when `b` is null).
inline Eigen::MatrixXd frame_matrix(const AnyDescriptor& d, const std::vector<AnyDescriptorValue>& a,
                                    const std::vector<AnyDescriptorValue>* b, const DescriptorArgs& args,
                                    const std::string& label = "pairs") {
  ProgressBar bar(label, !args.quiet);
  const SimilarityOptions o{.threads = args.threads, .progress = bar.callback()};
  if (!b) return self_similarity_matrix(d, std::span<const AnyDescriptorValue>(a), o);
  return similarity_matrix(d, std::span<const AnyDescriptorValue>(a), std::span<const AnyDescriptorValue>(*b), o);
}

/// Temporal-filter options: --window N_t (box, eq. 11) or --gaussian SIGMA.
struct FilterArgs {
  int window = 0;
  double gaussian = 0;
};
inline void add_filter_options(CLI::App* sub, FilterArgs& f) {
  sub->add_option("--window", f.window, "temporal box filter half-width N_t (eq. 11, window 2 N_t + 1; 0: none)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--gaussian", f.gaussian, "Gaussian temporal filter of this sigma in frames instead of the box")
      ->check(CLI::NonNegativeNumber);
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

}  // namespace descry::cli
