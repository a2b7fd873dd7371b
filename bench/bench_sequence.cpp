// SPDX-License-Identifier: MPL-2.0
// Sequence-level costs of the descriptors from the registry (builtin_descriptors(): shvr, amrg,
// srg, mds): extraction per frame, dissimilarity per pair, the self-similarity matrix of a
// 100-frame synthetic sequence (5050 pairs), and the temporal filter of eq. 11 against N_t:
// BoxFilter (prefix sums along diagonals, O(N^2) whatever N_t) against the direct O(N^2 N_t)
// window sum in the same run.
//
// Sequence: synth::person(0) at 1000 vertices walking, 100 frames at 25 fps (corresponded
// frames; descriptors do not use the correspondence). Values are extracted once per descriptor
// (not timed; the Extract benchmarks time a few frames).
//
// Ratios to read off: SimilarityMatrix/<d>/threads:1 / threads:2 (parallel speed-up), and
// TemporalFilter/Direct / TemporalFilter/Box at each N_t.

#include <benchmark/benchmark.h>

#include <descry/core/parallel_for.hpp>
#include <descry/registry/builtin_descriptors.hpp>
#include <descry/sequence/similarity_matrix.hpp>
#include <descry/sequence/temporal_filter.hpp>
#include <descry/synth/sequence.hpp>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

using namespace descry;

