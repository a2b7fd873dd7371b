// SPDX-License-Identifier: MPL-2.0
// Graph descriptors: aMRG matching time per pair, SRG dissimilarity per pair (assignment vs
// eq. 6), and SRG extraction against N, split into the eigensolve (phi_2) and the rest (Reeb
// builder at K levels, skeleton, pruning, features). Meshes: the synthetic humanoid of
// tests/srg/shapes.hpp polygonised at decreasing cell sizes (N ~ 1.5K .. 40K vertices).

#include <benchmark/benchmark.h>

#include <descry/amrg/amrg_descriptor.hpp>
#include <descry/srg/srg_descriptor.hpp>
#include <map>

#include "support/shapes.hpp"

namespace {

// Cell sizes (mm) -> mesh, cached so each mesh is polygonised once per run.
const descry::EigenMesh& humanoid_mm(int cell_mm) {
  static std::map<int, descry::EigenMesh> cache;
  auto it = cache.find(cell_mm);
  if (it == cache.end()) it = cache.emplace(cell_mm, descry::test::humanoid(cell_mm / 1000.0)).first;
  return it->second;
}

void cells(benchmark::internal::Benchmark* b) {
  for (int mm : {60, 40, 30, 20, 15}) b->Arg(mm);
}

void BM_SrgEigensolve(benchmark::State& st) {
  const auto& m = humanoid_mm(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(descry::fiedler_vector(m, {.verify_multiplicity = false}));
  st.SetComplexityN(descry::num_vertices(m));
  st.counters["V"] = descry::num_vertices(m);
}
BENCHMARK(BM_SrgEigensolve)->Apply(cells)->Unit(benchmark::kMillisecond)->Complexity();

void BM_SrgGraphFromPhi2(benchmark::State& st) {
  const auto& m = humanoid_mm(static_cast<int>(st.range(0)));
  const descry::VertexField phi = descry::fiedler_vector(m, {.verify_multiplicity = false});
  for (auto _ : st) benchmark::DoNotOptimize(descry::spectral_reeb_graph(m, phi));
  st.SetComplexityN(descry::num_vertices(m));
  st.counters["V"] = descry::num_vertices(m);
}
BENCHMARK(BM_SrgGraphFromPhi2)->Apply(cells)->Unit(benchmark::kMillisecond)->Complexity();

void BM_SrgExtract(benchmark::State& st) {
  const auto& m = humanoid_mm(static_cast<int>(st.range(0)));
  const descry::SrgDescriptor d;
  for (auto _ : st) benchmark::DoNotOptimize(d.extract(m));
  st.SetComplexityN(descry::num_vertices(m));
  st.counters["V"] = descry::num_vertices(m);
}
BENCHMARK(BM_SrgExtract)->Apply(cells)->Unit(benchmark::kMillisecond)->Complexity();

template <class Matcher>
void BM_SrgDissimilarity(benchmark::State& st) {
  const descry::BasicSrgDescriptor<Matcher> d;
  const auto a = d.extract(humanoid_mm(40));
  const auto b = d.extract(descry::test::spider(0.04));
  for (auto _ : st) benchmark::DoNotOptimize(d.dissimilarity(a, b));
}
BENCHMARK(BM_SrgDissimilarity<descry::AssignmentMatching>)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SrgDissimilarity<descry::AllPairsSum>)->Unit(benchmark::kMicrosecond);

// aMRG matching per pair at R = 2 (the paper's setting) .. 5; values precomputed.
void BM_AmrgMatch(benchmark::State& st) {
  descry::AmrgOptions o;
  o.resolution = static_cast<descry::Index>(st.range(0));
  o.mu.threads = 1;
  const descry::AmrgDescriptor d(o);
  const auto a = d.extract(humanoid_mm(40));
  const auto b = d.extract(descry::test::spider(0.04));
  std::size_t nodes = 0;
  for (const auto& r : a.resolutions) nodes += r.nodes.size();
  for (auto _ : st) benchmark::DoNotOptimize(d.dissimilarity(a, b));
  st.counters["nodes"] = static_cast<double>(nodes);
}
BENCHMARK(BM_AmrgMatch)->DenseRange(2, 5)->Unit(benchmark::kMicrosecond);

// aMRG extraction without mu: builder + attributes against N (mu is benchmarked by morse/).
void BM_AmrgGraphFromMu(benchmark::State& st) {
  const auto& m = humanoid_mm(static_cast<int>(st.range(0)));
  descry::IntegralGeodesicOptions mo;
  mo.threads = 1;
  const descry::VertexField mu = descry::IntegralGeodesic<descry::DijkstraGeodesics>{mo, {}}.values(m);
  const auto set = descry::tung_attributes();
  for (auto _ : st) benchmark::DoNotOptimize(descry::build_amrg(m, mu, 2, set));
  st.SetComplexityN(descry::num_vertices(m));
  st.counters["V"] = descry::num_vertices(m);
}
BENCHMARK(BM_AmrgGraphFromMu)->Apply(cells)->Unit(benchmark::kMillisecond)->Complexity();

}  // namespace

BENCHMARK_MAIN();
