// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The rotation-minimised distance of eq. 6:
///     s(p, q) = min_n D( SH(p), B(SH*(q) shifted by n fine azimuth bins) ),  n = 0 .. F-1,
/// with F = N * S fine azimuth bins (360 for 1 degree), N coarse azimuth bins, S = F / N fine bins
/// per coarse bin (18 for the paper's 20 bins), and B the re-binning that sums each group of S
/// consecutive fine bins. Shifting content at fine bin f to f + n means q rotated by +n * 360/F
/// degrees about the vertical axis; `angle_deg` of the result is that rotation.
///
/// Fast search (per pair, nothing re-binned): write n = S a + s. Then
///     B(SH*(q), n)[phi] = O_s[(phi - a) mod N],
/// where O_s (s = 0 .. S-1) are the S re-binnings of SH*(q) at sub-bin offset s, computed once per
/// descriptor (`RotationTable`). Each rotation is then a cyclic shift by a coarse rows of O_s: a
/// contiguous, vectorisable sum over the C = n0 * n1 cells of each azimuth row (phi-major layout).
/// Rotations are pruned by two per-rotation lower bounds, on the azimuth marginals (N terms
/// instead of N * C) and on the marginals over dimension 0 (N * n1 terms, r summed out), and by
/// early exit once the partial sum exceeds the best so far; the rotation with the smallest bound
/// is evaluated first. The row sums are added in the same order as the naive search
/// adds them, so the minimum and its shift are bit-for-bit those of `rotation_distance_naive`
/// (ties: the smallest shift).
///
/// `rotation_lower_bound` is rotation invariant (it compares the (r, theta) marginals, which no
/// azimuth shift changes) and costs C terms: k-NN queries can skip a pair when it already exceeds
/// the k-th best distance.

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/histogram/histogram_distance.hpp"
#include "descry/histogram/shape_histogram.hpp"

namespace descry {

/// What the rotation search needs from one descriptor, computed once (make_rotation_table).
struct RotationTable {
  Index cells = 0;       ///< C = n0 * n1
  Index coarse_phi = 1;  ///< N
  Index sub = 1;         ///< S: fine azimuth bins per coarse bin
  /// SH as rows of azimuth: coarse_t[phi * C + c] (N x C).
  std::vector<double> coarse_t;
  /// O_s: offsets[(s * N + phi) * C + c] = sum_{t<S} SH*[c][(S phi + t - s) mod F] (S x N x C).
  std::vector<double> offsets;
  /// Azimuth marginals: of SH, stored twice in a row (2N values, so that a cyclic shift is an
  /// offset), and of each O_s (S x N).
  std::vector<double> coarse_marginal, offset_marginal;
  /// Marginals over dimension 0 (r for the spherical binning), n1 values per azimuth row:
  /// of SH (N x n1) and of each O_s (S x N x n1): a second, tighter per-rotation bound.
  Index n1 = 1;
  std::vector<double> coarse_m0, offset_m0;
  /// (r, theta) marginal: sum over the azimuth of each cell (C values); rotation invariant.
  std::vector<double> cell_marginal;
  /// Total mass (sum of SH*).
  double mass = 0.0;