namespace {

constexpr int frames = 100;
const std::vector<std::string> names = {"shvr", "amrg", "srg", "mds"};

const synth::Sequence& sequence() {
  static const synth::Sequence s = [] {
    synth::PersonModelOptions mo;
    mo.vertices = 1000;
    const auto model = synth::make_person_model(synth::person(0), mo);
    synth::SequenceOptions so;
    so.frames = frames;
    return synth::make_sequence(model, "walk", so);
  }();
  return s;
}

const AnyDescriptor& descriptor(const std::string& name) {
  static std::map<std::string, std::unique_ptr<AnyDescriptor>> cache;
  auto& p = cache[name];
  if (!p) p = std::make_unique<AnyDescriptor>(builtin_descriptors().create(name));
  return *p;
}

const std::vector<AnyDescriptor::Value>& values(const std::string& name) {
  static std::map<std::string, std::vector<AnyDescriptor::Value>> cache;
  auto it = cache.find(name);
  if (it == cache.end()) {
    const AnyDescriptor& d = descriptor(name);
    std::vector<AnyDescriptor::Value> v(frames);
    // Extraction in parallel over frames, as the sequence code does (set-up only, not timed).
    detail::parallel_for(static_cast<std::size_t>(frames), 0,
                         [&](std::size_t f) { v[f] = d.extract(sequence().frames[f]); });
    it = cache.emplace(name, std::move(v)).first;
  }
  return it->second;
}

void BM_Extract(benchmark::State& st, const std::string& name) {
  const AnyDescriptor& d = descriptor(name);
  const auto& seq = sequence();  // generated outside the timed loop
  std::size_t f = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(d.extract(seq.frames[f]));
    f = (f + 17) % frames;
  }
  st.counters["vertices"] = static_cast<double>(num_vertices(sequence().frames[0]));
  st.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

void BM_Distance(benchmark::State& st, const std::string& name) {
  const AnyDescriptor& d = descriptor(name);
  const auto& v = values(name);
  std::size_t i = 0, j = 37;
  for (auto _ : st) {
    benchmark::DoNotOptimize(d.dissimilarity(v[i], v[j]));
    i = (i + 1) % frames;
    j = (j + 3) % frames;
  }
  st.counters["pairs/s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

void BM_SimilarityMatrix(benchmark::State& st, const std::string& name, unsigned threads) {
  const AnyDescriptor& d = descriptor(name);
  const auto& v = values(name);
  SimilarityOptions o;
  o.threads = threads;
  for (auto _ : st) {
    const Eigen::MatrixXd S = self_similarity_matrix(d, std::span<const AnyDescriptor::Value>(v), o);
    benchmark::DoNotOptimize(S.data());
  }
  const double pairs = frames * (frames + 1) / 2.0;
  st.counters["pairs"] = pairs;
  st.counters["pairs/s"] =
      benchmark::Counter(pairs * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
  st.counters["threads"] = threads;
}

// A reproducible dissimilarity matrix of n frames (smooth plus noise; values in [0, 2]).
const Eigen::MatrixXd& matrix(Eigen::Index n) {
  static std::map<Eigen::Index, Eigen::MatrixXd> cache;
  auto it = cache.find(n);
  if (it == cache.end()) {
    Eigen::MatrixXd S(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        S(i, j) = 1.0 - std::cos(0.07 * static_cast<double>(i - j)) +
                  0.01 * static_cast<double>((i * 31 + j * 17) % 7);
    it = cache.emplace(n, std::move(S)).first;
  }
  return it->second;
}

// The direct window sum of eq. 11 (the O(N^2 N_t) baseline), same border rule as BoxFilter:
// the window is truncated to valid indices and renormalised by its length.
Eigen::MatrixXd direct_box(const Eigen::MatrixXd& S, Eigen::Index K) {
  const Eigen::Index np = S.rows(), nq = S.cols();
  Eigen::MatrixXd out(np, nq);
  for (Eigen::Index i = 0; i < np; ++i)
    for (Eigen::Index j = 0; j < nq; ++j) {
      const Eigen::Index klo = std::max({-K, -i, -j}), khi = std::min({K, np - 1 - i, nq - 1 - j});
      double sum = 0;
      for (Eigen::Index k = klo; k <= khi; ++k) sum += S(i + k, j + k);
      out(i, j) = sum / static_cast<double>(khi - klo + 1);
    }
  return out;
}

void BM_FilterBox(benchmark::State& st) {
  const Eigen::MatrixXd& S = matrix(st.range(0));
  const BoxFilter f{static_cast<int>(st.range(1))};
  for (auto _ : st) benchmark::DoNotOptimize(temporal_filter(S, f).data());
  st.SetComplexityN(st.range(1));
}

void BM_FilterDirect(benchmark::State& st) {
  const Eigen::MatrixXd& S = matrix(st.range(0));
  for (auto _ : st) benchmark::DoNotOptimize(direct_box(S, st.range(1)).data());
  st.SetComplexityN(st.range(1));
}

void filter_sizes(benchmark::internal::Benchmark* b) {
  b->ArgNames({"frames", "Nt"});
  for (int n : {100, 1000})
    for (int nt : {1, 2, 4, 8, 16, 32}) b->Args({n, nt});
}

void register_all() {
  for (const auto& n : names) {
    benchmark::RegisterBenchmark(("Sequence/Extract/descriptor:" + n).c_str(),
                                 [n](benchmark::State& s) { BM_Extract(s, n); })
        ->Unit(benchmark::kMillisecond)
        ->MeasureProcessCPUTime()
        ->MinTime(0.5);
    benchmark::RegisterBenchmark(("Sequence/DistancePerPair/descriptor:" + n).c_str(),
                                 [n](benchmark::State& s) { BM_Distance(s, n); })
        ->Unit(benchmark::kMicrosecond);
    for (unsigned t : {1u, 2u})
      benchmark::RegisterBenchmark(
          ("Sequence/SimilarityMatrix100/descriptor:" + n + "/threads:" + std::to_string(t)).c_str(),
          [n, t](benchmark::State& s) { BM_SimilarityMatrix(s, n, t); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MeasureProcessCPUTime()
          ->MinTime(0.5);
  }
  // Separate families per frame count would give separate fits; one family per algorithm keeps
  // the table compact and the report fits each frame count itself.
  benchmark::RegisterBenchmark("TemporalFilter/Box", BM_FilterBox)
      ->Apply(filter_sizes)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("TemporalFilter/Direct", BM_FilterDirect)
      ->Apply(filter_sizes)
      ->Unit(benchmark::kMicrosecond);
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
