// SPDX-License-Identifier: MPL-2.0
// Shape histogram (SHvr) benchmarks: voxelisation and descriptor time against N_g and mesh size,
// the naive per-voxel point-in-mesh baseline in the same run, and rotation-distance throughput
// (naive re-binning vs the fast exact search).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <descry/histogram/rotation_distance.hpp>
#include <descry/histogram/shape_histogram_descriptor.hpp>
#include <descry/synth/sequence.hpp>
#include <descry/voxel/voxelize.hpp>
#include <random>
#include <vector>

#include "histogram/support.hpp"
#include "support/meshes.hpp"

using namespace descry;

namespace {

// The fast search as it was before the compact-cell estimate (commit dc968ed), kept here so that
// before/after are measured in the same binary.
namespace legacy {
using descry::infinity;
template <HistogramDistance D = L1Distance>
RotationMatch rotation_distance_before(const RotationTable& p, const RotationTable& q, const D& d = {}) {
  descry::detail::check_compatible(p, q, "rotation_distance");
  const Index C = p.cells, N = p.coarse_phi, S = p.sub, F = N * S;
  std::vector<double> rs(static_cast<std::size_t>(N));
  std::vector<double> lb;
  Index first = 0;
  if constexpr (MergeBoundedDistance<D>) {
    lb.resize(static_cast<std::size_t>(F));
    const double factor = d.merge_factor(C);
    double best = infinity;
    for (Index s = 0; s < S; ++s) {
      const double* om = q.cache.offset_marginal.data() + static_cast<std::size_t>(s) * N;
      for (Index a = 0; a < N; ++a) {
        // Row phi of p meets row (phi - a) mod N of O_s.
        const double v = factor * descry::detail::term_sum(p.cache.coarse_marginal.data() + a, om, N, d);
        const Index n = S * a + s;
        lb[n] = v;
        if (v < best || (v == best && n < first)) {
          best = v;
          first = n;
        }
      }
    }
  }
  double best_sum = infinity;
  Index best_n = -1, evaluated = 0;
  auto evaluate = [&](Index n) {
    const Index s = n % S, a = n / S;
    const double bound = best_sum * (1.0 + 1e-12);
    double partial = 0.0;
    const double* o = q.cache.offsets.data() + static_cast<std::size_t>(s) * N * C;
    for (Index ph = 0; ph < N; ++ph) {
      const Index row = ph + a < N ? ph + a : ph + a - N;
      const double v = descry::detail::term_sum(p.cache.coarse_t.data() + static_cast<std::size_t>(row) * C,
                                                o + static_cast<std::size_t>(ph) * C, C, d);
      rs[row] = v;
      partial += v;
      if (partial > bound) return;
    }
    ++evaluated;
    double total = 0.0;
    for (Index ph = 0; ph < N; ++ph) total += rs[ph];
    if (total < best_sum || (total == best_sum && n < best_n)) {
      best_sum = total;
      best_n = n;
    }
  };
  evaluate(first);
  for (Index n = 0; n < F; ++n) {
    if (n == first) continue;
    if constexpr (MergeBoundedDistance<D>) {
      const double limit = best_sum * (1.0 + 1e-9) + 1e-12;
      if (lb[n] > limit) continue;
      if (C > p.cache.n1 && descry::detail::m0_bound_exceeds(p, q, n, limit, d)) continue;
    }
    evaluate(n);
  }
  RotationMatch m;
  m.distance = d.finish(best_sum, p.mass, q.mass);
  m.shift = best_n;
  m.angle_deg = 360.0 * double(best_n) / double(F);
  m.evaluated = evaluated;
  return m;
}

}  // namespace legacy

/// Selects the search under test: After = the library's rotation_distance, Before = legacy.
enum Variant { After, Before };
template <Variant V, class D>
RotationMatch search(const RotationTable& p, const RotationTable& q, const D& d) {
  if constexpr (V == After)
    return rotation_distance(p, q, d);
  else
    return legacy::rotation_distance_before(p, q, d);
}

// ~104K vertices, ~208K faces, closed (genus 1): the paper's "N = 100K" mesh size.
const EigenMesh& big_mesh() {
  static const EigenMesh m = test::torus(456, 228, 1.0, 0.45);
  return m;
}

// The naive baseline: every voxel centre is an independent point-in-mesh query, by ray parity
// (a vertical ray upwards) with the triangles binned in a uniform 2D grid over their xy bounds.
class NaivePointInMesh {
 public:
  explicit NaivePointInMesh(const EigenMesh& m, int cells = 256) : m_(m), n_(cells) {
    lo_ = m.V.colwise().minCoeff().transpose();
    hi_ = m.V.colwise().maxCoeff().transpose();
    sx_ = n_ / (hi_.x() - lo_.x());
    sy_ = n_ / (hi_.y() - lo_.y());
    std::vector<int> count(static_cast<std::size_t>(n_) * n_ + 1, 0);
    auto range = [&](Index f, int& i0, int& i1, int& j0, int& j1) {
      double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
      for (int c = 0; c < 3; ++c) {
        const auto p = m.V.row(m.F(f, c));
        x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, p.y()),
        y1 = std::max(y1, p.y());
      }
      i0 = cell(x0 - lo_.x(), sx_), i1 = cell(x1 - lo_.x(), sx_), j0 = cell(y0 - lo_.y(), sy_),
      j1 = cell(y1 - lo_.y(), sy_);
    };
    for (Index f = 0; f < num_faces(m); ++f) {
      int i0, i1, j0, j1;
      range(f, i0, i1, j0, j1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) ++count[j * n_ + i + 1];
    }
    for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
    offset_ = count;
    faces_.resize(static_cast<std::size_t>(count.back()));
    for (Index f = 0; f < num_faces(m); ++f) {
      int i0, i1, j0, j1;
      range(f, i0, i1, j0, j1);
      for (int j = j0; j <= j1; ++j)
        for (int i = i0; i <= i1; ++i) faces_[count[j * n_ + i]++] = f;
    }
  }
  bool inside(const Vector3& p) const {
    if (p.x() < lo_.x() || p.x() > hi_.x() || p.y() < lo_.y() || p.y() > hi_.y()) return false;
    const int c = cell(p.y() - lo_.y(), sy_) * n_ + cell(p.x() - lo_.x(), sx_);
    int crossings = 0;
    for (int t = offset_[c]; t < offset_[c + 1]; ++t) {
      const Index f = faces_[t];
      const Vector3 a = m_.V.row(m_.F(f, 0)), b = m_.V.row(m_.F(f, 1)), d = m_.V.row(m_.F(f, 2));
      const double e0 = (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
      const double e1 = (d.x() - b.x()) * (p.y() - b.y()) - (d.y() - b.y()) * (p.x() - b.x());
      const double e2 = (a.x() - d.x()) * (p.y() - d.y()) - (a.y() - d.y()) * (p.x() - d.x());
      if (!((e0 >= 0 && e1 >= 0 && e2 >= 0) || (e0 <= 0 && e1 <= 0 && e2 <= 0))) continue;
      const double s = e0 + e1 + e2;
      if (s == 0) continue;
      const double z = (e1 * a.z() + e2 * b.z() + e0 * d.z()) / s;
      crossings += z > p.z();
    }
    return crossings % 2 == 1;
  }

 private:
  int cell(double d, double s) const { return std::clamp(static_cast<int>(d * s), 0, n_ - 1); }
  const EigenMesh& m_;
  int n_;
  Vector3 lo_, hi_;
  double sx_, sy_;
  std::vector<int> offset_;
  std::vector<Index> faces_;
};

void BM_Voxelize_Grid(benchmark::State& st) {
  const auto& m = big_mesh();
  VoxelGridOptions o;
  o.resolution = static_cast<Index>(st.range(0));
  const VoxelGrid g = make_voxel_grid(m, o);
  std::int64_t occ = 0;
  for (auto _ : st) {
    const auto v = voxelize(m, g);
    occ = v.occupied;
    benchmark::DoNotOptimize(v.spans.data());
  }
  st.counters["occupied"] = double(occ);
  st.counters["faces"] = double(num_faces(m));
  st.SetComplexityN(st.range(0));
}
BENCHMARK(BM_Voxelize_Grid)
    ->Arg(32)
    ->Arg(64)
    ->Arg(128)
    ->Arg(200)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Complexity();

// Naive: N_g^3 independent point-in-mesh queries (plus building the triangle grid, as a query
// structure must be built per mesh; its share is reported separately below).
void BM_Voxelize_NaivePerVoxel(benchmark::State& st) {
  const auto& m = big_mesh();
  VoxelGridOptions o;
  o.resolution = static_cast<Index>(st.range(0));
  const VoxelGrid g = make_voxel_grid(m, o);
  std::int64_t occ = 0;
  for (auto _ : st) {
    const NaivePointInMesh q(m);
    occ = 0;
    for (Index k = 0; k < g.dims[2]; ++k)
      for (Index j = 0; j < g.dims[1]; ++j)
        for (Index i = 0; i < g.dims[0]; ++i) occ += q.inside(g.centre(i, j, k));
    benchmark::DoNotOptimize(occ);
  }
  st.counters["occupied"] = double(occ);
}
BENCHMARK(BM_Voxelize_NaivePerVoxel)->Arg(200)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_NaiveBuildOnly(benchmark::State& st) {
  for (auto _ : st) {
    const NaivePointInMesh q(big_mesh());
    benchmark::DoNotOptimize(&q);
  }
}
BENCHMARK(BM_NaiveBuildOnly)->Unit(benchmark::kMillisecond);

// The whole descriptor (voxels, SH, SH*, rotation table) against N_g at 208K faces.
void BM_Descriptor_Grid(benchmark::State& st) {
  ShapeHistogramDescriptorOptions o;
  o.r_max = 1.5;
  o.histogram.grid.resolution = static_cast<Index>(st.range(0));
  const ShapeHistogramDescriptor d(o);
  for (auto _ : st) benchmark::DoNotOptimize(d.extract(big_mesh()).occupied);
  st.SetComplexityN(st.range(0));
}
BENCHMARK(BM_Descriptor_Grid)
    ->Arg(32)
    ->Arg(64)
    ->Arg(128)
    ->Arg(200)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->Complexity();

// Histogram binning alone (spans -> SH*, the column path) at N_g = 200.
void BM_HistogramFromSpans(benchmark::State& st) {
  const auto& m = big_mesh();
  VoxelGridOptions o;
  o.resolution = 200;
  const auto v = voxelize(m, make_voxel_grid(m, o));
  for (auto _ : st) benchmark::DoNotOptimize(shape_histogram(v, SphericalBinning{}).occupied);
  st.counters["spans"] = double(v.spans.size());
  st.counters["occupied"] = double(v.occupied);
}
BENCHMARK(BM_HistogramFromSpans)->Unit(benchmark::kMillisecond);

// Descriptor against mesh size at N_g = 200 (icospheres of 1.3K .. 328K faces).
void BM_Descriptor_MeshSize(benchmark::State& st) {
  const EigenMesh m = test::icosphere(static_cast<int>(st.range(0)), 0.8);
  ShapeHistogramDescriptorOptions o;
  o.histogram.grid.resolution = 200;
  const ShapeHistogramDescriptor d(o);
  for (auto _ : st) benchmark::DoNotOptimize(d.extract(m).occupied);
  st.counters["faces"] = double(num_faces(m));
  st.SetComplexityN(num_faces(m));
}
BENCHMARK(BM_Descriptor_MeshSize)->DenseRange(3, 7)->Unit(benchmark::kMillisecond)->Complexity();

// Rotation distances over a small database: the figure in 8 poses (rotations, a tipped one,
// stretched and shrunk variants), N_g = 100, 5 x 10 x 20 bins, 1 degree.
const std::vector<ShapeHistogramValue>& database() {
  static const std::vector<ShapeHistogramValue> db = [] {
    ShapeHistogramDescriptorOptions o;
    o.histogram.grid.placement = GridPlacement::fixed_cell;
    o.histogram.grid.cell_size = 0.02;
    const ShapeHistogramDescriptor d(o);
    std::vector<ShapeHistogramValue> out;
    const EigenMesh f = test::figure();
    for (double deg : {0.0, 25.0, 90.0, 161.0, 240.0, 300.0})
      out.push_back(d.extract(test::rotated(f, test::rot_z(deg))));
    EigenMesh tall = f;
    tall.V.col(2) *= 1.15;
    out.push_back(d.extract(tall));
    EigenMesh wide = f;
    wide.V.col(0) *= 1.3;
    out.push_back(d.extract(test::rotated(wide, test::rot_z(70))));
    const Eigen::Matrix3d tip = Eigen::AngleAxisd(1.2, Vector3::UnitX()).toRotationMatrix();
    out.push_back(d.extract(test::translated(test::rotated(f, tip), {0, 0, 1})));
    out.push_back(d.extract(test::translated(test::icosphere(3, 0.5), {0, 0, 1})));
    return out;
  }();
  return db;
}

template <Variant V>
void BM_RotationDistance_Fast(benchmark::State& st) {
  const auto& db = database();
  std::size_t i = 0, j = 1;
  std::int64_t evaluated = 0, pairs = 0;
  for (auto _ : st) {
    const auto m = search<V>(db[i].table, db[j].table, L1Distance{});
    benchmark::DoNotOptimize(m.distance);
    evaluated += m.evaluated;
    ++pairs;
    if (++j == db.size()) j = 0;
    if (j == i) {
      i = (i + 1) % db.size();
      j = (i + 1) % db.size();
    }
  }
  st.counters["pairs/s"] = benchmark::Counter(double(pairs), benchmark::Counter::kIsRate);
  st.counters["rotations_summed/pair"] = double(evaluated) / double(std::max<std::int64_t>(1, pairs));
}
BENCHMARK_TEMPLATE(BM_RotationDistance_Fast, After);
BENCHMARK_TEMPLATE(BM_RotationDistance_Fast, Before);

// Pairs of similar shapes only (the figure under rotations and mild stretches: indices 0..7), the
// k-NN / transition-search regime, and pairs of dissimilar shapes only (figure vs tipped / ball).
template <Variant V>
void BM_RotationDistance_FastSimilar(benchmark::State& st) {
  const auto& db = database();
  std::size_t i = 0, j = 1;
  std::int64_t pairs = 0, evaluated = 0;
  for (auto _ : st) {
    const auto m = search<V>(db[i].table, db[j].table, L1Distance{});
    benchmark::DoNotOptimize(m.distance);
    evaluated += m.evaluated;
    ++pairs;
    j = (j + 1) % 8;
    if (j == i) j = (j + 1) % 8;
    if (pairs % 7 == 0) i = (i + 1) % 8;
  }
  st.counters["pairs/s"] = benchmark::Counter(double(pairs), benchmark::Counter::kIsRate);
  st.counters["rotations_summed/pair"] = double(evaluated) / double(std::max<std::int64_t>(1, pairs));
}
BENCHMARK_TEMPLATE(BM_RotationDistance_FastSimilar, After);
BENCHMARK_TEMPLATE(BM_RotationDistance_FastSimilar, Before);

template <Variant V>
void BM_RotationDistance_FastDissimilar(benchmark::State& st) {
  const auto& db = database();
  std::size_t i = 0;
  std::int64_t pairs = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(search<V>(db[i % 8].table, db[8 + (i / 8) % 2].table, L1Distance{}).distance);
    ++pairs;
    ++i;
  }
  st.counters["pairs/s"] = benchmark::Counter(double(pairs), benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(BM_RotationDistance_FastDissimilar, After);
BENCHMARK_TEMPLATE(BM_RotationDistance_FastDissimilar, Before);

// The same pairs the other way round (tipped figure / ball as p): a p nearly uniform in azimuth
// against a q that is not is the case q's byte windows cannot separate; the search takes the
// windows from p's side for it (q's 15-bit words re-quantised per pair; the 15-bit stage before).
template <Variant V>
void BM_RotationDistance_FastDissimilarReversed(benchmark::State& st) {
  const auto& db = database();
  std::size_t i = 0;
  std::int64_t pairs = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(search<V>(db[8 + (i / 8) % 2].table, db[i % 8].table, L1Distance{}).distance);
    ++pairs;
    ++i;
  }
  st.counters["pairs/s"] = benchmark::Counter(double(pairs), benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(BM_RotationDistance_FastDissimilarReversed, After);
BENCHMARK_TEMPLATE(BM_RotationDistance_FastDissimilarReversed, Before);

void BM_RotationDistance_NaiveSimilar(benchmark::State& st) {
  const auto& db = database();
  std::size_t i = 0;
  std::int64_t pairs = 0;
  for (auto _ : st) {
    const auto& p = db[i % 8];
    const auto& q = db[(i + 1) % 8];
    benchmark::DoNotOptimize(
        rotation_distance_naive(p.coarse, p.fine, q.fine, p.counts, p.fine_per_coarse, L1Distance{})
            .distance);
    ++pairs;
    ++i;
  }
  st.counters["pairs/s"] = benchmark::Counter(double(pairs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RotationDistance_NaiveSimilar)->Unit(benchmark::kMillisecond);

template <Variant V>
void BM_RotationDistance_FastNoPruning(benchmark::State& st) {
  // The same search with a user-style policy lacking merge_factor: no lower bound, early exit only.
  struct L1NoBound {
    static constexpr std::string_view name() { return "l1"; }
    double term(double a, double b) const { return std::abs(a - b); }
    double finish(double s, double, double) const { return s; }
  };
  const auto& db = database();
  std::size_t i = 0, j = 1;
  std::int64_t pairs = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(search<V>(db[i].table, db[j].table, L1NoBound{}).distance);
    ++pairs;
    j = (j + 1) % db.size();
    if (j == i) j = (j + 1) % db.size();
    if (pairs % 9 == 0) i = (i + 1) % db.size();
  }
  st.counters["pairs/s"] = benchmark::Counter(double(pairs), benchmark::Counter::kIsRate);
}
BENCHMARK_TEMPLATE(BM_RotationDistance_FastNoPruning, After);
BENCHMARK_TEMPLATE(BM_RotationDistance_FastNoPruning, Before);

void BM_RotationDistance_Naive(benchmark::State& st) {
  const auto& db = database();
  std::size_t i = 0, j = 1;
  std::int64_t pairs = 0;
  for (auto _ : st) {
    const auto& p = db[i];
    const auto& q = db[j];
    benchmark::DoNotOptimize(
        rotation_distance_naive(p.coarse, p.fine, q.fine, p.counts, p.fine_per_coarse, L1Distance{})
            .distance);
    ++pairs;
    j = (j + 1) % db.size();
    if (j == i) j = (j + 1) % db.size();
    if (pairs % 9 == 0) i = (i + 1) % db.size();
  }
  st.counters["pairs/s"] = benchmark::Counter(double(pairs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RotationDistance_Naive)->Unit(benchmark::kMillisecond);

// Real use: all pairs (i < j) of a synthetic 3D video, a person walking and turning left
// (50 frames at 25 fps, 1K-vertex meshes, N_g = 100 over each frame's bounding cube, 5 x 10 x 20
// bins, 1 degree), as a transition or k-NN search over a sequence compares them.
const std::vector<ShapeHistogramValue>& walk_sequence() {
  static const std::vector<ShapeHistogramValue> db = [] {
    synth::PersonModelOptions mo;
    mo.vertices = 1000;
    const auto model = synth::make_person_model(synth::person(0), mo);
    synth::SequenceOptions so;
    so.frames = 50;
    const auto seq = synth::make_sequence(model, "walk-turn-left", so);
    ShapeHistogramDescriptorOptions o;
    o.histogram.grid.resolution = 100;
    const ShapeHistogramDescriptor d(o);
    std::vector<ShapeHistogramValue> out;
    for (const auto& f : seq.frames) out.push_back(d.extract(f));
    return out;
  }();
  return db;
}

template <Variant V>
void BM_RotationDistance_WalkSequence(benchmark::State& st) {
  const auto& db = walk_sequence();
  std::size_t i = 0, j = 1;
  std::int64_t pairs = 0, evaluated = 0;
  for (auto _ : st) {
    const auto m = search<V>(db[i].table, db[j].table, L1Distance{});
    benchmark::DoNotOptimize(m.distance);
    evaluated += m.evaluated;
    ++pairs;
    if (++j == db.size()) {
      i = (i + 1) % (db.size() - 1);
      j = i + 1;
    }
  }
  st.counters["pairs/s"] = benchmark::Counter(double(pairs), benchmark::Counter::kIsRate);
  st.counters["rotations_summed/pair"] = double(evaluated) / double(std::max<std::int64_t>(1, pairs));
}
BENCHMARK_TEMPLATE(BM_RotationDistance_WalkSequence, After)->MinTime(1.0);
BENCHMARK_TEMPLATE(BM_RotationDistance_WalkSequence, Before)->MinTime(1.0);

void BM_RotationDistance_WalkSequenceNaive(benchmark::State& st) {
  const auto& db = walk_sequence();
  std::size_t i = 0;
  std::int64_t pairs = 0;
  for (auto _ : st) {
    // Pairs (i, i + 1 + 7 i mod 49): a spread over the lags.
    const auto& p = db[i % db.size()];
    const auto& q = db[(i + 1 + (7 * i) % (db.size() - 1)) % db.size()];
    benchmark::DoNotOptimize(
        rotation_distance_naive(p.coarse, p.fine, q.fine, p.counts, p.fine_per_coarse, L1Distance{})
            .distance);
    ++pairs;
    ++i;
  }
  st.counters["pairs/s"] = benchmark::Counter(double(pairs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RotationDistance_WalkSequenceNaive)->Unit(benchmark::kMillisecond)->Iterations(20);

void BM_LowerBound(benchmark::State& st) {
  const auto& db = database();
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(rotation_lower_bound(db[i].table, db[(i + 3) % db.size()].table));
    i = (i + 1) % db.size();
  }
  st.counters["pairs/s"] = benchmark::Counter(double(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_LowerBound);

}  // namespace

BENCHMARK_MAIN();
