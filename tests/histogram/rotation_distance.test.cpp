// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/histogram/rotation_distance.hpp>
#include <numbers>
#include <random>
#include <utility>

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

/// Fast (table) and naive searches on explicit fine histograms; both must agree bit for bit.
template <class D>
RotationMatch check_pair(const std::vector<double>& fp, const std::vector<double>& fq,
                         std::array<Index, 3> counts, Index sub, const D& d) {
  const auto cp = rebin(fp, counts, sub), cq = rebin(fq, counts, sub);
  const auto fast = rotation_distance(make_rotation_table(cp, fp, counts, sub),
                                      make_rotation_table(cq, fq, counts, sub), d);
  const auto naive = rotation_distance_naive(cp, fp, fq, counts, sub, d);
  CHECK(fast.distance == naive.distance);
  CHECK(fast.shift == naive.shift);
  return fast;
}

/// Zeroes whole cells (all azimuths) of a fine histogram: cell c is cleared when keep(c) is false.
template <class Keep>
std::vector<double> clear_cells(std::vector<double> f, Index cells, Index fine, Keep keep) {
  for (Index c = 0; c < cells; ++c)
    if (!keep(c))
      for (Index k = 0; k < fine; ++k) f[static_cast<std::size_t>(c) * fine + k] = 0.0;
  return f;
}

template <class D>
void check_all_regimes(const D& d, std::mt19937& rng) {
  const std::array<Index, 3> c{5, 10, 20};
  const Index S = 18, F = 360, C = 50;
  const std::size_t n = static_cast<std::size_t>(C) * F;
  // Cells empty on one side only, on the other only, on both (constant terms of the search).
  const auto p = clear_cells(random_hist(n, rng, 0.7), C, F, [](Index k) { return k % 3 != 0 && k < 40; });
  const auto q = clear_cells(random_hist(n, rng, 0.7), C, F, [](Index k) { return k % 4 != 1 && k < 45; });
  check_pair(p, q, c, S, d);
  check_pair(q, p, c, S, d);
  // q uniform in azimuth (a ball): O_s is the same for every s, every rotation sums the same
  // terms in another order: exact ties and 1-ulp near-ties, broken to the smallest shift.
  std::vector<double> u(n);
  for (Index k = 0; k < C; ++k)
    for (Index f = 0; f < F; ++f) u[static_cast<std::size_t>(k) * F + f] = k < 20 ? 1.0 / (20.0 * F) : 0.0;
  check_pair(p, u, c, S, d);
  check_pair(u, p, c, S, d);
  // A voxel-noisy ball: nearly uniform (flat distance over the shifts).
  auto v = u;
  std::uniform_real_distribution<double> jitter(0.97, 1.03);
  for (auto& x : v) x *= jitter(rng);
  check_pair(p, v, c, S, d);
  check_pair(v, p, c, S, d);
  // Half-turn symmetric q: D(n) = D(n + 180) in exact arithmetic (near-ties at two shifts).
  auto h = q;
  for (Index k = 0; k < C; ++k)
    for (Index f = F / 2; f < F; ++f)
      h[static_cast<std::size_t>(k) * F + f] = h[static_cast<std::size_t>(k) * F + f - F / 2];
  check_pair(p, h, c, S, d);
  // p a rotated copy of h, plus a little noise: the minimum is near-tied between two shifts.
  std::vector<double> r(n);
  for (Index k = 0; k < C; ++k)
    for (Index f = 0; f < F; ++f)
      r[static_cast<std::size_t>(k) * F + (f + 77) % F] = h[static_cast<std::size_t>(k) * F + f];
  for (std::size_t i = 0; i < n; i += 97) r[i] *= 1.001;
  const auto m = check_pair(r, h, c, S, d);
  CHECK((m.shift == 77 || m.shift == 77 + 180));
}

}  // namespace

