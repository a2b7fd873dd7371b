// SPDX-License-Identifier: MPL-2.0
// Laplace-Beltrami and heat-method benchmarks against mesh size, with baselines measured in the
// same run: scipy eigsh (bench/baseline_scipy_eigsh.py, if /usr/bin/python3 has scipy) for the
// second eigenpair, and CGAL's Heat_method_3 (if libcgal-dev is installed) for the heat method.
// A ratio table (wall times) is printed after the Google Benchmark output. The heat set-up
// factors its matrices on two threads, so it is registered with UseRealTime (wall time).
//
// Meshes: icospheres at levels 5..7 (10K..164K vertices) and CGAL meshes from ~10K to ~180K
// vertices (the largest is refined_elephant after one 1-to-4 midpoint subdivision).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <descry/geodesic/heat_method.hpp>
#include <descry/io/read_mesh.hpp>
#include <descry/linalg/cotan_laplacian.hpp>
#include <descry/linalg/mass_matrix.hpp>
#include <descry/linalg/sparse_ldlt.hpp>
#include <descry/linalg/supernodal_cholesky.hpp>
#include <descry/spectral/laplace_beltrami_eigs.hpp>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "support/meshes.hpp"

#if __has_include(<CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>)
#ifndef CGAL_EIGEN3_ENABLED
#define CGAL_EIGEN3_ENABLED 1
#endif
#include <CGAL/Heat_method_3/Surface_mesh_geodesic_distances_3.h>
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#define DESCRY_BENCH_HAVE_CGAL 1
#endif

namespace {

using descry::EigenMesh;
using descry::Index;
using Clock = std::chrono::steady_clock;

// 1-to-4 midpoint subdivision (geometry unchanged): a bigger real mesh from a CGAL one.
EigenMesh subdivide(const EigenMesh& m) {
  std::map<std::pair<Index, Index>, Index> mid;
  std::vector<Eigen::RowVector3d> V;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) V.push_back(m.V.row(i));
  auto midpoint = [&](Index a, Index b) {
    const auto key = std::minmax(a, b);
    const auto it = mid.find(key);
    if (it != mid.end()) return it->second;
    V.push_back(0.5 * (V[a] + V[b]));
    return mid[key] = static_cast<Index>(V.size() - 1);
  };
  EigenMesh out;
  out.F.resize(4 * m.F.rows(), 3);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Index a = m.F(f, 0), b = m.F(f, 1), c = m.F(f, 2);
    const Index ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    out.F.row(4 * f) << a, ab, ca;
    out.F.row(4 * f + 1) << b, bc, ab;
    out.F.row(4 * f + 2) << c, ca, bc;
    out.F.row(4 * f + 3) << ab, bc, ca;
  }
  out.V.resize(static_cast<Eigen::Index>(V.size()), 3);
  for (std::size_t i = 0; i < V.size(); ++i) out.V.row(static_cast<Eigen::Index>(i)) = V[i];
  return out;
}

struct BenchMesh {
  std::string name;
  EigenMesh mesh;
};

// Family "ico": icosphere levels; family "cgal": real meshes. Built once, on first use.
const std::vector<BenchMesh>& family(const std::string& which) {
  static std::map<std::string, std::vector<BenchMesh>> cache;
  auto it = cache.find(which);
  if (it != cache.end()) return it->second;
  std::vector<BenchMesh> out;
  if (which == "ico") {
    for (int level : {5, 6, 7})
      out.push_back({"icosphere" + std::to_string(level), descry::test::icosphere(level)});
  } else {
    for (const char* f : {"ChineseDragon-10kv", "armadillo", "refined_elephant"})
      out.push_back({f, descry::read_mesh(descry::test::cgal_mesh(std::string("meshes/") + f + ".off"))});
    out.push_back({"refined_elephant_x4", subdivide(out.back().mesh)});
  }
  return cache[which] = std::move(out);
}

// Seconds per iteration of every benchmark, keyed by "what|mesh", one value per repetition,
// for the ratio table (which takes their median).
std::map<std::string, std::vector<double>>& timings() {
  static std::map<std::string, std::vector<double>> t;
  return t;
}

