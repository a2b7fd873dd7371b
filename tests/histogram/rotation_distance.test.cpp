// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include <descry/histogram/rotation_distance.hpp>

#include "histogram/support.hpp"

using namespace descry;

namespace {

std::vector<double> random_hist(std::size_t n, std::mt19937& rng, double sparsity = 0.5) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> h(n);
  double s = 0;
  for (auto& x : h) s += (x = U(rng) < sparsity ? 0.0 : U(rng));
  for (auto& x : h) x /= s;
  return h;
}

std::vector<double> rebin(const std::vector<double>& fine, std::array<Index, 3> c, Index sub) {
  std::vector<double> out(static_cast<std::size_t>(c[0]) * c[1] * c[2], 0.0);
  for (Index cell = 0; cell < c[0] * c[1]; ++cell)
    for (Index l = 0; l < c[2]; ++l)
      for (Index t = 0; t < sub; ++t) out[cell * c[2] + l] += fine[(cell * c[2] + l) * sub + t];
  return out;
}

template <class D>
void check_fast_equals_naive(std::array<Index, 3> counts, Index sub, std::mt19937& rng, const D& d) {
  const std::size_t nf = static_cast<std::size_t>(counts[0]) * counts[1] * counts[2] * sub;
  const auto fp = random_hist(nf, rng), fq = random_hist(nf, rng);
  const auto cp = rebin(fp, counts, sub), cq = rebin(fq, counts, sub);
  const auto tp = make_rotation_table(cp, fp, counts, sub), tq = make_rotation_table(cq, fq, counts, sub);
  const auto fast = rotation_distance(tp, tq, d);
  const auto naive = rotation_distance_naive(cp, fp, fq, counts, sub, d);
  CHECK(fast.distance == naive.distance);  // bit for bit
  CHECK(fast.shift == naive.shift);
  CHECK(fast.evaluated <= counts[2] * sub);
  CHECK(rotation_lower_bound(tp, tq, d) <= fast.distance * (1 + 1e-12) + 1e-15);
  // Against itself: 0 at shift 0.
  const auto self = rotation_distance(tq, tq, d);
  CHECK(self.shift == 0);
  CHECK(self.distance == doctest::Approx(0.0).epsilon(1e-12));
}

}  // namespace