TEST_SUITE("histogram") {
  TEST_CASE("fast and naive agree with one-sided empty cells, azimuth-uniform shapes and near-ties") {
    std::mt19937 rng(11);
    check_all_regimes(L1Distance{}, rng);
    check_all_regimes(IntersectionDistance{}, rng);
    check_all_regimes(L2Distance{}, rng);
    check_all_regimes(ChiSquareDistance{}, rng);
    // A policy without a merge bound (no marginal pruning: every shift is a candidate).
    struct L1Plain {
      static constexpr std::string_view name() { return "l1-plain"; }
      double term(double x, double y) const { return std::abs(x - y); }
      double finish(double s, double, double) const { return s; }
    };
    check_all_regimes(L1Plain{}, rng);
    // Huge masses: the float estimate is not used, the double one must still be exact.
    const std::array<Index, 3> c{3, 4, 6};
    auto a = random_hist(3 * 4 * 6 * 5, rng), b = random_hist(3 * 4 * 6 * 5, rng);
    for (auto& x : a) x *= 1e35;
    for (auto& x : b) x *= 1e35;
    check_pair(a, b, c, 5, L1Distance{});
    // Odd coarse counts (rows padded to whole vectors) and one fine bin per coarse bin.
    check_pair(random_hist(7 * 3 * 9 * 4, rng), random_hist(7 * 3 * 9 * 4, rng), {7, 3, 9}, 4, L1Distance{});
    check_pair(random_hist(2 * 5 * 13, rng), random_hist(2 * 5 * 13, rng), {2, 5, 13}, 1,
               IntersectionDistance{});
  }

  TEST_CASE("the 8-bit stage: saturated bytes, rounding half-points, other masses, ties within its error") {
    // The first estimate quantises both sides to bytes in q's windows (a power-of-two scale per
    // table, about 2^13 per unit of mass here); its interval must stay proven whatever the
    // values: bins far above the others (windows saturated on both sides), values on
    // half-points of the byte grid, other masses (other scales), and shifts whose distances
    // differ by far less than the byte error (~0.01). It runs when the distance varies with the
    // shift, as for real shapes: here each cell holds a bump in azimuth.
    std::mt19937 rng(7);
    const std::array<Index, 3> c{5, 10, 20};
    const Index S = 18, F = 360, C = 50;
    const std::size_t n = static_cast<std::size_t>(C) * F;
    auto bumps = [&] {
      std::uniform_real_distribution<double> U(0.0, 1.0);
      std::vector<double> h(n, 0.0);
      double total = 0;
      for (Index k = 0; k < C; ++k) {
        if (U(rng) < 0.4) continue;
        const double amp = U(rng), mu = 2 * std::numbers::pi * U(rng);
        for (Index f = 0; f < F; ++f)
          total += h[static_cast<std::size_t>(k) * F + f] =
              amp * std::exp(4.0 * std::cos(2 * std::numbers::pi * f / F - mu));
      }
      for (auto& x : h) x /= total;
      return h;
    };
    auto rotate = [&](const std::vector<double>& h, Index by) {
      std::vector<double> r(n);
      for (Index k = 0; k < C; ++k)
        for (Index f = 0; f < F; ++f)
          r[static_cast<std::size_t>(k) * F + (f + by) % F] = h[static_cast<std::size_t>(k) * F + f];
      return r;
    };
    const auto p = bumps(), q = bumps();
    check_pair(p, q, c, S, L1Distance{});
    check_pair(q, p, c, S, IntersectionDistance{});
    // q = p rotated by 41 fine bins with noise far below a byte step (2^-13 / 18 per fine bin):
    // the best shifts are closer than the stage's error, which must keep all of them.
    auto r = rotate(p, 41);
    std::uniform_real_distribution<double> tiny(-1e-7, 1e-7);
    for (auto& x : r) x = x > 0 ? std::max(0.0, x * (1.0 + 100 * tiny(rng))) : 0.0;
    const auto m = check_pair(p, r, c, S, L1Distance{});
    CHECK(m.shift == F - 41);
    const auto m2 = check_pair(r, p, c, S, IntersectionDistance{});
    CHECK(m2.shift == 41);
    // Two shifts tied within 1e-9: p against a copy of itself with a second, equal copy added
    // at 180 degrees (each half the mass).
    auto two = p;
    const auto half = rotate(p, 180);
    for (std::size_t i = 0; i < n; ++i) two[i] = 0.5 * (two[i] + half[i]);
    check_pair(p, two, c, S, L1Distance{});
    check_pair(two, p, c, S, L1Distance{});
    // Saturated: a few fine bins hold a third of the mass (their coarse bins far above 255).
    auto sp = p;
    for (std::size_t i = 0; i < 6; ++i) sp[i * 3001 % n] += 0.06;
    for (auto& x : sp) x /= 1.36;
    check_pair(sp, rotate(q, 100), c, S, L1Distance{});
    check_pair(rotate(p, 7), sp, c, S, IntersectionDistance{});
    // Half-points: each coarse bin's mass moved into its first fine bin and rounded to an odd
    // multiple of 2^-(e+1), so that the coarse values (and O_0) lie on half-points of a byte
    // grid of scale 2^e (v * 2^e = k + 1/2, and the window bases are integers), where rounding
    // errs most (the scales chosen for these tables are near 2^13).
    for (int e : {13, 14}) {
      auto hp = p;
      for (std::size_t b = 0; b < n; b += S) {
        double v = 0;
        for (Index t = 0; t < S; ++t) v += std::exchange(hp[b + t], 0.0);
        if (v > 0) hp[b] = std::ldexp(2.0 * std::floor(std::ldexp(v, e)) + 1.0, -e - 1);
      }
      check_pair(hp, r, c, S, L1Distance{});
      check_pair(r, hp, c, S, L1Distance{});
    }
    // Another mass on one side (0.6), and on both sides (masses 4): other scales.
    auto light = r;
    for (auto& x : light) x *= 0.6;
    check_pair(p, light, c, S, L1Distance{});
    auto p4 = p, r4 = r;
    for (auto& x : p4) x *= 4.0;
    for (auto& x : r4) x *= 4.0;
    CHECK(check_pair(p4, r4, c, S, L1Distance{}).shift == F - 41);
  }

  TEST_CASE("the 16-bit stage (nearly flat distances): sides at other scales, near-ties") {
    // A shape against a nearly uniform one: the distance varies with the shift by little more
    // than the byte error, so the 15-bit stage runs, and the two sides have different word
    // scales (one is shifted right, with its extra error bounded by its non-zero count).
    std::mt19937 rng(5);
    const std::array<Index, 3> c{4, 5, 12};
    const Index S = 6, F = 72, C = 20;
    const std::size_t n = static_cast<std::size_t>(C) * F;
    std::uniform_real_distribution<double> U(0.0, 1.0);
    int trials = 0;
    for (int t = 0; t < 60; ++t) {
      std::vector<double> shape(n, 0.0), flat(n, 0.0);
      double ms = 0, mf = 0;
      const double eps = std::ldexp(1.0, -6 - t % 8);  // relative ripple of the flat side
      for (Index k = 0; k < C; ++k) {
        const double amp = U(rng), mu = 2 * std::numbers::pi * U(rng), base = U(rng) < 0.2 ? 0.0 : U(rng);
        for (Index f = 0; f < F; ++f) {
          const std::size_t i = static_cast<std::size_t>(k) * F + f;
          ms += shape[i] = amp * std::exp(3.0 * std::cos(2 * std::numbers::pi * f / F - mu));
          mf += flat[i] = base * (1.0 + eps * (U(rng) - 0.5));
        }
      }
      for (auto& x : shape) x /= ms;
      for (auto& x : flat) x /= mf;
      const auto a = check_pair(shape, flat, c, S, L1Distance{});
      const auto b = check_pair(flat, shape, c, S, t % 2 ? L1Distance{} : L1Distance{});
      CHECK(a.shift >= 0);
      CHECK(b.shift >= 0);
      ++trials;
    }
    CHECK(trials == 60);
  }

  TEST_CASE("the 15-bit stage: the error of a truncating right shift is needed") {
    // p uniform in azimuth (so the byte stage gives way to the 15-bit one) at a word scale 2^5
    // times finer than q's, so p's words are shifted right by 5 bits. Built so that the shift
    // reverses the order of two shift classes: every p word loses 0.9 of a unit of q's scale,
    // against q's values X - 1, X + 1 (the best shifts, s >= 9) and X, X + 18 (s <= 8, shift 0
    // among them, which the search evaluates first). Without the shift's error term (< 1 per
    // non-zero word) the best shifts' interval lies above the other class's, and the search
    // returns shift 0.
    const std::array<Index, 3> c{1, 2, 20};
    const Index N = 20, S = 18, F = 360;
    const double u = std::ldexp(1.0, -20), X = 1000.0, K = 20000.0;  // u: one unit of q's words
    // Cell 0 of q: fine bin 0 of block ph holds A_ph, bin 9 holds B_ph, so that O_s[ph] is
    // A_ph + B_ph = b_ph for s <= 8 and A_ph + B_(ph-1) = a_ph for s >= 9. Cell 1 holds the
    // complement (K - those values: flat azimuth marginals, so the marginal bound keeps every
    // shift) where p is empty.
    std::vector<double> a(N), b(N), A(N), B(N);
    for (Index ph = 0; ph < N; ++ph) {
      a[ph] = ph == 0 ? X - 1 : X + 1;
      b[ph] = ph == 0 ? X + 18 : X;
    }
    B[0] = 19;
    for (Index ph = 1; ph < N; ++ph) B[ph] = B[ph - 1] + b[ph] - a[ph];
    for (Index ph = 0; ph < N; ++ph) A[ph] = b[ph] - B[ph];
    std::vector<double> fq(2 * F, 0.0), fp(2 * F, 0.0);
    const double KB = 40.0, KA = K - KB;
    for (Index ph = 0; ph < N; ++ph) {
      fq[ph * S] = A[ph] * u;
      fq[ph * S + 9] = B[ph] * u;
      fq[F + ph * S] = (KA - A[ph]) * u;
      fq[F + ph * S + 9] = (KB - B[ph]) * u;
      fp[ph * S] = (X + 0.9) * u;
    }
    for (double v : fq) REQUIRE(v >= 0.0);
    const auto cp = rebin(fp, c, S), cq = rebin(fq, c, S);
    const auto tp = make_rotation_table(cp, fp, c, S), tq = make_rotation_table(cq, fq, c, S);
    REQUIRE(tq.cache.scale16 == 1.0 / u);   // q's values are whole words
    REQUIRE(tp.cache.scale16 == 32.0 / u);  // p's words are shifted by 5 bits
    const auto fast = rotation_distance(tp, tq);
    const auto naive = rotation_distance_naive(cp, fp, fq, c, S);
    CHECK(naive.shift % S >= 9);
    CHECK(fast.distance == naive.distance);
    CHECK(fast.shift == naive.shift);
    const auto fi = rotation_distance(tp, tq, IntersectionDistance{});
    const auto ni = rotation_distance_naive(cp, fp, fq, c, S, IntersectionDistance{});
    CHECK(fi.distance == ni.distance);
    CHECK(fi.shift == ni.shift);
  }

  TEST_CASE("the 15-bit stage: the same for q's words shifted") {
    // The mirror of the case above: p (uniform in azimuth, value X in units v of p's words)
    // gets the coarser scale from a third cell that q leaves empty (40 X), and q's words, 2^5
    // times finer, are shifted right by 5 bits, each losing 0.9 of a unit: q's values are
    // X + 1.9, X - 0.1 (the best shifts, s >= 9) and X - 17.1, X + 0.9 (s <= 8).
    const std::array<Index, 3> c{1, 3, 20};
    const Index N = 20, S = 18, F = 360;
    const double v = std::ldexp(1.0, -20), X = 800.0, K = X + 40.0;
    std::vector<double> a(N), b(N), A(N), B(N);
    for (Index ph = 0; ph < N; ++ph) {
      a[ph] = ph == 0 ? X + 1.9 : X - 0.1;
      b[ph] = ph == 0 ? X - 17.1 : X + 0.9;
    }
    B[0] = 19;
    for (Index ph = 1; ph < N; ++ph) B[ph] = B[ph - 1] + b[ph] - a[ph];
    for (Index ph = 0; ph < N; ++ph) A[ph] = b[ph] - B[ph];
    std::vector<double> fq(3 * F, 0.0), fp(3 * F, 0.0);
    const double KB = 40.0, KA = K - KB;
    for (Index ph = 0; ph < N; ++ph) {
      fq[ph * S] = A[ph] * v;
      fq[ph * S + 9] = B[ph] * v;
      fq[F + ph * S] = (KA - A[ph]) * v;
      fq[F + ph * S + 9] = (KB - B[ph]) * v;
      fp[ph * S] = X * v;
      fp[2 * F + ph * S] = 40 * X * v;
    }
    for (double x : fq) REQUIRE(x >= 0.0);
    const auto cp = rebin(fp, c, S), cq = rebin(fq, c, S);
    const auto tp = make_rotation_table(cp, fp, c, S), tq = make_rotation_table(cq, fq, c, S);
    REQUIRE(tp.cache.scale16 == 1.0 / v);
    REQUIRE(tq.cache.scale16 == 32.0 / v);  // q's words are shifted by 5 bits
    const auto fast = rotation_distance(tp, tq);
    const auto naive = rotation_distance_naive(cp, fp, fq, c, S);
    CHECK(naive.shift % S >= 9);
    CHECK(fast.distance == naive.distance);
    CHECK(fast.shift == naive.shift);
  }

  TEST_CASE("byte windows: a nearly uniform q (narrow windows), p below and above them, both above") {
    // q's byte windows follow its own range per cell: a shape nearly uniform in azimuth gets a
    // fine scale, and the other side's values then fall below or above the windows (exact
    // excesses). Where both sides lie above a window the interval widens by twice the smaller
    // excess. Fast must equal naive in each case.
    std::mt19937 rng(17);
    const std::array<Index, 3> c{5, 10, 20};
    const Index S = 18, F = 360, C = 50;
    const std::size_t n = static_cast<std::size_t>(C) * F;
    std::uniform_real_distribution<double> U(0.0, 1.0);
    auto bumps = [&](double kappa) {
      std::vector<double> h(n, 0.0);
      double total = 0;
      for (Index k = 0; k < C; ++k) {
        if (U(rng) < 0.3) continue;
        const double amp = U(rng), mu = 2 * std::numbers::pi * U(rng);
        for (Index f = 0; f < F; ++f)
          total += h[static_cast<std::size_t>(k) * F + f] =
              amp * std::exp(kappa * std::cos(2 * std::numbers::pi * f / F - mu));
      }
      for (auto& x : h) x /= total;
      return h;
    };
    for (int t = 0; t < 3; ++t) {
      // Nearly uniform q (a ball with voxel noise of 1-4 %).
      std::vector<double> q(n, 0.0);
      double total = 0;
      const double eps = 0.01 * (1 + t);
      for (Index k = 0; k < C; ++k) {
        const double base = U(rng) < 0.4 ? 0.0 : U(rng);
        for (Index f = 0; f < F; ++f)
          total += q[static_cast<std::size_t>(k) * F + f] = base * (1.0 + eps * (U(rng) - 0.5));
      }
      for (auto& x : q) x /= total;
      const auto p = bumps(2.0 + t);
      const auto cq = rebin(q, c, S);
      CHECK(make_rotation_table(cq, q, c, S).cache.scale8 >= 65536.0);  // 8 times finer than for a person
      check_pair(p, q, c, S, L1Distance{});
      check_pair(p, q, c, S, IntersectionDistance{});
      check_pair(q, p, c, S, L1Distance{});
    }
    for (int t = 0; t < 3; ++t) {
      // Spikes: a few fine bins of q hold much of its mass, so that q's finest useful scale
      // saturates them, and p (a rotated copy, spikes amplified) lies above the same windows.
      auto q = bumps(3.0);
      for (int i = 0; i < 4; ++i) q[(static_cast<std::size_t>(i) * 4447 + 331 * t) % n] += 0.02 + 0.01 * i;
      std::vector<double> p(n);
      const Index by = 37 + 50 * t;
      for (Index k = 0; k < C; ++k)
        for (Index f = 0; f < F; ++f)
          p[static_cast<std::size_t>(k) * F + (f + by) % F] = q[static_cast<std::size_t>(k) * F + f];
      for (auto& x : p) x = x > 0.01 ? 1.5 * x : x * (1.0 + 0.2 * U(rng));
      check_pair(p, q, c, S, L1Distance{});
      check_pair(p, q, c, S, IntersectionDistance{});
      check_pair(q, p, c, S, L1Distance{});
    }
  }

  TEST_CASE("a figure against a ball (azimuth-symmetric) and a tipped figure: fast = naive") {
    ShapeHistogramOptions o;
    o.grid.placement = GridPlacement::fixed_cell;
    o.grid.cell_size = 0.03;
    const auto fig = shape_histogram(test::figure(), SphericalBinning{}, o);
    const auto ball =
        shape_histogram(test::translated(test::icosphere(3, 0.5), {0, 0, 1}), SphericalBinning{}, o);
    const Eigen::Matrix3d tip = Eigen::AngleAxisd(1.2, Vector3::UnitX()).toRotationMatrix();
    const auto tipped = shape_histogram(test::translated(test::rotated(test::figure(), tip), {0, 0, 1}),
                                        SphericalBinning{}, o);
    for (const auto* a : {&fig, &ball, &tipped})
      for (const auto* b : {&fig, &ball, &tipped}) {
        if (a == b) continue;
        const auto fast = rotation_distance(*a, *b);
        const auto naive = rotation_distance_naive(*a, *b);
        CHECK(fast.distance == naive.distance);
        CHECK(fast.shift == naive.shift);
        CHECK(fast.evaluated < 360);  // the estimates leave only a few canonical sums
      }
  }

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

  TEST_CASE("a user's own distance policy: fast search equals the naive one") {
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
    const auto fast =
        rotation_distance(make_rotation_table(cf, f, c, 3), make_rotation_table(cg, g, c, 3), Linf{});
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

namespace {

/// A histogram nearly uniform in azimuth (a ball with voxel noise): each cell kept by `keep`
/// holds a random level times 1 + eps (u - 1/2), u drawn per block of `sub` fine bins (so that
/// the coarse bins vary by about eps), times 1 + (v - 1/2) / 100 per fine bin.
template <class Keep>
std::vector<double> flat_hist(Index cells, Index fine, Index sub, double eps, std::mt19937& rng, Keep keep) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> h(static_cast<std::size_t>(cells) * fine, 0.0);
  double total = 0;
  for (Index k = 0; k < cells; ++k) {
    const double level = keep(k) ? 0.2 + U(rng) : 0.0;
    double ripple = 1.0;
    for (Index f = 0; f < fine; ++f) {
      if (f % sub == 0) ripple = 1.0 + eps * (U(rng) - 0.5);
      total += h[static_cast<std::size_t>(k) * fine + f] = level * ripple * (1.0 + 0.01 * (U(rng) - 0.5));
    }
  }
  for (auto& x : h) x /= total;
  return h;
}

/// A shape peaked in azimuth: each cell (60 %) a von Mises bump of concentration kappa.
std::vector<double> bump_hist(Index cells, Index fine, double kappa, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> h(static_cast<std::size_t>(cells) * fine, 0.0);
  double total = 0;
  for (Index k = 0; k < cells; ++k) {
    if (U(rng) < 0.4 && k > 0) continue;
    const double amp = U(rng), mu = 2 * std::numbers::pi * U(rng);
    for (Index f = 0; f < fine; ++f)
      total += h[static_cast<std::size_t>(k) * fine + f] =
          amp * std::exp(kappa * std::cos(2 * std::numbers::pi * f / fine - mu));
  }
  for (auto& x : h) x /= total;
  return h;
}

}  // namespace

TEST_SUITE("histogram") {
  TEST_CASE("byte windows from p's side: a nearly uniform p against a peaked q, and the reverse") {
    // p far flatter in azimuth than q: the search takes the byte windows from p's own coarse
    // rows (RotationTable::own_scale8) and brings q's 15-bit words into them per pair (k bits
    // coarser). p occupying a prefix of q's cells (a ball inside a figure) trims the rows and
    // adds q's other cells as a constant per offset s; p occupying all of them does not.
    std::mt19937 rng(23);
    const std::array<Index, 3> c{5, 10, 20};
    const Index S = 18, F = 360, C = 50;
    int own_first = 0, shifted = 0, trimmed = 0;
    for (int t = 0; t < 12; ++t) {
      const double eps = std::array{0.01, 0.1, 0.3, 0.6, 1.0, 0.05}[t % 6];  // ripple of the coarse bins
      const bool inner = t % 2 == 0;
      const auto p = flat_hist(C, F, S, eps, rng, [&](Index k) { return inner ? k < 20 : true; });
      const auto q = bump_hist(C, F, 2.0 + t % 3, rng);
      const auto cp = rebin(p, c, S), cq = rebin(q, c, S);
      const auto tp = make_rotation_table(cp, p, c, S), tq = make_rotation_table(cq, q, c, S);
      own_first += tp.cache.own_scale8 >= 16.0 * tq.cache.scale8;
      shifted += std::ilogb(tq.cache.scale16) > std::ilogb(tp.cache.own_scale8);
      trimmed += inner;
      check_pair(p, q, c, S, L1Distance{});
      check_pair(p, q, c, S, IntersectionDistance{});
      check_pair(q, p, c, S, L1Distance{});
    }
    CHECK(own_first >= 6);
    CHECK(shifted >= 3);
    CHECK(trimmed == 6);
  }
}

TEST_SUITE("histogram") {
  TEST_CASE(
      "byte windows from p's side: values on the window edges and half-points, spikes, q shifted by k bits") {
    // Built on the grids exactly: p's coarse values are (b_c + j) 2^-19 (j in 0..255, so p's own
    // scale is 2^19 and its window of cell c starts at b_c), q's are whole words w 2^-(19+k) (its
    // largest value 30000 words: q's word scale 2^(19+k), k bits finer than p's bytes). q takes
    // p's window edges, half-points of the byte grid (rounded halves up), values just below and
    // far above the windows, zeros, and in two cells a second fine bin at offset 9 (so that the
    // sub-bin offset s matters). Cells 6..9 hold q only (trimmed off p's rows), cell 5 p only.
    const std::array<Index, 3> c{2, 5, 20};
    const Index N = 20, S = 18, F = 360, C = 10;
    for (int k : {0, 1, 3, 8, 9}) {
      std::mt19937 rng(100 + k);
      std::uniform_int_distribution<int> J(0, 255), W(0, 2000);
      const double up = std::ldexp(1.0, -19), uq = std::ldexp(1.0, -19 - k);
      std::vector<double> fp(static_cast<std::size_t>(C) * F, 0.0), fq(fp.size(), 0.0);
      for (Index cell = 0; cell < 6; ++cell) {
        const int b = k >= 8 ? 20 + 10 * cell : 1000 + 300 * cell;  // b 2^k <= 32767
        for (Index ph = 0; ph < N; ++ph) {
          const int j = ph == 0 ? 0 : ph == 1 ? 255 : J(rng);
          fp[cell * F + ph * S] = (b + (ph == 2 ? 127.5 : double(j))) * up;  // 127.5: a half-point
          if (cell == 5) continue;
          const long bk = long(b) << k;
          long w = 0;
          switch ((ph + cell) % 8) {
            case 0:
              w = bk;
              break;  // p's lower edge
            case 1:
              w = std::min(30000L, bk + (255L << k));
              break;  // upper edge
            case 2:
              w = bk + (37L << k) + (k > 0 ? 1L << (k - 1) : 0);
              break;  // a half-point
            case 3:
              w = std::max(0L, bk - 1 - W(rng));
              break;  // below
            case 4:
              w = 30000;
              break;  // far above (q's largest)
            case 5:
              w = 0;
              break;
            default:
              w = std::min(30000L, bk + (long(J(rng)) << k) + (W(rng) % (1L << k)));
              break;
          }
          fq[cell * F + ph * S] = double(std::min(w, 30000L)) * uq;
        }
      }
      for (Index cell = 6; cell < C; ++cell)
        for (Index ph = 0; ph < N; ++ph) fq[cell * F + ph * S] = double(W(rng)) * uq;
      for (Index cell : {1, 3})  // offset 9 of each block: O_s differs for s <= 8 and s >= 9
        for (Index ph = 0; ph < N; ++ph) fq[cell * F + ph * S + 9] = double(W(rng) % 500) * uq;
      const auto cp = rebin(fp, c, S), cq = rebin(fq, c, S);
      const auto tp = make_rotation_table(cp, fp, c, S), tq = make_rotation_table(cq, fq, c, S);
      CAPTURE(k);
      REQUIRE(tp.cache.own_scale8 == 1.0 / up);
      REQUIRE(tq.cache.scale16 == 1.0 / uq);
      if (k < 8)
        CHECK(tp.cache.own_scale8 >= 16.0 * tq.cache.scale8);  // p's windows first (k = 9: not usable)
      check_pair(fp, fq, c, S, L1Distance{});
      check_pair(fp, fq, c, S, IntersectionDistance{});
      check_pair(fq, fp, c, S, L1Distance{});
      // q turned by 1 .. 359 fine bins: every alignment of the edge values against p's rows.
      for (Index by : {1, 9, 18, 131}) {
        std::vector<double> r(fq.size());
        for (Index cell = 0; cell < C; ++cell)
          for (Index f = 0; f < F; ++f) r[cell * F + (f + by) % F] = fq[cell * F + f];
        check_pair(fp, r, c, S, L1Distance{});
      }
    }
  }

  TEST_CASE("byte windows from p's side: all-zero p or q, spikes in a nearly uniform p") {
    std::mt19937 rng(31);
    const std::array<Index, 3> c{5, 10, 20};
    const Index S = 18, F = 360, C = 50;
    const std::vector<double> zero(static_cast<std::size_t>(C) * F, 0.0);
    const auto q = bump_hist(C, F, 3.0, rng);
    const auto p = flat_hist(C, F, S, 0.05, rng, [](Index k) { return k < 30; });
    check_pair(zero, q, c, S, L1Distance{});
    check_pair(q, zero, c, S, L1Distance{});
    check_pair(zero, p, c, S, IntersectionDistance{});
    check_pair(p, zero, c, S, L1Distance{});
    check_pair(zero, zero, c, S, L1Distance{});
    // A few fine bins of p hold much of its mass: its own windows widen (a coarser scale), q's
    // words are then shifted by more bits.
    auto sp = p;
    for (std::size_t i = 0; i < 3; ++i) sp[(i * 2711 + 40) % (20 * F)] += 0.01 * (1 + i);
    check_pair(sp, q, c, S, L1Distance{});
    check_pair(sp, q, c, S, IntersectionDistance{});
    check_pair(q, sp, c, S, L1Distance{});
  }

#ifdef DESCRY_HISTOGRAM_SAD
  TEST_CASE(
      "re-quantising q's words into p's byte windows: vector and scalar kernels against the definition") {
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> U(0, 32767), B(0, 255);
    for (int k = 0; k <= 8; ++k)
      for (int trial = 0; trial < 4; ++trial) {
        const Index rows = trial % 2 ? 3 : 1;
        const std::size_t row_words = trial < 2 ? 48 : 32, wpitch = row_words + 8, dpitch = row_words - 5;
        std::vector<std::uint16_t> w(rows * wpitch + 16), base(row_words), mask(row_words);
        for (auto& x : w) x = static_cast<std::uint16_t>(trial == 3 ? (U(rng) >> 4) : U(rng));
        for (std::size_t i = 0; i < row_words; ++i) {
          base[i] =
              static_cast<std::uint16_t>(std::min(32767L, long(B(rng) * 97 % 32768 >> (k / 2)) << (k / 2)));
          mask[i] = i % 7 == 6 ? 0 : 0xffff;
        }
        // Words on the window edges and on half-points.
        w[0] = base[0];
        w[1] = static_cast<std::uint16_t>(std::min(32767L, long(base[1]) + (255L << k)));
        w[2] =
            static_cast<std::uint16_t>(std::min(32767L, long(base[2]) + (3L << k) + (k ? 1L << (k - 1) : 0)));
        std::uint64_t ex_ref = 0, er_ref = 0;
        std::vector<std::uint8_t> ref(rows * dpitch + row_words, 0), got = ref, scal = ref;
        for (Index r = 0; r < rows; ++r)
          for (std::size_t i = 0; i < row_words; ++i) {
            const double x = w[r * wpitch + i] & mask[i], d = x - base[i];
            const double dc = std::clamp(d, 0.0, std::ldexp(255.0, k));
            const double y = std::min(255.0, std::floor(std::ldexp(dc, -k) + 0.5));  // halves up
            ex_ref += static_cast<std::uint64_t>(std::abs(d - dc));
            er_ref += static_cast<std::uint64_t>(std::abs(dc - std::ldexp(y, k)));
            ref[r * dpitch + i] = static_cast<std::uint8_t>(y);
          }
        // Rows are written in increasing order, each over the previous one's tail: compare the
        // bytes every row keeps (the last row's in full).
        std::uint64_t ex = 0, er = 0, ex_s = 0, er_s = 0;
        detail::requantise_words(w.data(), wpitch, rows, row_words, base.data(), mask.data(), k, got.data(),
                                 dpitch, &ex, &er);
        detail::requantise_words_scalar(w.data(), wpitch, rows, row_words, base.data(), mask.data(), k,
                                        scal.data(), dpitch, &ex_s, &er_s);
        CHECK(ex == ex_ref);
        CHECK(er == er_ref);
        CHECK(ex_s == ex_ref);
        CHECK(er_s == er_ref);
        for (Index r = 0; r < rows; ++r)
          for (std::size_t i = 0; i < (r + 1 == rows ? row_words : dpitch); ++i) {
            CHECK(got[r * dpitch + i] == ref[r * dpitch + i]);
            CHECK(scal[r * dpitch + i] == ref[r * dpitch + i]);
          }
      }
  }
#endif
}

namespace {

/// Fine histogram (cells x 20 x 18) whose cell 0 has O_s[ph] = b[ph] for s <= 8 and a[ph] for
/// s >= 9 (bin 0 of block ph holds A_ph, bin 9 holds B_ph, with A_ph + B_ph = b_ph and A_ph +
/// B_(ph-1) = a_ph; a and b need the same sum), and cell 1 about the complement K - O_s[ph]
/// (nearly flat azimuth marginals, so that the marginal bound keeps every shift; whole units,
/// from the whole parts of A and B, so that its words' rounding cannot mirror cell 0's and
/// both classes get the same sum there); values in units u. With
/// wide > 0, cell 2 alternates 0 and `wide` over the blocks (the complement takes it too): q's
/// byte windows coarse.
std::vector<double> two_class_q(const std::vector<double>& a, const std::vector<double>& b, double K,
                                double u, Index cells, double wide = 0.0) {
  const Index N = 20, S = 18, F = 360;
  std::vector<double> A(N), B(N);
  B[0] = 40;
  for (Index ph = 1; ph < N; ++ph) B[ph] = B[ph - 1] + b[ph] - a[ph];
  for (Index ph = 0; ph < N; ++ph) A[ph] = b[ph] - B[ph];
  const double KB = 200.0, KA = K - KB;
  std::vector<double> fq(static_cast<std::size_t>(cells) * F, 0.0);
  for (Index ph = 0; ph < N; ++ph) {
    REQUIRE(A[ph] >= 0.0);
    REQUIRE(B[ph] >= 0.0);
    REQUIRE(B[ph] <= KB);
    fq[ph * S] = A[ph] * u;
    fq[ph * S + 9] = B[ph] * u;
    const double w = ph % 2 ? wide : 0.0;
    REQUIRE(KA - A[ph] - w >= 0.0);
    fq[F + ph * S] = (KA - std::floor(A[ph]) - w) * u;
    fq[F + ph * S + 9] = (KB - std::floor(B[ph])) * u;
    fq[2 * F + ph * S] = w * u;
  }
  return fq;
}

}  // namespace

TEST_SUITE("histogram") {
  TEST_CASE("byte windows from p's side: each rounding error term is needed") {
    // p uniform in cell 0 (value x), q's cell 0 in two shift classes: a (s >= 9, the best, shift
    // 9 first) and b (s <= 8). Each pair is built so that one kind of rounding alone turns the
    // order of the classes round in bytes: a's byte sum (plus exact excesses) exceeds b's by
    // more than the slack while its exact sum is smaller. Without that term of the interval
    // the search excludes class a and returns a shift of class b. Units: u = one word of q.
    const std::array<Index, 3> c{1, 4, 20};
    const Index N = 20, S = 18, F = 360;
    const double u = std::ldexp(1.0, -20), K = 30000, X = 1001;  // X odd: X + 1/2 rounds to X + 1
    auto run = [&](const std::vector<double>& fp, const std::vector<double>& fq, int k) {
      const auto cp = rebin(fp, c, S), cq = rebin(fq, c, S);
      const auto tp = make_rotation_table(cp, fp, c, S), tq = make_rotation_table(cq, fq, c, S);
      REQUIRE(tq.cache.scale16 == 1.0 / u);
      REQUIRE(std::ilogb(tq.cache.scale16) -
                  std::min(std::ilogb(tp.cache.own_scale8), std::ilogb(tq.cache.scale16)) ==
              k);
      REQUIRE(tp.cache.own_scale8 >= 16.0 * tq.cache.scale8);  // p's windows first
      const auto naive = rotation_distance_naive(cp, fp, fq, c, S);
      CHECK(naive.shift == 9);
      const auto fast = rotation_distance(tp, tq);
      CHECK(fast.distance == naive.distance);
      CHECK(fast.shift == naive.shift);
      const auto ni = rotation_distance_naive(cp, fp, fq, c, S, IntersectionDistance{});
      const auto fi = rotation_distance(tp, tq, IntersectionDistance{});
      CHECK(fi.distance == ni.distance);
      CHECK(fi.shift == ni.shift);
    };
    // p's cell 2 alternates 0 and v over the blocks, against q's 0 and `wide`: even coarse
    // shifts align them (the best), odd ones cost far more, so that the byte sums of one offset
    // s spread (else the stage gives way to the 15-bit one). v also sets p's own scale (its
    // range: 2^20 for v = 200 words, 2^18 for v = 760).
    auto uniform_p = [&](double x, double v) {
      std::vector<double> fp(4 * F, 0.0);
      for (Index ph = 0; ph < N; ++ph) {
        fp[ph * S] = x * u;
        fp[2 * F + ph * S] = (ph % 2 ? v : 0.0) * u;
      }
      return fp;
    };
    SUBCASE("p's rounding (p on half-points of the byte grid, k = 0)") {
      // x = X + 1/2 rounds to X: a (X - 1, then X + 1) gains 1/2 per value in bytes, b (X + 18,
      // then X) loses 1/2: bytes a 20 > b 18, exact a 11 < b 27.
      std::vector<double> a(N, X + 1), b(N, X);
      a[0] = X - 1;
      b[0] = X + 18;
      run(uniform_p(X + 0.5, 200), two_class_q(a, b, K, u, 4, 5000.0), 0);
    }
    // Two classes for q's rounding: a 19 values half a unit above x (rounded away from it), b
    // 17 values 3/8 above (rounded towards it), one below x, one at x + 5.125: same sums; bytes
    // a 19 > b 7, exact a 9.5 < b 13.5.
    std::vector<double> a(N, X + 0.5), b(N, X + 0.375);
    a[0] = X;
    b[0] = X;
    b[1] = X - 2;
    b[2] = X + 5.125;
    SUBCASE("q's words' own rounding (q between whole words, k = 0)") {
      run(uniform_p(X, 200), two_class_q(a, b, K, u, 4, 5000.0), 0);
    }
    SUBCASE("q's rounding into p's bytes (whole words, k = 2)") {
      // p's own scale 2^18, so q's words are brought 2 bits down; a quarter of a byte is then
      // the finest fraction: a 19 values at x + 1/2 (rounded up, away), b 17 at x + 1/4
      // (towards), one at x - 2, one at x + 7.25: bytes a 19 > b 9, exact a 9.5 < b 13.5.
      // q's cell 2 (0 or 20000 words) keeps q's windows coarse (2^13): p's are taken first.
      std::vector<double> a4(N, 4 * (X + 0.5)), b4(N, 4 * (X + 0.25));
      a4[0] = b4[0] = 4 * X;
      b4[1] = 4 * (X - 2);
      b4[2] = 4 * (X + 7.25);
      run(uniform_p(4 * X, 760), two_class_q(a4, b4, K, u, 4, 20000.0), 2);
    }
  }
}