void record(const std::string& what, const BenchMesh& m, double seconds_per_iter) {
  timings()[what + "|" + m.name].push_back(seconds_per_iter);
}

// CPU time of the whole process (all threads), in seconds: Google Benchmark's CPU column is
// the main thread's only, which understates the two-thread heat set-up.
double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

template <class F>
void timed_loop(benchmark::State& state, const std::string& what, const BenchMesh& m, F&& body) {
  double total = 0.0, cpu = 0.0;
  std::int64_t n = 0;
  for (auto _ : state) {
    const auto t0 = Clock::now();
    const double c0 = process_cpu_seconds();
    body();
    cpu += process_cpu_seconds() - c0;
    total += std::chrono::duration<double>(Clock::now() - t0).count();
    ++n;
  }
  state.SetComplexityN(descry::num_vertices(m.mesh));
  state.counters["vertices"] = descry::num_vertices(m.mesh);
  // On a loaded machine wall times include waiting for a core; all threads' CPU time does not.
  if (n) state.counters["process_cpu_ms"] = 1e3 * cpu / static_cast<double>(n);
  if (n) record(what, m, total / static_cast<double>(n));
}

void bm_assembly(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  timed_loop(state, "assembly", m, [&] {
    auto C = descry::cotan_laplacian(m.mesh);
    auto a = descry::vertex_areas(m.mesh);
    benchmark::DoNotOptimize(C);
    benchmark::DoNotOptimize(a);
  });
}

void bm_factor(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  const auto C = descry::cotan_laplacian(m.mesh);
  const auto a = descry::vertex_areas(m.mesh);
  Eigen::SparseMatrix<double> A = C;
  const double sigma = -1e-6 / a.sum();
  for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) -= sigma * a[i];
  timed_loop(state, "factor", m, [&] {
    const descry::SparseLdlt ldlt(A, descry::fill_reducing_ordering(A, m.mesh.V));
    benchmark::DoNotOptimize(ldlt.factor_nonzeros());
  });
}

// The same factorisation with Eigen's default AMD ordering, for reference.
void bm_factor_amd(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  const auto C = descry::cotan_laplacian(m.mesh);
  const auto a = descry::vertex_areas(m.mesh);
  Eigen::SparseMatrix<double> A = C;
  const double sigma = -1e-6 / a.sum();
  for (Eigen::Index i = 0; i < A.rows(); ++i) A.coeffRef(i, i) -= sigma * a[i];
  timed_loop(state, "factor_amd", m, [&] {
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
    benchmark::DoNotOptimize(ldlt.info());
  });
}

// The numeric factorisation of C + 1e-3 R by each backend with ONE ordering (analyse_ordering's
// automatic choice, computed once outside the timing): Eigen's SimplicialLDLT, descry's
// supernodal one (symbolic analysis + numeric, on 1 and 2 threads; and numeric only, the heat
// method's second factorisation), CHOLMOD's supernodal (its analysis + copy). Same matrices as
// the backend comparison in linalg/sparse_ldlt.hpp's documentation.
struct FactorCase {
  Eigen::SparseMatrix<double> A;
  descry::LdltOrdering order;
  std::shared_ptr<const descry::SupernodalSymbolic> symbolic;
};
const FactorCase& factor_case(const BenchMesh& m) {
  static std::map<std::string, FactorCase> cache;
  auto it = cache.find(m.name);
  if (it != cache.end()) return it->second;
  FactorCase c;
  c.A = descry::cotan_laplacian(m.mesh);
  const auto a = descry::vertex_areas(m.mesh);
  for (Eigen::Index i = 0; i < c.A.rows(); ++i) c.A.coeffRef(i, i) += 1e-3 * a[i];
  c.A.makeCompressed();
  c.order = descry::analyse_ordering(c.A, m.mesh.V);
  c.symbolic =
      std::make_shared<const descry::SupernodalSymbolic>(descry::supernodal_analysis(c.A, c.order.P));
  return cache[m.name] = std::move(c);
}

