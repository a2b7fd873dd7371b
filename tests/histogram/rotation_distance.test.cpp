// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <utility>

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

/// Fast (table) and naive searches on explicit fine histograms; both must agree bit for bit.
template <class D>
RotationMatch check_pair(const std::vector<double>& fp, const std::vector<double>& fq, std::array<Index, 3> counts,
                         Index sub, const D& d) {
  const auto cp = rebin(fp, counts, sub), cq = rebin(fq, counts, sub);
  const auto fast = rotation_distance(make_rotation_table(cp, fp, counts, sub), make_rotation_table(cq, fq, counts, sub), d);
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
    for (Index f = F / 2; f < F; ++f) h[static_cast<std::size_t>(k) * F + f] = h[static_cast<std::size_t>(k) * F + f - F / 2];
  check_pair(p, h, c, S, d);
  // p a rotated copy of h, plus a little noise: the minimum is near-tied between two shifts.
  std::vector<double> r(n);
  for (Index k = 0; k < C; ++k)
    for (Index f = 0; f < F; ++f) r[static_cast<std::size_t>(k) * F + (f + 77) % F] = h[static_cast<std::size_t>(k) * F + f];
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
    check_pair(random_hist(2 * 5 * 13, rng), random_hist(2 * 5 * 13, rng), {2, 5, 13}, 1, IntersectionDistance{});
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
          total += h[static_cast<std::size_t>(k) * F + f] = amp * std::exp(4.0 * std::cos(2 * std::numbers::pi * f / F - mu));
      }
      for (auto& x : h) x /= total;
      return h;
    };
    auto rotate = [&](const std::vector<double>& h, Index by) {
      std::vector<double> r(n);
      for (Index k = 0; k < C; ++k)
        for (Index f = 0; f < F; ++f) r[static_cast<std::size_t>(k) * F + (f + by) % F] = h[static_cast<std::size_t>(k) * F + f];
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
    REQUIRE(tq.scale16 == 1.0 / u);        // q's values are whole words
    REQUIRE(tp.scale16 == 32.0 / u);       // p's words are shifted by 5 bits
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
    REQUIRE(tp.scale16 == 1.0 / v);
    REQUIRE(tq.scale16 == 32.0 / v);  // q's words are shifted by 5 bits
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
        for (Index f = 0; f < F; ++f) total += q[static_cast<std::size_t>(k) * F + f] = base * (1.0 + eps * (U(rng) - 0.5));
      }
      for (auto& x : q) x /= total;
      const auto p = bumps(2.0 + t);
      const auto cq = rebin(q, c, S);
      CHECK(make_rotation_table(cq, q, c, S).scale8 >= 65536.0);  // 8 times finer than for a person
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
    const auto ball = shape_histogram(test::translated(test::icosphere(3, 0.5), {0, 0, 1}), SphericalBinning{}, o);
    const Eigen::Matrix3d tip = Eigen::AngleAxisd(1.2, Vector3::UnitX()).toRotationMatrix();
    const auto tipped = shape_histogram(test::translated(test::rotated(test::figure(), tip), {0, 0, 1}), SphericalBinning{}, o);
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
