// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Key-frame summarisation of a sequence from its self-dissimilarity matrix D (n by n), trading
/// the number of key-frames (rate) against distortion, after the idea of Huang, Hilton & Starck
/// ("3D video summarization", cited as [7] in Huang, Tung et al.):
///
/// The sequence is cut into K *contiguous* segments; each segment is represented by its medoid
/// (the frame m minimising sum_{t in segment} D(t, m)); the distortion is the mean over all
/// frames of D(t, representative(t)). For every K the optimal cut is found exactly by dynamic
/// programming over the segment costs: O(n L^2) to cost all segments of length <= L, then
/// O(K n L) for the optimal K-segmentations, which also gives the whole rate-distortion curve
/// (distortion against K). Contiguity keeps key-frames in temporal order and each represents a
/// stretch of motion, which is what a summary (Figure 1) shows; a repeated pose in a periodic
/// motion is therefore represented again, by design.
///
/// K is chosen (in this order): `count` if > 0; the smallest K with distortion <= `max_distortion`
/// if > 0; the K minimising distortion + `lambda` K if lambda >= 0; otherwise the knee of the
/// curve (the point farthest below the chord from its first to its last point, both axes scaled
/// to [0, 1]).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "descry/core/error.hpp"

namespace descry {

/// Options of `select_keyframes`.
struct KeyframeOptions {
  int count = 0;               ///< fixed number of key-frames (0: choose)
  double max_distortion = 0;   ///< > 0: smallest K whose mean distortion is <= this
  double lambda = -1;          ///< >= 0: minimise distortion + lambda K
  int max_count = 64;          ///< the curve is computed for K up to this (clamped to n)
  int max_segment_length = 0;  ///< L, longest allowed segment (0: n, i.e. unrestricted)
};

/// The selection and the rate-distortion curve.
struct KeyframeResult {
  std::vector<Eigen::Index> keyframes;      ///< K frames, increasing
  std::vector<Eigen::Index> segment_begin;  ///< first frame of each segment
  std::vector<Eigen::Index> assignment;     ///< representative key-frame of every frame
  double distortion = 0;                    ///< mean D(t, representative(t))
  std::vector<int> rd_count;                ///< K of each curve point
  std::vector<double> rd_distortion;        ///< optimal mean distortion for that K
};

/// Key-frames of the sequence whose self-dissimilarity is D.
/// \throws InvalidArgument for a non-square, empty or non-finite D, a negative entry, or
///         options that make every segmentation infeasible (count * L < n, count > n);
///         ResourceError if n * L would exceed 10^8 segment costs.
inline KeyframeResult select_keyframes(const Eigen::MatrixXd& D, const KeyframeOptions& o = {}) {
  const Eigen::Index n = D.rows();
  if (n == 0 || D.cols() != n) throw InvalidArgument("select_keyframes: need a non-empty square matrix");
  if (!D.allFinite() || D.minCoeff() < 0)
    throw InvalidArgument("select_keyframes: entries must be finite and >= 0");
  if (o.count < 0 || o.max_count < 0 || o.max_segment_length < 0)
    throw InvalidArgument("select_keyframes: counts and lengths must be >= 0");
  const Eigen::Index L = o.max_segment_length > 0 ? std::min<Eigen::Index>(o.max_segment_length, n) : n;
  if (static_cast<double>(n) * static_cast<double>(L) > 1e8)
    throw ResourceError("select_keyframes: n * max_segment_length too large (" + std::to_string(n) + " * " +
                        std::to_string(L) + "); set max_segment_length");
  const Eigen::Index kmin = (n + L - 1) / L;
  Eigen::Index kmax = std::min<Eigen::Index>(n, std::max<Eigen::Index>(o.max_count, 1));
  if (o.count > 0) {
    if (o.count > n) throw InvalidArgument("select_keyframes: count exceeds the number of frames");
    if (o.count < kmin)
      throw InvalidArgument("select_keyframes: count * max_segment_length < number of frames");
    kmax = std::max<Eigen::Index>(kmax, o.count);
  }
  kmax = std::max(kmax, kmin);
  // cost(a, len - 1) and medoid for segment [a, a + len).
  Eigen::MatrixXd cost = Eigen::MatrixXd::Constant(n, L, std::numeric_limits<double>::infinity());
  Eigen::Matrix<Eigen::Index, Eigen::Dynamic, Eigen::Dynamic> medoid(n, L);
  std::vector<double> colsum(static_cast<std::size_t>(n));
  for (Eigen::Index a = 0; a < n; ++a) {
    const Eigen::Index end = std::min(n, a + L);
    std::fill(colsum.begin() + a, colsum.begin() + end, 0.0);
    for (Eigen::Index b = a; b < end; ++b) {
      for (Eigen::Index m = a; m < end; ++m) colsum[static_cast<std::size_t>(m)] += D(b, m);
      Eigen::Index best = a;
      for (Eigen::Index m = a + 1; m <= b; ++m)
        if (colsum[static_cast<std::size_t>(m)] < colsum[static_cast<std::size_t>(best)]) best = m;
      cost(a, b - a) = colsum[static_cast<std::size_t>(best)];
      medoid(a, b - a) = best;
    }
  }
  const double inf = std::numeric_limits<double>::infinity();
  // E(k-1, b): best total for frames [0, b] in k segments; start(k-1, b): first frame of the last one.
  Eigen::MatrixXd E = Eigen::MatrixXd::Constant(kmax, n, inf);
  Eigen::Matrix<Eigen::Index, Eigen::Dynamic, Eigen::Dynamic> start(kmax, n);
  for (Eigen::Index b = 0; b < L; ++b) {
    E(0, b) = cost(0, b);
    start(0, b) = 0;
  }
  for (Eigen::Index k = 1; k < kmax; ++k)
    for (Eigen::Index b = k; b < n; ++b)
      for (Eigen::Index a = std::max<Eigen::Index>(k, b - L + 1); a <= b; ++a) {
        const double v = E(k - 1, a - 1) + cost(a, b - a);
        if (v < E(k, b)) {
          E(k, b) = v;
          start(k, b) = a;
        }
      }
  KeyframeResult r;
  for (Eigen::Index k = kmin; k <= kmax; ++k) {
    r.rd_count.push_back(static_cast<int>(k));
    r.rd_distortion.push_back(E(k - 1, n - 1) / static_cast<double>(n));
  }
  // Choose K.
  std::size_t pick = 0;
  const auto& d = r.rd_distortion;
  if (o.count > 0) {
    pick = static_cast<std::size_t>(o.count - kmin);
  } else if (o.max_distortion > 0) {
    pick = d.size() - 1;
    for (std::size_t p = 0; p < d.size(); ++p)
      if (d[p] <= o.max_distortion) {
        pick = p;
        break;
      }
  } else if (o.lambda >= 0) {
    for (std::size_t p = 1; p < d.size(); ++p)
      if (d[p] + o.lambda * r.rd_count[p] < d[pick] + o.lambda * r.rd_count[pick]) pick = p;
  } else if (d.size() >= 3) {
    const double k0 = r.rd_count.front(), k1 = r.rd_count.back(), d0 = d.front(), d1 = d.back();
    const double dk = k1 - k0, dd = d0 - d1 > 0 ? d0 - d1 : 1.0;
    double best = -1;
    for (std::size_t p = 0; p < d.size(); ++p) {
      // Scaled point (x, y) and chord y = 1 - x; distance below the chord ~ (1 - x) - y.
      const double x = (r.rd_count[p] - k0) / dk, y = (d[p] - d1) / dd;
      const double gap = (1 - x) - y;
      if (gap > best) {
        best = gap;
        pick = p;
      }
    }
  }
  const Eigen::Index K = r.rd_count[pick];
  r.distortion = d[pick];
  // Backtrack the segmentation.
  std::vector<Eigen::Index> begins(static_cast<std::size_t>(K));
  Eigen::Index b = n - 1;
  for (Eigen::Index k = K - 1; k >= 0; --k) {
    const Eigen::Index a = start(k, b);
    begins[static_cast<std::size_t>(k)] = a;
    b = a - 1;
  }
  r.segment_begin = begins;
  r.assignment.resize(static_cast<std::size_t>(n));
  for (Eigen::Index k = 0; k < K; ++k) {
    const Eigen::Index a = begins[static_cast<std::size_t>(k)];
    const Eigen::Index e = k + 1 < K ? begins[static_cast<std::size_t>(k) + 1] : n;
    const Eigen::Index m = medoid(a, e - 1 - a);
    r.keyframes.push_back(m);
    for (Eigen::Index t = a; t < e; ++t) r.assignment[static_cast<std::size_t>(t)] = m;
  }
  return r;
}

}  // namespace descry
