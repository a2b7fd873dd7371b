// SPDX-License-Identifier: MPL-2.0
// MDS canonical forms against N: full classical MDS (all-pairs geodesics + eigensolver) and
// landmark MDS (150 farthest-point landmarks), on subdivided icospheres and the CGAL armadillo;
// and the Hausdorff distance against the point count, k-d tree against brute force (baseline in
// the same run, small sizes only since it is O(n m)); and the MdsDescriptor per frame with the
// reproduction's settings (landmark MDS, 100 landmarks, 300 samples, principal-axes alignment,
// point-to-surface Hausdorff) on a 1000-vertex generated walk frame and CGAL's dino: extraction
// and one dissimilarity against a rigidly moved copy; and the dissimilarity of two different frames
// of a generated person (BM_MdsPairDissimilarity: the pairs the reproduction compares). Their before/after
// comparison (docs/ benchmarks.md section 12) builds this same file at the earlier commit and runs both
// binaries.

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <descry/io/read_mesh.hpp>
#include <descry/mds/canonical_form.hpp>
#include <descry/mds/hausdorff.hpp>
#include <descry/mds/mds_descriptor.hpp>
#include <descry/synth/body.hpp>
#include <descry/synth/sequence.hpp>
#include <map>
#include <memory>
#include <random>

#include "support/meshes.hpp"

using namespace descry;

