// SPDX-License-Identifier: MPL-2.0
// Geodesic backends against N: Dijkstra per source (heap and vertex-order variants; DecreaseKey
// is the 4-ary heap with decrease-key that was the default before the lazy 4-ary heap), the
// 150-source integral (Hilaga's mu: sum of distances from 150 base vertices, both cores), fast
// marching per source, and the distance-matrix builder. Baseline in the same run, when Boost is
// installed (libboost-graph-dev, header-only, bench only): Boost.Graph
// dijkstra_shortest_paths_no_color_map on a compressed_sparse_row_graph, in the mesh's own vertex
// order, distances only (no predecessor map), like descry's distance_into.
//
// Meshes (mesh argument): 0..3 = icospheres of 10K, 41K, 164K, 655K vertices (icosphere(4) split
// 1-to-4 and projected, 1..4 times); 10..12 = CGAL armadillo (26K) split 0, 1, 2 times (26K, 104K,
// 416K vertices; 104K / 208K faces is the reference mesh of issue 3).
//
// Ratios to read off (same run): BM_Dijkstra / BM_BoostDijkstra per source (goal <= 0.75),
// BM_Integral150/threads:2 / BM_BoostIntegral150 (goal <= 0.4) and the set-up
// BM_DijkstraPrepare / BM_BoostCsrBuild (goal <= 1). BM_FastMarchingPrepare and
// BM_HeatMethodPrepare put the other backends' set-up on record.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/geodesic/distance_matrix.hpp>
#include <descry/geodesic/fast_marching.hpp>
#include <descry/geodesic/heat_method.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/mesh/adjacency.hpp>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "support/meshes.hpp"

#if __has_include(<boost/graph/compressed_sparse_row_graph.hpp>)
#include <boost/graph/compressed_sparse_row_graph.hpp>
#include <boost/graph/dijkstra_shortest_paths_no_color_map.hpp>
#define DESCRY_BENCH_BOOST 1
#endif

using namespace descry;