void bm_factor_backend(benchmark::State& state, const std::string& fam, descry::LdltBackend backend,
                       int threads, bool numeric_only, const std::string& key) {
  const auto& m = family(fam)[state.range(0)];
  const FactorCase& c = factor_case(m);
  timed_loop(state, key, m, [&] {
    if (numeric_only) {
      const descry::SparseLdlt f(c.A, c.symbolic, "bench", threads);
      benchmark::DoNotOptimize(f.factor_nonzeros());
    } else {
      const descry::SparseLdlt f(c.A, c.order.P, "bench", backend, threads);
      benchmark::DoNotOptimize(f.factor_nonzeros());
    }
  });
  state.counters["nnz_L"] = c.symbolic->nonzeros;
  state.counters["flops_per_entry"] = c.symbolic->flops / (c.symbolic->nonzeros + c.symbolic->n);
}
void bm_factor_eigen(benchmark::State& s, const std::string& f) {
  bm_factor_backend(s, f, descry::LdltBackend::eigen, 1, false, "factor_eigen");
}
void bm_factor_sn1(benchmark::State& s, const std::string& f) {
  bm_factor_backend(s, f, descry::LdltBackend::supernodal, 1, false, "factor_sn1");
}
void bm_factor_sn2(benchmark::State& s, const std::string& f) {
  bm_factor_backend(s, f, descry::LdltBackend::supernodal, 2, false, "factor_sn2");
}
void bm_factor_sn_numeric1(benchmark::State& s, const std::string& f) {
  bm_factor_backend(s, f, descry::LdltBackend::supernodal, 1, true, "factor_sn_num1");
}
void bm_factor_sn_numeric2(benchmark::State& s, const std::string& f) {
  bm_factor_backend(s, f, descry::LdltBackend::supernodal, 2, true, "factor_sn_num2");
}
void bm_factor_cholmod(benchmark::State& s, const std::string& f) {
  bm_factor_backend(s, f, descry::LdltBackend::cholmod, 1, false, "factor_cholmod");
}

// The second eigenpair as a user gets it: assembly + factorisation + Lanczos (k = 3 including
// the constant); scipy's figure times eigsh only (factorisation + Lanczos), so this is conservative.
void bm_eigs(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  int solves = 0;
  timed_loop(state, "eigs_k3", m, [&] {
    const auto r = descry::laplace_beltrami_eigs(m.mesh, {.k = 3, .mass = descry::MassType::barycentric});
    solves = r.operations;
    benchmark::DoNotOptimize(r.eigenvalues.data());
  });
  state.counters["solves"] = solves;  // back-substitutions of the Lanczos passes
}

// More eigenpairs (k = 6, 10 including the constant), default options.
template <int K>
void bm_eigs_k(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  int solves = 0;
  timed_loop(state, "eigs_k" + std::to_string(K), m, [&] {
    const auto r = descry::laplace_beltrami_eigs(m.mesh, {.k = K, .mass = descry::MassType::barycentric});
    solves = r.operations;
    benchmark::DoNotOptimize(r.eigenvalues.data());
  });
  state.counters["solves"] = solves;
}

// The same with the Eigen SimplicialLDLT backend (the only one before CHOLMOD): before/after.
void bm_eigs_eigen(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  timed_loop(state, "eigs_k3_eigen", m, [&] {
    const auto r = descry::laplace_beltrami_eigs(
        m.mesh, {.k = 3, .mass = descry::MassType::barycentric, .backend = descry::LdltBackend::eigen});
    benchmark::DoNotOptimize(r.eigenvalues.data());
  });
}

void bm_heat_setup_eigen(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  timed_loop(state, "heat_setup_eigen", m, [&] {
    descry::HeatMethod hm(m.mesh, {.backend = descry::LdltBackend::eigen});
    benchmark::DoNotOptimize(hm.time_step());
  });
}

