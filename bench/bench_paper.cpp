// SPDX-License-Identifier: MPL-2.0
// The first paper's cost comparison (§3.2, end): the Shape Histogram costs O(N_g^3) and the
// Reeb graph O(N log N) through Dijkstra, so at N = 100K vertices and N_g = 200 the paper
// predicts 8000K / 500K = 16 ("about 10x") in favour of the Reeb graph. Measured here, on the
// SAME meshes, together with the scaling series each claim rests on.
//
// Meshes (mesh argument = 10 * family + level; level k is the base split 1-to-4 k times):
//   family 0 (synthetic): synth::person(0) polygonised at 1563 vertices (cached in the temp
//     directory as an OFF file, since polygonising and skinning is the slow part), so level 3 is
//     the paper's N = 100K;
//   family 1 (real): CGAL bull.off (6200 vertices), so level 2 has 99K vertices.
//   Both are scaled to 1.8 m height (the Shape Histogram's r_max is in metres).
//
// Families (names say what they measure):
//   Paper/...            head-to-head at ~100K vertices: SH at N_g = 200, aMRG (mu + builder)
//                        and each part, one Dijkstra solve (the unit of the paper's estimate).
//   ShapeHistogram/Grid  SH descriptor against N_g (32..256) at 100K vertices, Complexity() fit.
//   ShapeHistogram/MeshSize  against N at N_g = 200, oN fit (see below).
//   ReebGraph/...        integral geodesic mu, builder (build_reeb_graph), aMRG builder from mu
//                        and the whole aMRG against N, oNLogN fits.
//   SRG/...              fiedler_vector (eigensolve), spectral_reeb_graph from phi_2, whole SRG.
//   MDS/...              canonical_form, full and landmark, against N.
//
// Default sizes: 6K..400K vertices (ReebGraph), 6K..100K (SRG), all of it in ~3 minutes on the
// 2-core VM. DESCRY_BENCH_LARGE=1 adds the 1.6M-vertex level (and 400K for SRG, 100K for
// landmark MDS); expect ~10 more minutes.
//
// Why oN for the SH against mesh size: at fixed N_g the voxel work (N_g^2 columns, N_g^3 cells
// binned at most) is a constant, and the rasteriser visits each triangle once, so the time is
// a + b F. Google Benchmark fits b N without the constant; scripts/bench_report.py also fits a + b N.

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <descry/amrg/amrg_descriptor.hpp>
#include <descry/geodesic/dijkstra.hpp>
#include <descry/histogram/shape_histogram_descriptor.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/io/write_mesh.hpp>
#include <descry/mds/canonical_form.hpp>
#include <descry/mesh/adjacency.hpp>
#include <descry/morse/integral_geodesic.hpp>
#include <descry/reeb/build_reeb_graph.hpp>
#include <descry/spectral/laplace_beltrami_eigs.hpp>
#include <descry/srg/srg_descriptor.hpp>
#include <descry/synth/sequence.hpp>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "support/meshes.hpp"

using namespace descry;