TEST_SUITE("histogram") {
  TEST_CASE("fast and naive rotation searches agree exactly on random histograms") {
    std::mt19937 rng(42);
    for (int trial = 0; trial < 3; ++trial) {
      check_fast_equals_naive({5, 10, 20}, 18, rng, L1Distance{});
      check_fast_equals_naive({3, 4, 6}, 5, rng, L1Distance{});
      check_fast_equals_naive({3, 4, 6}, 5, rng, L2Distance{});
      check_fast_equals_naive({3, 4, 6}, 5, rng, ChiSquareDistance{});
      check_fast_equals_naive({3, 4, 6}, 5, rng, IntersectionDistance{});
      check_fast_equals_naive({2, 1, 7}, 1, rng, L1Distance{});
      check_fast_equals_naive({4, 1, 1}, 1, rng, L2Distance{});
    }
    check_fast_equals_naive({5, 10, 20}, 18, rng, ChiSquareDistance{});
  }

  TEST_CASE("ties are broken to the smallest shift, like the naive search") {
    // Uniform azimuth: every rotation gives the same sum.
    const std::array<Index, 3> c{2, 2, 4};
    std::vector<double> f(2 * 2 * 4 * 3, 1.0 / 48), g(f);
    g[0] += 0.01;
    g[5] -= 0.01;
    const auto cf = rebin(f, c, 3), cg = rebin(g, c, 3);
    const auto fast = rotation_distance(make_rotation_table(cf, f, c, 3), make_rotation_table(cg, g, c, 3));
    const auto naive = rotation_distance_naive(cf, f, g, c, 3);
    CHECK(fast.shift == naive.shift);
    CHECK(fast.distance == naive.distance);
  }

  TEST_CASE("a known shift is recovered") {
    std::mt19937 rng(3);
    const std::array<Index, 3> c{5, 10, 20};
    const auto q = random_hist(5 * 10 * 360, rng);
    for (Index n : {0, 1, 17, 18, 100, 359}) {
      std::vector<double> p(q.size());
      for (Index cell = 0; cell < 50; ++cell)
        for (Index f = 0; f < 360; ++f) p[cell * 360 + (f + n) % 360] = q[cell * 360 + f];
      const auto cp = rebin(p, c, 18), cq = rebin(q, c, 18);
      const auto m = rotation_distance(make_rotation_table(cp, p, c, 18), make_rotation_table(cq, q, c, 18));
      CHECK(m.shift == n);
      CHECK(m.angle_deg == doctest::Approx(n));
      CHECK(m.distance < 1e-15);
    }
  }

  TEST_CASE("meshes rotated about the vertical axis match at the right angle") {
    ShapeHistogramOptions o;
    o.grid.placement = GridPlacement::fixed_cell;  // the same cell size whatever the rotation
    o.grid.cell_size = 0.01;
    const auto m = test::figure();
    const auto q = shape_histogram(m, SphericalBinning{}, o);
    const auto tq = make_rotation_table(q);
    double worst = 0;
    for (double deg : {90.0, 33.0, 145.5, 260.0, 318.0}) {
      const auto p = shape_histogram(test::rotated(m, test::rot_z(deg)), SphericalBinning{}, o);
      const auto match = rotation_distance(make_rotation_table(p), tq);
      double err = std::abs(match.angle_deg - deg);
      err = std::min(err, 360 - err);
      CHECK(err <= 1.0);
      worst = std::max(worst, match.distance);
      // The same pair through the naive search (two of the angles: it is slow under sanitizers).
      if (deg == 33.0 || deg == 260.0) {
        const auto naive = rotation_distance_naive(p, q);
        CHECK(naive.distance == match.distance);
        CHECK(naive.shift == match.shift);
      }
      // Unrotated comparison is far worse.
      CHECK(histogram_distance(p.coarse, q.coarse) > 2 * match.distance);
    }
    CHECK(worst < 0.1);
    // A quarter turn maps the grid onto itself: a near-exact match.
    const auto p90 = shape_histogram(test::rotated(m, test::rot_z(90)), SphericalBinning{}, o);
    CHECK(rotation_distance(make_rotation_table(p90), tq).distance < 0.01);
    // Tipped over (about a horizontal axis): not matched by any vertical rotation.
    const Eigen::Matrix3d tip = Eigen::AngleAxisd(std::numbers::pi / 2, Vector3::UnitX()).toRotationMatrix();
    const auto lying = shape_histogram(test::rotated(m, tip), SphericalBinning{}, o);
    const auto t = rotation_distance(make_rotation_table(lying), tq);
    CHECK(t.distance > 0.5);
    CHECK(t.distance > 5 * worst);
    CHECK(rotation_lower_bound(make_rotation_table(lying), tq) <= t.distance);
  }

  TEST_CASE("histogram distances") {
    const std::vector<double> a{0.5, 0.25, 0.25, 0.0}, b{0.25, 0.25, 0.0, 0.5};
    CHECK(histogram_distance(a, b) == doctest::Approx(1.0));
    CHECK(histogram_distance(a, b, L2Distance{}) == doctest::Approx(std::sqrt(0.0625 + 0.0625 + 0.25)));
    CHECK(histogram_distance(a, b, ChiSquareDistance{}) ==
          doctest::Approx(0.5 * (0.0625 / 0.75 + 0.0625 / 0.25 + 0.25 / 0.5)));
    CHECK(histogram_distance(a, b, IntersectionDistance{}) == doctest::Approx(1.0 - (0.25 + 0.25)));
    const std::vector<double> half{0.25, 0.25, 0.0, 0.0};  // mass 1/2 (the rest overflowed)
    CHECK(histogram_distance(half, half, IntersectionDistance{}) == 0.0);
    CHECK(histogram_distance(a, a, ChiSquareDistance{}) == 0.0);
    CHECK_THROWS_AS(histogram_distance(a, std::vector<double>{1.0}), InvalidArgument);
    CHECK(parse_histogram_metric("chi2") == HistogramMetric::chi2);
    CHECK_THROWS_AS(parse_histogram_metric("emd"), InvalidArgument);
    CHECK(visit_metric(HistogramMetric::l2, [&](auto d) { return histogram_distance(a, b, d); }) ==
          doctest::Approx(histogram_distance(a, b, L2Distance{})));
    // A user's own policy works with the generic machinery (no lower bound: no pruning).
    struct Linf {
      static constexpr std::string_view name() { return "sq"; }
      double term(double x, double y) const { return (x - y) * (x - y) * (x - y) * (x - y); }
      double finish(double s, double, double) const { return s; }
    };
    static_assert(HistogramDistance<Linf> && !MergeBoundedDistance<Linf>);
    std::mt19937 rng(5);
    check_fast_equals_naive({2, 3, 4}, 3, rng, L1Distance{});
    const std::array<Index, 3> c{2, 3, 4};
    const auto f = random_hist(72, rng), g = random_hist(72, rng);
    const auto cf = rebin(f, c, 3), cg = rebin(g, c, 3);
    const auto fast = rotation_distance(make_rotation_table(cf, f, c, 3), make_rotation_table(cg, g, c, 3), Linf{});
    const auto naive = rotation_distance_naive(cf, f, g, c, 3, Linf{});
    CHECK(fast.distance == naive.distance);
    CHECK(fast.shift == naive.shift);
  }

  TEST_CASE("mismatched layouts are rejected") {
    std::mt19937 rng(1);
    const auto f = random_hist(24, rng);
    const auto c = rebin(f, {2, 3, 4}, 1);
    const auto t1 = make_rotation_table(c, f, {2, 3, 4}, 1);
    const auto t2 = make_rotation_table(c, f, {2, 4, 3}, 1);
    CHECK_THROWS_AS(rotation_distance(t1, t2), InvalidArgument);
    CHECK_THROWS_AS(rotation_lower_bound(t1, t2), InvalidArgument);
    CHECK_THROWS_AS(make_rotation_table(c, f, {2, 3, 5}, 1), InvalidArgument);
    CHECK_THROWS_AS(rotation_distance_naive(c, f, f, {2, 3, 4}, 2), InvalidArgument);
  }
}