void bm_heat_query_eigen(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  const descry::HeatMethod hm(m.mesh, {.backend = descry::LdltBackend::eigen});
  const Index n = descry::num_vertices(m.mesh);
  Index next = 0;
  timed_loop(state, "heat_source_eigen", m, [&] {
    const std::array<Index, 1> src{next};
    next = static_cast<Index>((next + 7919) % n);
    auto d = hm.distance(src);
    benchmark::DoNotOptimize(d.data());
  });
}

void bm_heat_setup(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  timed_loop(state, "heat_setup", m, [&] {
    descry::HeatMethod hm(m.mesh);
    benchmark::DoNotOptimize(hm.time_step());
  });
}

void bm_heat_setup_1t(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  timed_loop(state, "heat_setup_1t", m, [&] {
    descry::HeatMethod hm(m.mesh, {.parallel_setup = false});
    benchmark::DoNotOptimize(hm.time_step());
  });
}

void bm_heat_query(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  const descry::HeatMethod hm(m.mesh);
  const Index n = descry::num_vertices(m.mesh);
  Index next = 0;
  timed_loop(state, "heat_source", m, [&] {
    const std::array<Index, 1> src{next};
    next = static_cast<Index>((next + 7919) % n);
    auto d = hm.distance(src);
    benchmark::DoNotOptimize(d.data());
  });
}

// scipy eigsh run by /usr/bin/python3 on the same mesh (written to a temporary OFF file).
void bm_scipy(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  const std::filesystem::path script =
      std::filesystem::path(__FILE__).parent_path() / "baseline_scipy_eigsh.py";
  const std::filesystem::path off =
      std::filesystem::temp_directory_path() / ("descry_bench_" + m.name + ".off");
  descry::write_mesh(off, m.mesh);
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const std::string cmd = python + " " + script.string() + " " + off.string() + " 3 2>/dev/null";
  double total = 0.0, cpu_total = 0.0;
  std::int64_t n = 0;
  for (auto _ : state) {
    std::string out;
    if (FILE* p = popen(cmd.c_str(), "r")) {
      std::array<char, 4096> buf{};
      while (fgets(buf.data(), buf.size(), p)) out += buf.data();
      pclose(p);
    }
    const auto pos = out.find("\"seconds\": ");
    if (pos == std::string::npos) {
      state.SkipWithError("scipy baseline unavailable (python3-scipy missing?)");
      break;
    }
    const double s = std::stod(out.substr(pos + 11));
    state.SetIterationTime(s);
    total += s;
    const auto cpos = out.find("\"cpu_seconds\": ");
    if (cpos != std::string::npos) cpu_total += std::stod(out.substr(cpos + 15));
    ++n;
  }
  // scipy's own process CPU time (one thread), to compare with descry's CPU time when the
  // machine is loaded and wall times drift.
  if (n) state.counters["cpu_ms"] = 1e3 * cpu_total / static_cast<double>(n);
  std::filesystem::remove(off);
  state.SetComplexityN(descry::num_vertices(m.mesh));
  if (n) record("scipy_eigsh_k3", m, total / static_cast<double>(n));
}

#ifdef DESCRY_BENCH_HAVE_CGAL
using CgalKernel = CGAL::Simple_cartesian<double>;
using CgalMesh = CGAL::Surface_mesh<CgalKernel::Point_3>;
using CgalVertex = boost::graph_traits<CgalMesh>::vertex_descriptor;
using CgalHeat = CGAL::Heat_method_3::Surface_mesh_geodesic_distances_3<CgalMesh>;

std::unique_ptr<CgalMesh> to_cgal(const EigenMesh& m) {
  auto sm = std::make_unique<CgalMesh>();
  std::vector<CgalVertex> vs;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    vs.push_back(sm->add_vertex({m.V(i, 0), m.V(i, 1), m.V(i, 2)}));
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) sm->add_face(vs[m.F(f, 0)], vs[m.F(f, 1)], vs[m.F(f, 2)]);
  return sm;
}

void bm_cgal_setup(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  const auto sm = to_cgal(m.mesh);
  timed_loop(state, "cgal_heat_setup", m, [&] {
    CgalHeat hm(*sm);
    benchmark::DoNotOptimize(&hm);
  });
}