namespace {

bool large() {
  const char* e = std::getenv("DESCRY_BENCH_LARGE");
  return e && std::string(e) != "0" && std::string(e) != "";
}

// Midpoint 1-to-4 split (bench-local helper; the library has none). O(F) through the edge table.
EigenMesh subdivide(const EigenMesh& m) {
  const MeshAdjacency A = build_adjacency(m);
  const Index nv = A.num_vertices, ne = A.num_edges(), nf = A.num_faces;
  EigenMesh out;
  out.V.resize(nv + ne, 3);
  out.V.topRows(nv) = m.V;
  for (Index e = 0; e < ne; ++e) out.V.row(nv + e) = 0.5 * (m.V.row(A.edges(e, 0)) + m.V.row(A.edges(e, 1)));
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

// Height 1.8 m, standing on z = 0, centred in xy: both families in the same units.
EigenMesh normalised(EigenMesh m) {
  const Vector3 lo = m.V.colwise().minCoeff().transpose(), hi = m.V.colwise().maxCoeff().transpose();
  const double s = 1.8 / (hi - lo).maxCoeff();
  const Vector3 c(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lo.z());
  for (Index v = 0; v < m.V.rows(); ++v) m.V.row(v) = (s * (m.V.row(v).transpose() - c)).transpose();
  return m;
}

// A synthetic person at `vertices` target vertices, cached on disk across runs.
EigenMesh person_mesh(Index vertices) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("descry-bench-person0-" + std::to_string(vertices) + "-v1.off");
  if (std::filesystem::exists(path)) {
    try {
      return read_mesh(path);
    } catch (const std::exception&) {
      // A truncated file from an interrupted run: regenerate below.
    }
  }
  synth::PersonModelOptions o;
  o.vertices = vertices;
  EigenMesh m = synth::make_person_model(synth::person(0), o).rest_mesh;
  auto tmp = path;
  tmp.replace_extension(".tmp" + std::to_string(::getpid()) + ".off");
  write_mesh(tmp, m);
  std::filesystem::rename(tmp, path);  // atomic: concurrent runs never read a half-written file
  return m;
}

const EigenMesh& mesh(int id) {
  static std::map<int, std::unique_ptr<EigenMesh>> cache;
  auto& p = cache[id];
  if (!p) {
    const int family = id / 10, level = id % 10;
    if (level == 0)
      p = std::make_unique<EigenMesh>(family == 0
                                          ? normalised(person_mesh(1563))
                                          : normalised(read_mesh(test::cgal_mesh("meshes/bull.off"))));
    else
      p = std::make_unique<EigenMesh>(subdivide(mesh(id - 1)));
  }
  return *p;
}

// Small synthetic people polygonised directly (full MDS sizes).
const EigenMesh& small_person(Index vertices) {
  static std::map<Index, std::unique_ptr<EigenMesh>> cache;
  auto& p = cache[vertices];
  if (!p) p = std::make_unique<EigenMesh>(normalised(person_mesh(vertices)));
  return *p;
}

const VertexField& mu_values(int id) {
  static std::map<int, VertexField> cache;
  auto it = cache.find(id);
  if (it == cache.end()) {
    IntegralGeodesicOptions o;
    o.threads = 0;  // set-up only; not timed
    it = cache.emplace(id, IntegralGeodesic<DijkstraGeodesics>{o, {}}.values(mesh(id))).first;
  }
  return it->second;
}

const VertexField& phi2_values(int id) {
  static std::map<int, VertexField> cache;
  auto it = cache.find(id);
  if (it == cache.end()) it = cache.emplace(id, fiedler_vector(mesh(id))).first;
  return it->second;
}

void mesh_counters(benchmark::State& st, const EigenMesh& m) {
  st.counters["vertices"] = static_cast<double>(num_vertices(m));
  st.counters["faces"] = static_cast<double>(num_faces(m));
  st.SetComplexityN(num_vertices(m));
}

ShapeHistogramDescriptor shape_histogram(Index grid) {
  ShapeHistogramDescriptorOptions o;
  o.histogram.grid.resolution = grid;
  return ShapeHistogramDescriptor(o);
}

// ---- Shape Histogram -------------------------------------------------------------------------

void BM_ShapeHistogram(benchmark::State& st, int id, Index grid) {
  const EigenMesh& m = mesh(id);
  const ShapeHistogramDescriptor d = shape_histogram(grid);
  std::int64_t occupied = 0;
  for (auto _ : st) {
    const auto v = d.extract(m);
    occupied = v.occupied;
    benchmark::DoNotOptimize(occupied);
  }
  st.counters["vertices"] = static_cast<double>(num_vertices(m));
  st.counters["faces"] = static_cast<double>(num_faces(m));
  st.counters["grid"] = static_cast<double>(grid);
  st.counters["occupied"] = static_cast<double>(occupied);
}

// ---- Reeb graph (aMRG) -----------------------------------------------------------------------

void BM_IntegralGeodesic(benchmark::State& st, int id, unsigned threads) {
  const EigenMesh& m = mesh(id);
  IntegralGeodesic<DijkstraGeodesics> mu;
  mu.options.threads = threads;
  std::size_t bases = 0;
  for (auto _ : st) {
    const DijkstraGeodesics dj(m);  // its set-up is part of computing mu
    const auto r = mu.compute(m, dj);
    bases = r.bases.size();
    benchmark::DoNotOptimize(r.mu.data());
  }
  mesh_counters(st, m);
  st.counters["bases"] = static_cast<double>(bases);
  st.counters["threads"] = threads;
}

void BM_Dijkstra(benchmark::State& st, int id) {
  const EigenMesh& m = mesh(id);
  const DijkstraGeodesics dj(m);
  DijkstraGeodesics::Workspace ws;
  VertexField out(num_vertices(m));
  Index src = 0;
  for (auto _ : st) {
    const Index s[1] = {src};
    dj.distance_into(s, std::numeric_limits<double>::infinity(), ws,
                     std::span<double>(out.data(), out.size()));
    benchmark::DoNotOptimize(out.data());
    src = (src + 7919) % num_vertices(m);
  }
  mesh_counters(st, m);
}

void BM_ReebBuilder(benchmark::State& st, int id, Index resolution) {
  const EigenMesh& m = mesh(id);
  const VertexField& f = mu_values(id);
  ReebGraphOptions o;
  o.resolution = resolution;
  std::size_t nodes = 0;
  for (auto _ : st) {
    const ReebGraph g = build_reeb_graph(m, f, o);
    nodes = g.finest().nodes.size();
    benchmark::DoNotOptimize(nodes);
  }
  mesh_counters(st, m);
  st.counters["nodes"] = static_cast<double>(nodes);
}

void BM_AmrgFromMu(benchmark::State& st, int id) {
  const EigenMesh& m = mesh(id);
  const VertexField& f = mu_values(id);
  const AttributeSet set = tung_attributes();
  for (auto _ : st) benchmark::DoNotOptimize(build_amrg(m, f, 2, set));
  mesh_counters(st, m);
}

void BM_Amrg(benchmark::State& st, int id, unsigned threads) {
  const EigenMesh& m = mesh(id);
  AmrgOptions o;
  o.mu.threads = threads;
  const AmrgDescriptor d(o);
  for (auto _ : st) benchmark::DoNotOptimize(d.extract(m));
  mesh_counters(st, m);
  st.counters["threads"] = threads;
}

// ---- SRG ---------------------------------------------------------------------------------------

void BM_SrgEigensolve(benchmark::State& st, int id) {
  const EigenMesh& m = mesh(id);
  for (auto _ : st) benchmark::DoNotOptimize(fiedler_vector(m));
  mesh_counters(st, m);
}

void BM_SrgBuilder(benchmark::State& st, int id) {
  const EigenMesh& m = mesh(id);
  const VertexField& phi = phi2_values(id);
  for (auto _ : st) benchmark::DoNotOptimize(spectral_reeb_graph(m, phi));
  mesh_counters(st, m);
}

void BM_Srg(benchmark::State& st, int id) {
  const EigenMesh& m = mesh(id);
  const SrgDescriptor d;
  for (auto _ : st) benchmark::DoNotOptimize(d.extract(m));
  mesh_counters(st, m);
}

// ---- MDS ---------------------------------------------------------------------------------------

void BM_Mds(benchmark::State& st, const EigenMesh* m, MdsMethod method) {
  CanonicalFormOptions o;
  o.method = method;
  std::size_t rows = 0;
  for (auto _ : st) {
    const CanonicalForm cf = canonical_form(*m, o);
    rows = static_cast<std::size_t>(cf.points.rows());
    benchmark::DoNotOptimize(cf.points.data());
  }
  mesh_counters(st, *m);
  st.counters["points"] = static_cast<double>(rows);
  st.counters["landmarks"] = method == MdsMethod::landmark ? o.landmarks : 0;
}

// ---- registration --------------------------------------------------------------------------------

std::string family_name(int family) { return family == 0 ? "person" : "bull"; }
std::string mesh_name(int id) { return family_name(id / 10) + "x" + std::to_string(id % 10); }

template <class Fn>
benchmark::internal::Benchmark* add(const std::string& name, Fn&& fn) {
  // Process CPU time (all threads): on a shared machine the wall time of single-threaded code
  // includes waiting for a core; the CPU time of the whole process does not, and it also
  // covers any worker threads a step starts internally.
  return benchmark::RegisterBenchmark(name.c_str(), std::forward<Fn>(fn))
      ->Unit(benchmark::kMillisecond)
      ->MeasureProcessCPUTime();
}

void register_all() {
  const bool big = large();
  // Head-to-head at ~100K vertices: person x3 (100K) and bull x2 (99K).
  for (int id : {3, 12}) {
    const std::string at = "/mesh:" + mesh_name(id);
    add("Paper/ShapeHistogram_Ng200" + at, [id](benchmark::State& s) {
      BM_ShapeHistogram(s, id, 200);
    })->MinTime(1.0);
    add("Paper/Amrg_total_threads1" + at, [id](benchmark::State& s) { BM_Amrg(s, id, 1); })->Iterations(2);
    add("Paper/Amrg_total_threads2" + at, [id](benchmark::State& s) { BM_Amrg(s, id, 2); })
        ->Iterations(2)
        ->UseRealTime();
    add("Paper/IntegralGeodesic_threads1" + at, [id](benchmark::State& s) {
      BM_IntegralGeodesic(s, id, 1);
    })->Iterations(2);
    add("Paper/AmrgBuilderFromMu" + at, [id](benchmark::State& s) { BM_AmrgFromMu(s, id); });
    add("Paper/ReebBuilder_R2" + at, [id](benchmark::State& s) { BM_ReebBuilder(s, id, 2); });
    add("Paper/DijkstraOneSource" + at, [id](benchmark::State& s) { BM_Dijkstra(s, id); });
  }

  // Shape Histogram against N_g at 100K vertices (both families); one family per mesh so that
  // Complexity() fits over its N_g values.
  for (int id : {3, 12})
    add("ShapeHistogram/Grid/mesh:" + mesh_name(id),
        [id](benchmark::State& s) {
          BM_ShapeHistogram(s, id, static_cast<Index>(s.range(0)));
          s.SetComplexityN(s.range(0));
        })
        ->ArgName("Ng")
        ->Arg(32)
        ->Arg(64)
        ->Arg(128)
        ->Arg(200)
        ->Arg(256)
        ->Complexity();

  // Against mesh size at N_g = 200 (level: base split k times).
  const int top = big ? 5 : 4;
  for (int family : {0, 1}) {
    auto* b =
        add("ShapeHistogram/MeshSize_Ng200/family:" + family_name(family), [family](benchmark::State& s) {
          const int id = 10 * family + static_cast<int>(s.range(0));
          BM_ShapeHistogram(s, id, 200);
          s.SetComplexityN(num_vertices(mesh(id)));
        });
    b->ArgName("level")->DenseRange(0, top - family)->Complexity(benchmark::oN);
  }

  // Reeb graph against N: 6K..400K vertices (1.6M with DESCRY_BENCH_LARGE).
  for (int family : {0, 1}) {
    const std::string fam = "/family:" + family_name(family);
    const int lo = family == 0 ? 1 : 0, hi = top - family;
    add("ReebGraph/IntegralGeodesic_threads1" + fam,
        [family](benchmark::State& s) {
          BM_IntegralGeodesic(s, 10 * family + static_cast<int>(s.range(0)), 1);
        })
        ->ArgName("level")
        ->DenseRange(lo, hi)
        ->Iterations(1)
        ->Complexity(benchmark::oNLogN);
    add("ReebGraph/Builder_R2" + fam,
        [family](benchmark::State& s) { BM_ReebBuilder(s, 10 * family + static_cast<int>(s.range(0)), 2); })
        ->ArgName("level")
        ->DenseRange(lo, hi)
        ->Complexity(benchmark::oNLogN);
    add("ReebGraph/AmrgBuilderFromMu" + fam,
        [family](benchmark::State& s) { BM_AmrgFromMu(s, 10 * family + static_cast<int>(s.range(0))); })
        ->ArgName("level")
        ->DenseRange(lo, hi)
        ->Complexity(benchmark::oNLogN);
    add("ReebGraph/Amrg_total_threads1" + fam,
        [family](benchmark::State& s) { BM_Amrg(s, 10 * family + static_cast<int>(s.range(0)), 1); })
        ->ArgName("level")
        ->DenseRange(lo, hi)
        ->Iterations(1)
        ->Complexity(benchmark::oNLogN);
  }

  // SRG against N: 6K..100K (400K with DESCRY_BENCH_LARGE).
  for (int family : {0, 1}) {
    const std::string fam = "/family:" + family_name(family);
    const int lo = family == 0 ? 1 : 0, hi = (big ? 4 : 3) - family;
    add("SRG/Eigensolve" + fam,
        [family](benchmark::State& s) { BM_SrgEigensolve(s, 10 * family + static_cast<int>(s.range(0))); })
        ->ArgName("level")
        ->DenseRange(lo, hi)
        ->Iterations(1)
        ->Complexity(benchmark::oNLogN);
    add("SRG/BuilderFromPhi2" + fam,
        [family](benchmark::State& s) { BM_SrgBuilder(s, 10 * family + static_cast<int>(s.range(0))); })
        ->ArgName("level")
        ->DenseRange(lo, hi)
        ->Complexity(benchmark::oNLogN);
    add("SRG/Total" + fam,
        [family](benchmark::State& s) { BM_Srg(s, 10 * family + static_cast<int>(s.range(0))); })
        ->ArgName("level")
        ->DenseRange(lo, hi)
        ->Iterations(1)
        ->Complexity(benchmark::oNLogN);
  }

  // MDS canonical form: full (#V fast-marching sources, 16 #V^2 bytes) on directly polygonised
  // people, and landmark (150 landmarks) on the subdivided person.
  add("MDS/Full",
      [](benchmark::State& s) { BM_Mds(s, &small_person(static_cast<Index>(s.range(0))), MdsMethod::full); })
      ->ArgName("target_vertices")
      ->Arg(500)
      ->Arg(1000)
      ->Arg(2000)
      ->Iterations(1)
      ->Complexity();
  add("MDS/Landmark150/family:person",
      [](benchmark::State& s) { BM_Mds(s, &mesh(static_cast<int>(s.range(0))), MdsMethod::landmark); })
      ->ArgName("level")
      ->DenseRange(0, big ? 3 : 2)
      ->Iterations(1)
      ->Complexity();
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