namespace {

// Midpoint 1-to-4 split; `project` puts new vertices on the unit sphere.
EigenMesh subdivide(const EigenMesh& m, bool project) {
  const MeshAdjacency A = build_adjacency(m);
  const Index nv = A.num_vertices, ne = A.num_edges(), nf = A.num_faces;
  EigenMesh out;
  out.V.resize(nv + ne, 3);
  out.V.topRows(nv) = m.V;
  for (Index e = 0; e < ne; ++e) {
    Eigen::RowVector3d p = 0.5 * (m.V.row(A.edges(e, 0)) + m.V.row(A.edges(e, 1)));
    if (project) p.normalize();
    out.V.row(nv + e) = p;
  }
  out.F.resize(4 * nf, 3);
  for (Index f = 0; f < nf; ++f) {
    const Index a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const Index ab = nv + A.face_edges(f, 0), bc = nv + A.face_edges(f, 1), ca = nv + A.face_edges(f, 2);
    out.F.row(4 * f) << a, ab, ca;
    out.F.row(4 * f + 1) << b, bc, ab;
    out.F.row(4 * f + 2) << c, ca, bc;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  return out;
}

EigenMesh make_mesh(int id) {
  if (id < 10) {
    EigenMesh m = test::icosphere(4);
    for (int k = 0; k <= id; ++k) m = subdivide(m, true);
    return m;
  }
  EigenMesh m = read_mesh(test::cgal_mesh("meshes/armadillo.off"));
  for (int k = 10; k < id; ++k) m = subdivide(m, false);
  return m;
}

#ifdef DESCRY_BENCH_BOOST
struct EdgeWeight {
  double w;
};
using BoostGraph = boost::compressed_sparse_row_graph<boost::directedS, boost::no_property, EdgeWeight>;
#endif

struct Prepared {
  EigenMesh mesh;
  std::unique_ptr<DijkstraGeodesics> dijkstra, lazy, plain, radix, decrease_key;
  std::unique_ptr<FastMarchingGeodesics> fmm;
#ifdef DESCRY_BENCH_BOOST
  std::unique_ptr<BoostGraph> boost;
#endif
  std::vector<Index> sources150;
};

Prepared& prepared(int id) {
  static std::map<int, std::unique_ptr<Prepared>> cache;
  auto& p = cache[id];
  if (!p) {
    p = std::make_unique<Prepared>();
    p->mesh = make_mesh(id);
    const Index nv = static_cast<Index>(p->mesh.V.rows());
    for (Index i = 0; i < 150; ++i) p->sources150.push_back(static_cast<Index>((std::int64_t(i) * nv) / 150));
  }
  return *p;
}

const DijkstraGeodesics& dijkstra(int id, int variant = 0) {
  Prepared& p = prepared(id);
  auto& slot =
      variant == 0
          ? p.dijkstra
          : (variant == 1 ? p.lazy : (variant == 2 ? p.plain : (variant == 3 ? p.radix : p.decrease_key)));
  if (!slot) {
    DijkstraOptions o;
    if (variant == 1) o.heap = DijkstraHeap::lazy_binary;
    if (variant == 2) o.reorder_vertices = false;
    if (variant == 3) o.heap = DijkstraHeap::radix;
    if (variant == 4) o.heap = DijkstraHeap::quaternary_decrease_key;
    slot = std::make_unique<DijkstraGeodesics>(p.mesh, o);
  }
  return *slot;
}

#ifdef DESCRY_BENCH_BOOST
// What a Boost user pays per mesh: the unique undirected edges from the face list (one packed
// (min, max) key per face side, sorted and deduplicated), both directions with their lengths, and
// the compressed_sparse_row_graph constructor (which sorts the edges by source itself).
BoostGraph build_boost_graph(const EigenMesh& m) {
  std::vector<std::uint64_t> keys;
  keys.reserve(3 * static_cast<std::size_t>(m.F.rows()));
  for (Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(m.F(f, k)),
                 b = static_cast<std::uint64_t>(m.F(f, (k + 1) % 3));
      keys.push_back(a < b ? (a << 32 | b) : (b << 32 | a));
    }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<std::pair<std::size_t, std::size_t>> edges;
  std::vector<EdgeWeight> w;
  edges.reserve(2 * keys.size());
  w.reserve(2 * keys.size());
  for (const std::uint64_t key : keys) {
    const auto a = static_cast<std::size_t>(key >> 32), b = static_cast<std::size_t>(key & 0xffffffffu);
    const double len = (m.V.row(static_cast<Index>(a)) - m.V.row(static_cast<Index>(b))).norm();
    edges.emplace_back(a, b);
    w.push_back({len});
    edges.emplace_back(b, a);
    w.push_back({len});
  }
  return BoostGraph(boost::edges_are_unsorted_multi_pass, edges.begin(), edges.end(), w.begin(),
                    static_cast<std::size_t>(m.V.rows()));
}

const BoostGraph& boost_graph(int id) {
  Prepared& p = prepared(id);
  if (!p.boost) p.boost = std::make_unique<BoostGraph>(build_boost_graph(p.mesh));
  return *p.boost;
}
#endif

void set_counters(benchmark::State& state, Index nv, double per_iter_vertices) {
  state.SetComplexityN(nv);
  state.counters["V"] = nv;
  state.counters["vertices/s"] = benchmark::Counter(
      per_iter_vertices * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// ---- per source --------------------------------------------------------------------------------

void dijkstra_per_source(benchmark::State& state, int variant) {
  const int id = static_cast<int>(state.range(0));
  const DijkstraGeodesics& dj = dijkstra(id, variant);
  const Index nv = dj.num_vertices();
  DijkstraGeodesics::Workspace ws;
  std::vector<double> out(static_cast<std::size_t>(nv));
  Index k = 0;
  for (auto _ : state) {
    const std::array<Index, 1> s{static_cast<Index>((std::int64_t(k++) * 7919) % nv)};
    dj.distance_into(s, infinity, ws, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, nv, nv);
}
void BM_Dijkstra(benchmark::State& s) { dijkstra_per_source(s, 0); }
void BM_DijkstraLazyHeap(benchmark::State& s) { dijkstra_per_source(s, 1); }
void BM_DijkstraNoReorder(benchmark::State& s) { dijkstra_per_source(s, 2); }
void BM_DijkstraRadixHeap(benchmark::State& s) { dijkstra_per_source(s, 3); }
void BM_DijkstraDecreaseKey(benchmark::State& s) { dijkstra_per_source(s, 4); }

void BM_FastMarching(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  Prepared& p = prepared(id);
  if (!p.fmm) p.fmm = std::make_unique<FastMarchingGeodesics>(p.mesh);
  const Index nv = p.fmm->num_vertices();
  FastMarchingGeodesics::Workspace ws;
  std::vector<double> out(static_cast<std::size_t>(nv));
  Index k = 0;
  for (auto _ : state) {
    const std::array<Index, 1> s{static_cast<Index>((std::int64_t(k++) * 7919) % nv)};
    p.fmm->distance_into(s, infinity, ws, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, nv, nv);
}

#ifdef DESCRY_BENCH_BOOST
void BM_BoostDijkstra(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  const BoostGraph& g = boost_graph(id);
  const auto nv = static_cast<Index>(boost::num_vertices(g));
  std::vector<double> dist(static_cast<std::size_t>(nv));
  Index k = 0;
  for (auto _ : state) {
    const std::size_t s = static_cast<std::size_t>((std::int64_t(k++) * 7919) % nv);
    boost::dijkstra_shortest_paths_no_color_map(
        g, s, boost::distance_map(dist.data()).weight_map(boost::get(&EdgeWeight::w, g)));
    benchmark::DoNotOptimize(dist.data());
    benchmark::ClobberMemory();
  }
  set_counters(state, nv, nv);
}
#endif

// ---- 150-source integral ------------------------------------------------------------------------

// mu(v) = sum over the 150 sources of d(source, v), parallel over sources; each thread sums into
// its own array (no matrix is stored: 150 x #V doubles would be 786 MB at 655K vertices).
void integral(const DijkstraGeodesics& dj, const std::vector<Index>& sources, unsigned threads,
              std::vector<double>& mu) {
  const auto nv = static_cast<std::size_t>(dj.num_vertices());
  std::vector<std::vector<double>> partial(threads, std::vector<double>(nv, 0.0));
  std::atomic<std::size_t> next{0};
  auto work = [&](unsigned t) {
    DijkstraGeodesics::Workspace ws;
    std::vector<double> row(nv);
    for (std::size_t i; (i = next.fetch_add(1)) < sources.size();) {
      dj.distance_into(std::span<const Index>(&sources[i], 1), infinity, ws, row);
      double* acc = partial[t].data();
      for (std::size_t v = 0; v < nv; ++v) acc[v] += row[v];
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  mu.assign(nv, 0.0);
  for (auto& p : partial)
    for (std::size_t v = 0; v < nv; ++v) mu[v] += p[v];
}

void BM_Integral150(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  const auto threads = static_cast<unsigned>(state.range(1));
  const DijkstraGeodesics& dj = dijkstra(id);
  const auto& src = prepared(id).sources150;
  std::vector<double> mu;
  for (auto _ : state) {
    integral(dj, src, threads, mu);
    benchmark::DoNotOptimize(mu.data());
  }
  set_counters(state, dj.num_vertices(), 150.0 * dj.num_vertices());
}

#ifdef DESCRY_BENCH_BOOST
void BM_BoostIntegral150(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  const BoostGraph& g = boost_graph(id);
  const auto nv = boost::num_vertices(g);
  const auto& src = prepared(id).sources150;
  std::vector<double> dist(nv), mu(nv);
  for (auto _ : state) {
    std::fill(mu.begin(), mu.end(), 0.0);
    for (Index s : src) {
      boost::dijkstra_shortest_paths_no_color_map(
          g, static_cast<std::size_t>(s),
          boost::distance_map(dist.data()).weight_map(boost::get(&EdgeWeight::w, g)));
      for (std::size_t v = 0; v < nv; ++v) mu[v] += dist[v];
    }
    benchmark::DoNotOptimize(mu.data());
  }
  set_counters(state, static_cast<Index>(nv), 150.0 * static_cast<double>(nv));
}
#endif

// The generic matrix builder: 150 rows (150 x 104K doubles = 125 MB at the reference mesh).
void BM_DistanceRows150(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  const DijkstraGeodesics& dj = dijkstra(id);
  const auto& src = prepared(id).sources150;
  DistanceMatrixOptions o;
  o.threads = static_cast<unsigned>(state.range(1));
  for (auto _ : state) {
    DistanceMatrix D = distance_rows(dj, src, o);
    benchmark::DoNotOptimize(D.data());
  }
  set_counters(state, dj.num_vertices(), 150.0 * dj.num_vertices());
}

// ---- set-up (what a per-frame descriptor pays on every frame) ---------------------------------

// Preparation (validation, reordering, CSR with weights), left out of the query timings.
void BM_DijkstraPrepare(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  const EigenMesh& m = prepared(id).mesh;
  for (auto _ : state) {
    DijkstraGeodesics dj(m);
    benchmark::DoNotOptimize(&dj);
  }
  set_counters(state, static_cast<Index>(m.V.rows()), static_cast<double>(m.V.rows()));
}

#ifdef DESCRY_BENCH_BOOST
// Boost's side of the same: edge list from the faces plus the CSR constructor (build_boost_graph).
void BM_BoostCsrBuild(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  const EigenMesh& m = prepared(id).mesh;
  for (auto _ : state) {
    BoostGraph g = build_boost_graph(m);
    benchmark::DoNotOptimize(&g);
  }
  set_counters(state, static_cast<Index>(m.V.rows()), static_cast<double>(m.V.rows()));
}
#endif

// Fast marching: adjacency, corner lengths and angles, unfoldings of the obtuse corners.
void BM_FastMarchingPrepare(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  const EigenMesh& m = prepared(id).mesh;
  for (auto _ : state) {
    FastMarchingGeodesics fm(m);
    benchmark::DoNotOptimize(&fm);
  }
  set_counters(state, static_cast<Index>(m.V.rows()), static_cast<double>(m.V.rows()));
}

// Heat method with its defaults: cotan assembly, one fill-reducing ordering and two or three
// sparse LDLT factorisations, on two threads (parallel_setup), hence wall time.
void BM_HeatMethodPrepare(benchmark::State& state) {
  const int id = static_cast<int>(state.range(0));
  const EigenMesh& m = prepared(id).mesh;
  for (auto _ : state) {
    HeatMethod heat(m);
    benchmark::DoNotOptimize(&heat);
  }
  set_counters(state, static_cast<Index>(m.V.rows()), static_cast<double>(m.V.rows()));
}

void spheres(benchmark::internal::Benchmark* b) { b->ArgName("mesh")->Arg(0)->Arg(1)->Arg(2)->Arg(3); }
void armadillo(benchmark::internal::Benchmark* b) { b->ArgName("mesh")->Arg(10)->Arg(11)->Arg(12); }

}  // namespace

BENCHMARK(BM_Dijkstra)->Apply(spheres)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oNLogN);
BENCHMARK(BM_Dijkstra)->Apply(armadillo)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oNLogN);
#ifdef DESCRY_BENCH_BOOST
BENCHMARK(BM_BoostDijkstra)->Apply(spheres)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oNLogN);
BENCHMARK(BM_BoostDijkstra)->Apply(armadillo)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oNLogN);
#endif
BENCHMARK(BM_DijkstraDecreaseKey)->Apply(spheres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DijkstraDecreaseKey)->Apply(armadillo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DijkstraLazyHeap)->ArgName("mesh")->Arg(2)->Arg(11)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DijkstraRadixHeap)->ArgName("mesh")->Arg(2)->Arg(11)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DijkstraNoReorder)->ArgName("mesh")->Arg(2)->Arg(11)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastMarching)->Apply(spheres)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oNLogN);
BENCHMARK(BM_FastMarching)->Apply(armadillo)->Unit(benchmark::kMillisecond)->Complexity(benchmark::oNLogN);
BENCHMARK(BM_Integral150)
    ->ArgNames({"mesh", "threads"})
    ->Args({11, 1})
    ->Args({11, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
#ifdef DESCRY_BENCH_BOOST
BENCHMARK(BM_BoostIntegral150)
    ->ArgName("mesh")
    ->Arg(11)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(1.0);
#endif
BENCHMARK(BM_DistanceRows150)
    ->ArgNames({"mesh", "threads"})
    ->Args({11, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_DijkstraPrepare)->Apply(spheres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DijkstraPrepare)->Apply(armadillo)->Unit(benchmark::kMillisecond);
#ifdef DESCRY_BENCH_BOOST
BENCHMARK(BM_BoostCsrBuild)->Apply(spheres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoostCsrBuild)->Apply(armadillo)->Unit(benchmark::kMillisecond);
#endif
BENCHMARK(BM_FastMarchingPrepare)->Apply(spheres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FastMarchingPrepare)->Apply(armadillo)->Unit(benchmark::kMillisecond);
// The 655K sphere and the 416K armadillo take seconds per factorisation: left out.
BENCHMARK(BM_HeatMethodPrepare)
    ->ArgName("mesh")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(10)
    ->Arg(11)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