void bm_cgal_query(benchmark::State& state, const std::string& fam) {
  const auto& m = family(fam)[state.range(0)];
  auto sm = to_cgal(m.mesh);
  auto dist = sm->add_property_map<CgalVertex, double>("v:distance", 0).first;
  CgalHeat hm(*sm);
  // One warm-up query outside the timing (first-touch allocations of the property maps).
  hm.add_source(*vertices(*sm).begin());
  hm.estimate_geodesic_distances(dist);
  const auto n = static_cast<std::size_t>(sm->number_of_vertices());
  std::size_t next = 0;
  timed_loop(state, "cgal_heat_source", m, [&] {
    hm.clear_sources();
    hm.add_source(CgalVertex(static_cast<CgalMesh::size_type>(next)));
    next = (next + 7919) % n;
    hm.estimate_geodesic_distances(dist);
    benchmark::DoNotOptimize(&dist);
  });
}
#endif

void register_all() {
  for (const std::string fam : {"ico", "cgal"}) {
    const int count = fam == "ico" ? 3 : 4;
    // real_time: multi-threaded benchmarks are reported (and compared) in wall time.
    auto reg = [&](const std::string& name, void (*fn)(benchmark::State&, const std::string&),
                   bool manual = false, bool real_time = false) {
      auto* b = benchmark::RegisterBenchmark((name + "/" + fam).c_str(),
                                             [fn, fam](benchmark::State& s) { fn(s, fam); });
      b->DenseRange(0, count - 1)->Unit(benchmark::kMillisecond)->Complexity();
      if (manual)
        b->UseManualTime()->Iterations(1);
      else
        b->MinTime(0.3);
      if (real_time) b->UseRealTime();
    };
    reg("assembly", bm_assembly);
    reg("factor_ldlt_descry", bm_factor);
    reg("factor_ldlt_amd", bm_factor_amd);
    reg("factor_ldlt_eigen_same_order", bm_factor_eigen);
    reg("factor_ldlt_supernodal_1thread", bm_factor_sn1);
    reg("factor_ldlt_supernodal_2threads", bm_factor_sn2, false, true);
    reg("factor_ldlt_supernodal_numeric_1thread", bm_factor_sn_numeric1);
    reg("factor_ldlt_supernodal_numeric_2threads", bm_factor_sn_numeric2, false, true);
    if (descry::cholmod_available) reg("factor_ldlt_cholmod", bm_factor_cholmod);
    reg("eigs_k3", bm_eigs);
    reg("eigs_k6", bm_eigs_k<6>);
    reg("eigs_k10", bm_eigs_k<10>);
    if (descry::cholmod_available) {
      reg("eigs_k3_eigen_backend", bm_eigs_eigen);
      reg("heat_setup_eigen_backend", bm_heat_setup_eigen, false, true);
      reg("heat_per_source_eigen_backend", bm_heat_query_eigen);
    }
    reg("scipy_eigsh_k3", bm_scipy, true);
    reg("heat_setup", bm_heat_setup, false, true);
    reg("heat_setup_1thread", bm_heat_setup_1t);
    reg("heat_per_source", bm_heat_query);
#ifdef DESCRY_BENCH_HAVE_CGAL
    reg("cgal_heat_setup", bm_cgal_setup);
    reg("cgal_heat_per_source", bm_cgal_query);
#endif
  }
}

