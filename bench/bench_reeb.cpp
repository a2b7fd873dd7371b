// SPDX-License-Identifier: MPL-2.0
// The Reeb graph builder against N at fixed R (Morse values precomputed, so only the sweep is
// timed), and the integral geodesic mu against N and base count.
//
// Meshes (mesh argument): 0..3 = tori of 6.5K, 26K, 104K, 416K vertices (tests::torus);
// 10..11 = CGAL armadillo (26K) and armadillo split 1-to-4 once (104K vertices, 208K faces: the
// reference mesh of issue 5, where VTK's vtkReebGraph::Build takes 28.8 s; goal < 150 ms).
//
// Ratios to read off (same run): BM_ReebBuild / BM_Adjacency (the builder against the bare
// O(F log F) edge table it starts with) and BM_ReebBuild/mesh:11 against the 150 ms goal.

#include <benchmark/benchmark.h>

#include <descry/geodesic/dijkstra.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/mesh/adjacency.hpp>
#include <descry/morse/height.hpp>
#include <descry/morse/integral_geodesic.hpp>
#include <descry/reeb/build_reeb_graph.hpp>
#include <map>
#include <memory>
#include <vector>

#include "support/meshes.hpp"

using namespace descry;

namespace {

// Midpoint 1-to-4 split (bench-local copy; no such helper in the library yet).
EigenMesh subdivide(const EigenMesh& m) {
  std::map<std::pair<Index, Index>, Index> mid;
  std::vector<Vector3> V;
  for (Index v = 0; v < m.V.rows(); ++v) V.push_back(m.V.row(v).transpose());
  auto midpoint = [&](Index a, Index b) {
    const auto key = std::minmax(a, b);
    const auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    V.push_back(0.5 * (V[a] + V[b]));
    return mid[key] = static_cast<Index>(V.size() - 1);
  };
  EigenMesh out;
  out.F.resize(4 * m.F.rows(), 3);
  for (Index f = 0; f < m.F.rows(); ++f) {
    const Index a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const Index ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out.F.row(4 * f) << a, ab, ca;
    out.F.row(4 * f + 1) << b, bc, ab;
    out.F.row(4 * f + 2) << c, ca, bc;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  out.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (std::size_t v = 0; v < V.size(); ++v) out.V.row(static_cast<Eigen::Index>(v)) = V[v].transpose();
  return out;
}

const EigenMesh& mesh(int id) {
  static std::map<int, std::unique_ptr<EigenMesh>> cache;
  auto& p = cache[id];
  if (!p) {
    if (id < 10) {
      const int nu = 114 << id;  // nu * nu / 2 vertices
      p = std::make_unique<EigenMesh>(test::torus(nu, nu / 2));
    } else {
      EigenMesh m = read_mesh(test::cgal_mesh("meshes/armadillo.off"));
      for (int k = 10; k < id; ++k) m = subdivide(m);
      p = std::make_unique<EigenMesh>(std::move(m));
    }
  }
  return *p;
}

const VertexField& height_values(int id) {
  static std::map<int, VertexField> cache;
  auto it = cache.find(id);
  if (it == cache.end())
    it = cache.emplace(id, Normalized<HeightFunction>{{Vector3(0.31, 0.17, 0.93)}}.values(mesh(id))).first;
  return it->second;
}

void BM_Adjacency(benchmark::State& st) {
  const EigenMesh& m = mesh(static_cast<int>(st.range(0)));
  for (auto _ : st) benchmark::DoNotOptimize(build_adjacency(m));
  st.SetComplexityN(m.V.rows());
  st.counters["vertices"] = static_cast<double>(m.V.rows());
}

void BM_ReebBuild(benchmark::State& st) {
  const int id = static_cast<int>(st.range(0));
  const EigenMesh& m = mesh(id);
  const VertexField& f = height_values(id);
  ReebGraphOptions o;
  o.resolution = static_cast<Index>(st.range(1));
  std::size_t nodes = 0;
  for (auto _ : st) {
    const ReebGraph g = build_reeb_graph(m, f, o);
    nodes = g.finest().nodes.size();
    benchmark::DoNotOptimize(nodes);
  }
  st.SetComplexityN(m.V.rows());
  st.counters["vertices"] = static_cast<double>(m.V.rows());
  st.counters["nodes"] = static_cast<double>(nodes);
}

void BM_ReebBuildTopologyOnly(benchmark::State& st) {
  const int id = static_cast<int>(st.range(0));
  const EigenMesh& m = mesh(id);
  const VertexField& f = height_values(id);
  ReebGraphOptions o;
  o.resolution = static_cast<Index>(st.range(1));
  o.keep_regions = false;
  for (auto _ : st) benchmark::DoNotOptimize(build_reeb_graph(m, f, o));
  st.SetComplexityN(m.V.rows());
}

void BM_IntegralGeodesic(benchmark::State& st) {
  const EigenMesh& m = mesh(static_cast<int>(st.range(0)));
  const DijkstraGeodesics dj(m);
  IntegralGeodesic<DijkstraGeodesics> mu;
  mu.options.c = 0.005 * static_cast<double>(st.range(1)) / 100.0;  // second arg: c in units of 5e-5
  mu.options.threads = static_cast<unsigned>(st.range(2));
  std::size_t bases = 0;
  for (auto _ : st) {
    const auto r = mu.compute(m, dj);
    bases = r.bases.size();
    benchmark::DoNotOptimize(r.mu.data());
  }
  st.SetComplexityN(m.V.rows());
  st.counters["bases"] = static_cast<double>(bases);
  st.counters["vertices"] = static_cast<double>(m.V.rows());
}

}  // namespace

BENCHMARK(BM_Adjacency)
    ->ArgName("mesh")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNLogN);
BENCHMARK(BM_ReebBuild)
    ->ArgNames({"mesh", "R"})
    ->Args({0, 6})
    ->Args({1, 6})
    ->Args({2, 6})
    ->Args({3, 6})
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNLogN);
BENCHMARK(BM_ReebBuild)
    ->ArgNames({"mesh", "R"})
    ->Args({11, 4})
    ->Args({11, 6})
    ->Args({11, 8})
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Adjacency)->ArgName("mesh")->Arg(11)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReebBuildTopologyOnly)->ArgNames({"mesh", "R"})->Args({11, 6})->Unit(benchmark::kMillisecond);
// Integral geodesic: N at c = 0.005 (args: mesh, c / 5e-5, threads), then base count at fixed N.
BENCHMARK(BM_IntegralGeodesic)
    ->ArgNames({"mesh", "c", "threads"})
    ->Args({0, 100, 2})
    ->Args({1, 100, 2})
    ->Args({10, 100, 2})
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNLogN)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK(BM_IntegralGeodesic)
    ->ArgNames({"mesh", "c", "threads"})
    ->Args({0, 400, 2})
    ->Args({0, 25, 2})
    ->Args({0, 100, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

BENCHMARK_MAIN();