  Index fine_bins() const { return coarse_phi * sub; }
  /// Bytes held (for memory planning: 8 * C * N * (S + 1) + small).
  std::size_t bytes() const {
    return 8 * (coarse_t.size() + offsets.size() + coarse_marginal.size() + offset_marginal.size() +
                cell_marginal.size());
  }
};

/// Result of a rotation search.
struct RotationMatch {
  double distance = 0.0;  ///< min over shifts of D
  Index shift = 0;        ///< the minimising shift n in fine azimuth bins (smallest on ties)
  double angle_deg = 0.0; ///< n * 360 / F: rotate q by this about the vertical axis to match p
  Index evaluated = 0;    ///< rotations whose full sum was computed (pruning statistics)
};

namespace detail {
inline void check_layout(std::array<Index, 3> counts, Index sub, std::size_t coarse, std::size_t fine,
                         const char* who) {
  for (Index n : counts)
    if (n < 1) throw InvalidArgument(std::string(who) + ": bin counts must be positive");
  if (sub < 1) throw InvalidArgument(std::string(who) + ": fine bins per coarse bin must be >= 1");
  const std::size_t C = static_cast<std::size_t>(counts[0]) * counts[1];
  if (coarse != C * counts[2] || fine != C * counts[2] * sub)
    throw InvalidArgument(std::string(who) + ": histogram sizes do not match the bin counts");
}
}  // namespace detail

/// Precomputes the rotation table of a histogram pair SH (coarse, r-major) / SH* (fine, r-major,
/// counts[2] * sub azimuth bins).
/// \throws InvalidArgument if the sizes do not match counts and sub.
inline RotationTable make_rotation_table(std::span<const double> coarse, std::span<const double> fine,
                                         std::array<Index, 3> counts, Index sub) {
  detail::check_layout(counts, sub, coarse.size(), fine.size(), "make_rotation_table");
  RotationTable t;
  const Index C = counts[0] * counts[1], N = counts[2], S = sub, F = N * S;
  t.cells = C;
  t.coarse_phi = N;
  t.sub = S;
  t.coarse_t.resize(static_cast<std::size_t>(N) * C);
  for (Index c = 0; c < C; ++c)
    for (Index p = 0; p < N; ++p) t.coarse_t[static_cast<std::size_t>(p) * C + c] = coarse[c * N + p];
  t.offsets.resize(static_cast<std::size_t>(S) * N * C);
  for (Index c = 0; c < C; ++c) {
    const double* row = fine.data() + static_cast<std::size_t>(c) * F;
    for (Index s = 0; s < S; ++s)
      for (Index p = 0; p < N; ++p) {
        Index idx = S * p - s;  // in [-S, F), wrapped below; summed in increasing t like the naive search
        if (idx < 0) idx += F;
        double v = 0.0;
        for (Index k = 0; k < S; ++k) {
          v += row[idx];
          if (++idx == F) idx = 0;
        }
        t.offsets[(static_cast<std::size_t>(s) * N + p) * C + c] = v;
      }
  }
  t.coarse_marginal.assign(2 * static_cast<std::size_t>(N), 0.0);
  t.offset_marginal.assign(static_cast<std::size_t>(S) * N, 0.0);
  t.cell_marginal.assign(C, 0.0);
  for (Index p = 0; p < N; ++p) {
    for (Index c = 0; c < C; ++c) t.coarse_marginal[p] += t.coarse_t[static_cast<std::size_t>(p) * C + c];
    t.coarse_marginal[N + p] = t.coarse_marginal[p];
  }
  for (Index s = 0; s < S; ++s)
    for (Index p = 0; p < N; ++p)
      for (Index c = 0; c < C; ++c)
        t.offset_marginal[static_cast<std::size_t>(s) * N + p] += t.offsets[(static_cast<std::size_t>(s) * N + p) * C + c];
  for (Index c = 0; c < C; ++c)
    for (Index f = 0; f < F; ++f) t.cell_marginal[c] += fine[static_cast<std::size_t>(c) * F + f];
  // Marginals over dimension 0: cell c = l0 * n1 + l1.
  const Index n0 = counts[0];
  t.n1 = counts[1];
  t.coarse_m0.assign(static_cast<std::size_t>(N) * t.n1, 0.0);
  t.offset_m0.assign(static_cast<std::size_t>(S) * N * t.n1, 0.0);
  for (Index p = 0; p < N; ++p)
    for (Index l0 = 0; l0 < n0; ++l0)
      for (Index l1 = 0; l1 < t.n1; ++l1)
        t.coarse_m0[static_cast<std::size_t>(p) * t.n1 + l1] +=
            t.coarse_t[static_cast<std::size_t>(p) * C + l0 * t.n1 + l1];
  for (Index sp = 0; sp < S * N; ++sp)
    for (Index l0 = 0; l0 < n0; ++l0)
      for (Index l1 = 0; l1 < t.n1; ++l1)
        t.offset_m0[static_cast<std::size_t>(sp) * t.n1 + l1] +=
            t.offsets[static_cast<std::size_t>(sp) * C + l0 * t.n1 + l1];
  t.mass = detail::mass_of(fine);
  return t;
}

/// Rotation table of a shape histogram.
template <Binning B>
RotationTable make_rotation_table(const ShapeHistogram<B>& h) {
  return make_rotation_table(h.coarse, h.fine, h.counts, h.fine_per_coarse);
}

namespace detail {
inline void check_compatible(const RotationTable& p, const RotationTable& q, const char* who) {
  if (p.cells != q.cells || p.coarse_phi != q.coarse_phi || p.sub != q.sub || p.cells < 1)
    throw InvalidArgument(std::string(who) + ": histograms have different (or empty) bin layouts");
}
}  // namespace detail

namespace detail {
/// Whether the second per-rotation bound (marginals over dimension 0) of shift n exceeds limit.
template <MergeBoundedDistance D>
bool m0_bound_exceeds(const RotationTable& p, const RotationTable& q, Index n, double limit, const D& d) {
  const Index N = p.coarse_phi, S = p.sub, s = n % S, a = n / S, n1 = p.n1;
  const double factor = d.merge_factor(p.cells / n1);
  const double* o = q.offset_m0.data() + static_cast<std::size_t>(s) * N * n1;
  double partial = 0.0;
  for (Index ph = 0; ph < N; ++ph) {
    const Index row = ph + a < N ? ph + a : ph + a - N;
    partial += term_sum(p.coarse_m0.data() + static_cast<std::size_t>(row) * n1, o + static_cast<std::size_t>(ph) * n1,
                        n1, d);
    if (partial * factor > limit) return true;
  }
  return false;
}
}  // namespace detail

/// Fast exact eq. 6 (see the file comment).
/// \throws InvalidArgument if the two tables have different layouts.
template <HistogramDistance D = L1Distance>
RotationMatch rotation_distance(const RotationTable& p, const RotationTable& q, const D& d = {}) {
  detail::check_compatible(p, q, "rotation_distance");
  const Index C = p.cells, N = p.coarse_phi, S = p.sub, F = N * S;
  std::vector<double> rs(static_cast<std::size_t>(N));
  std::vector<double> lb;
  Index first = 0;
  if constexpr (MergeBoundedDistance<D>) {
    lb.resize(static_cast<std::size_t>(F));
    const double factor = d.merge_factor(C);
    double best = infinity;
    for (Index s = 0; s < S; ++s) {
      const double* om = q.offset_marginal.data() + static_cast<std::size_t>(s) * N;
      for (Index a = 0; a < N; ++a) {
        // Row phi of p meets row (phi - a) mod N of O_s.
        const double v = factor * detail::term_sum(p.coarse_marginal.data() + a, om, N, d);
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
    const double* o = q.offsets.data() + static_cast<std::size_t>(s) * N * C;
    for (Index ph = 0; ph < N; ++ph) {
      const Index row = ph + a < N ? ph + a : ph + a - N;
      const double v = detail::term_sum(p.coarse_t.data() + static_cast<std::size_t>(row) * C,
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
      if (C > p.n1 && detail::m0_bound_exceeds(p, q, n, limit, d)) continue;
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

/// The naive eq. 6: for every shift, re-bin the shifted SH*(q) and compare with SH(p). O(F * N * C * S).
/// Kept as the reference the fast search is tested against (same minimum, same shift).
/// \param coarse_p SH(p) r-major; fine_p SH*(p) (only its mass is used); fine_q SH*(q)
/// \throws InvalidArgument if the sizes do not match counts and sub.
template <HistogramDistance D = L1Distance>
RotationMatch rotation_distance_naive(std::span<const double> coarse_p, std::span<const double> fine_p,
                                      std::span<const double> fine_q, std::array<Index, 3> counts, Index sub,
                                      const D& d = {}) {
  detail::check_layout(counts, sub, coarse_p.size(), fine_p.size(), "rotation_distance_naive");
  detail::check_layout(counts, sub, coarse_p.size(), fine_q.size(), "rotation_distance_naive");
  const Index C = counts[0] * counts[1], N = counts[2], S = sub, F = N * S;
  std::vector<double> pt(static_cast<std::size_t>(N) * C), rebinned(static_cast<std::size_t>(N) * C);
  for (Index c = 0; c < C; ++c)
    for (Index ph = 0; ph < N; ++ph) pt[static_cast<std::size_t>(ph) * C + c] = coarse_p[c * N + ph];
  double best_sum = infinity;
  Index best_n = -1;
  for (Index n = 0; n < F; ++n) {
    for (Index ph = 0; ph < N; ++ph)
      for (Index c = 0; c < C; ++c) {
        double v = 0.0;
        for (Index t = 0; t < S; ++t) v += fine_q[static_cast<std::size_t>(c) * F + ((S * ph + t - n) % F + F) % F];
        rebinned[static_cast<std::size_t>(ph) * C + c] = v;
      }
    double total = 0.0;
    for (Index ph = 0; ph < N; ++ph)
      total += detail::term_sum(pt.data() + static_cast<std::size_t>(ph) * C,
                                rebinned.data() + static_cast<std::size_t>(ph) * C, C, d);
    if (total < best_sum) {
      best_sum = total;
      best_n = n;
    }
  }
  RotationMatch m;
  m.distance = d.finish(best_sum, detail::mass_of(fine_p), detail::mass_of(fine_q));
  m.shift = best_n;
  m.angle_deg = 360.0 * double(best_n) / double(F);
  m.evaluated = F;
  return m;
}

/// Fast eq. 6 between two shape histograms (builds both tables; precompute them for many pairs).
template <Binning B, HistogramDistance D = L1Distance>
RotationMatch rotation_distance(const ShapeHistogram<B>& p, const ShapeHistogram<B>& q, const D& d = {}) {
  return rotation_distance(make_rotation_table(p), make_rotation_table(q), d);
}

/// Naive eq. 6 between two shape histograms.
template <Binning B, HistogramDistance D = L1Distance>
RotationMatch rotation_distance_naive(const ShapeHistogram<B>& p, const ShapeHistogram<B>& q, const D& d = {}) {
  if (p.counts != q.counts || p.fine_per_coarse != q.fine_per_coarse)
    throw InvalidArgument("rotation_distance_naive: histograms have different bin layouts");
  return rotation_distance_naive(p.coarse, p.fine, q.fine, p.counts, p.fine_per_coarse, d);
}

/// Rotation-invariant lower bound of rotation_distance(p, q, d) (up to rounding, relative 1e-12):
/// D evaluated on the (r, theta) marginals, with merge_factor(N). O(C).
/// \throws InvalidArgument if the two tables have different layouts.
template <MergeBoundedDistance D = L1Distance>
double rotation_lower_bound(const RotationTable& p, const RotationTable& q, const D& d = {}) {
  detail::check_compatible(p, q, "rotation_lower_bound");
  const double s = detail::term_sum(p.cell_marginal.data(), q.cell_marginal.data(), p.cells, d);
  return d.finish(s * d.merge_factor(p.coarse_phi), p.mass, q.mass);
}

}  // namespace descry