void print_ratios() {
  const auto& t = timings();
  auto get = [&](const std::string& k) {
    const auto it = t.find(k);
    if (it == t.end() || it->second.empty()) return -1.0;
    std::vector<double> v = it->second;
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  std::printf(
      "\nRatios measured in this run (descry / baseline, medians over repetitions; < 1 means descry is "
      "faster)\n");
  std::printf("%-22s %9s | %10s %10s %6s | %10s %10s %6s %6s | %10s %10s %6s | %6s\n", "mesh", "#V",
              "eigs ms", "scipy ms", "ratio", "heat set", "CGAL set", "ratio", "1 thr", "heat/src",
              "CGAL/src", "ratio", "ND/AMD");
  for (const std::string fam : {"ico", "cgal"})
    for (const auto& m : family(fam)) {
      const double e = get("eigs_k3|" + m.name), s = get("scipy_eigsh_k3|" + m.name);
      const double hs = get("heat_setup|" + m.name), cs = get("cgal_heat_setup|" + m.name);
      const double hq = get("heat_source|" + m.name), cq = get("cgal_heat_source|" + m.name);
      const double h1 = get("heat_setup_1t|" + m.name);
      const double fn = get("factor|" + m.name), fa = get("factor_amd|" + m.name);
      auto ratio = [](double a, double b) { return a > 0 && b > 0 ? a / b : -1.0; };
      std::printf(
          "%-22s %9d | %10.1f %10.1f %6.2f | %10.1f %10.1f %6.2f %6.2f | %10.2f %10.2f %6.2f | %6.2f\n",
          m.name.c_str(), static_cast<int>(descry::num_vertices(m.mesh)), 1e3 * e, 1e3 * s, ratio(e, s),
          1e3 * hs, 1e3 * cs, ratio(hs, cs), ratio(h1, cs), 1e3 * hq, 1e3 * cq, ratio(hq, cq), ratio(fn, fa));
    }
  std::printf(
      "(-1: baseline not available in this build or run; '1 thr': heat set-up with parallel_setup = false;\n"
      " ND/AMD: LDLT time with descry's ordering choice (incl. choosing) over Eigen's default AMD)\n");
  std::printf(
      "\nSparse Cholesky backend: descry supernodal (default); the same ratios with the Eigen "
      "SimplicialLDLT backend:\n");
  std::printf("%-22s %9s | %10s %6s | %10s %6s | %10s %6s\n", "mesh", "#V", "eigs ms", "ratio", "heat set",
              "ratio", "heat/src", "ratio");
  for (const std::string fam : {"ico", "cgal"})
    for (const auto& m : family(fam)) {
      auto ratio = [](double a, double b) { return a > 0 && b > 0 ? a / b : -1.0; };
      const double e = get("eigs_k3_eigen|" + m.name), s = get("scipy_eigsh_k3|" + m.name);
      const double hs = get("heat_setup_eigen|" + m.name), cs = get("cgal_heat_setup|" + m.name);
      const double hq = get("heat_source_eigen|" + m.name), cq = get("cgal_heat_source|" + m.name);
      std::printf("%-22s %9d | %10.1f %6.2f | %10.1f %6.2f | %10.2f %6.2f\n", m.name.c_str(),
                  static_cast<int>(descry::num_vertices(m.mesh)), 1e3 * e, ratio(e, s), 1e3 * hs,
                  ratio(hs, cs), 1e3 * hq, ratio(hq, cq));
    }
  std::printf("\nFactorisation of C + 1e-3 R, one ordering: backend / Eigen SimplicialLDLT (same run)\n");
  std::printf("%-22s %9s | %10s | %7s %7s | %7s %7s | %7s\n", "mesh", "#V", "Eigen ms", "sn 1t", "sn 2t",
              "num 1t", "num 2t", "CHOLMOD");
  for (const std::string fam : {"ico", "cgal"})
    for (const auto& m : family(fam)) {
      auto ratio = [](double a, double b) { return a > 0 && b > 0 ? a / b : -1.0; };
      const double e = get("factor_eigen|" + m.name);
      if (e < 0) continue;
      std::printf("%-22s %9d | %10.2f | %7.2f %7.2f | %7.2f %7.2f | %7.2f\n", m.name.c_str(),
                  static_cast<int>(descry::num_vertices(m.mesh)), 1e3 * e,
                  ratio(get("factor_sn1|" + m.name), e), ratio(get("factor_sn2|" + m.name), e),
                  ratio(get("factor_sn_num1|" + m.name), e), ratio(get("factor_sn_num2|" + m.name), e),
                  ratio(get("factor_cholmod|" + m.name), e));
    }
  std::printf("(sn: symbolic analysis + numeric factorisation; num: numeric only, one analysis reused)\n");
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  print_ratios();
  return 0;
}