namespace {

// 0..4: icospheres 642, 2562, 10242, 40962, 163842 vertices; 10: armadillo (26K vertices).
const EigenMesh& mesh(int id) {
  static std::map<int, std::unique_ptr<EigenMesh>> cache;
  auto& m = cache[id];
  if (!m)
    m = std::make_unique<EigenMesh>(id < 10 ? test::icosphere(id + 3)
                                            : read_mesh(test::cgal_mesh("meshes/armadillo.off")));
  return *m;
}

void run_form(benchmark::State& state, MdsMethod method, GeodesicMethod backend) {
  const EigenMesh& m = mesh(static_cast<int>(state.range(0)));
  CanonicalFormOptions o;
  o.method = method;
  o.backend = backend;
  o.landmarks = 150;
  o.threads = 2;
  double stress = 0;
  for (auto _ : state) {
    const CanonicalForm cf = canonical_form(m, o);
    stress = cf.mds.stress;
    benchmark::DoNotOptimize(cf.points.data());
  }
  state.SetComplexityN(m.V.rows());
  state.counters["V"] = static_cast<double>(m.V.rows());
  state.counters["stress"] = stress;
}
void BM_FullMds(benchmark::State& s) { run_form(s, MdsMethod::full, GeodesicMethod::fmm); }
void BM_LandmarkMds(benchmark::State& s) { run_form(s, MdsMethod::landmark, GeodesicMethod::fmm); }
void BM_LandmarkMdsDijkstra(benchmark::State& s) {
  run_form(s, MdsMethod::landmark, GeodesicMethod::dijkstra);
}

PointMatrix cloud(Index n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  PointMatrix P(n, 3);
  for (Index i = 0; i < n; ++i) P.row(i) << N(rng), 0.6 * N(rng), 0.3 * N(rng);
  return P;
}

void BM_Hausdorff(benchmark::State& state) {
  const auto n = static_cast<Index>(state.range(0));
  const PointMatrix X = cloud(n, 1), Y = cloud(n, 2);
  for (auto _ : state) benchmark::DoNotOptimize(hausdorff_distance(X, Y));
  state.SetComplexityN(n);
}

void BM_HausdorffBruteForce(benchmark::State& state) {
  const auto n = static_cast<Index>(state.range(0));
  const PointMatrix X = cloud(n, 1), Y = cloud(n, 2);
  for (auto _ : state) {
    double h = 0;
    for (int dir = 0; dir < 2; ++dir) {
      const PointMatrix& A = dir ? Y : X;
      const PointMatrix& B = dir ? X : Y;
      for (Index i = 0; i < n; ++i)
        h = std::max(h, (B.rowwise() - A.row(i)).rowwise().squaredNorm().minCoeff());
    }
    benchmark::DoNotOptimize(h);
  }
  state.SetComplexityN(n);
}

void BM_Chamfer(benchmark::State& state) {
  const auto n = static_cast<Index>(state.range(0));
  const PointMatrix X = cloud(n, 1), Y = cloud(n, 2);
  for (auto _ : state) benchmark::DoNotOptimize(chamfer_distance(X, Y));
  state.SetComplexityN(n);
}

// 0: person 0 walking, 1000 vertices; 1: CGAL's dino (3916 vertices).
const EigenMesh& frame(int id) {
  static const EigenMesh walk =
      synth::make_sequence(synth::make_person_model(synth::person(0), {.vertices = 1000}), "walk",
                           {.frames = 1})
          .frames[0];
  static const EigenMesh dino = read_mesh(test::cgal_mesh("meshes/dino.off"));
  return id == 0 ? walk : dino;
}
MdsDescriptor reproduction_mds() {
  MdsDescriptorOptions o;
  o.form.method = MdsMethod::landmark;
  o.form.landmarks = 100;
  o.form.keep_points = 300;
  o.form.threads = 1;
  return MdsDescriptor(o);
}
void BM_MdsFrameExtract(benchmark::State& state) {
  const EigenMesh& m = frame(static_cast<int>(state.range(0)));
  const MdsDescriptor d = reproduction_mds();
  for (auto _ : state) benchmark::DoNotOptimize(d.extract(m).vertices().data());
  state.counters["V"] = static_cast<double>(m.V.rows());
}
void BM_MdsFrameDissimilarity(benchmark::State& state) {
  const EigenMesh& m = frame(static_cast<int>(state.range(0)));
  const MdsDescriptor d = reproduction_mds();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  EigenMesh moved = m;
  for (Eigen::Index v = 0; v < m.V.rows(); ++v)
    moved.V.row(v) = (R * m.V.row(v).transpose() + Vector3(0.37, -1.21, 2.53)).transpose();
  const auto a = d.extract(m), b = d.extract(moved);
  double x = 0;
  for (auto _ : state) benchmark::DoNotOptimize(x = d.dissimilarity(a, b));
  state.counters["distance"] = x;
}

// Two different frames, as the reproduction compares them (1000 vertices, person 0): 0, walk
// frames 0 and 12 of 25 (within a sequence); 1, walk frame 0 and run frame 5 (across motions).
void BM_MdsPairDissimilarity(benchmark::State& state) {
  const auto model = synth::make_person_model(synth::person(0), {.vertices = 1000});
  const auto walk = synth::make_sequence(model, "walk", {.frames = 25});
  const EigenMesh other =
      state.range(0) == 0 ? walk.frames[12] : synth::make_sequence(model, "run", {.frames = 25}).frames[5];
  const MdsDescriptor d = reproduction_mds();
  const auto a = d.extract(walk.frames[0]), b = d.extract(other);
  double x = 0;
  for (auto _ : state) benchmark::DoNotOptimize(x = d.dissimilarity(a, b));
  state.counters["distance"] = x;
}

}  // namespace

BENCHMARK(BM_MdsPairDissimilarity)->ArgName("pair")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MdsFrameExtract)->ArgName("mesh")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MdsFrameDissimilarity)->ArgName("mesh")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_FullMds)
    ->ArgName("mesh")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Complexity(benchmark::oNSquared);
BENCHMARK(BM_LandmarkMds)
    ->ArgName("mesh")
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Complexity(benchmark::oNLogN);
BENCHMARK(BM_LandmarkMds)
    ->ArgName("mesh")
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_LandmarkMdsDijkstra)
    ->ArgName("mesh")
    ->Arg(3)
    ->Arg(4)
    ->Arg(10)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK(BM_Hausdorff)
    ->RangeMultiplier(4)
    ->Range(1 << 10, 1 << 18)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNLogN);
BENCHMARK(BM_HausdorffBruteForce)
    ->RangeMultiplier(4)
    ->Range(1 << 10, 1 << 14)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNSquared);
BENCHMARK(BM_Chamfer)
    ->RangeMultiplier(4)
    ->Range(1 << 10, 1 << 18)
    ->Unit(benchmark::kMillisecond)
    ->Complexity(benchmark::oNLogN);

BENCHMARK_MAIN();
