// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// ROC evaluation of a dissimilarity against binary ground truth, §3.2 of Huang, Tung et al.
/// (3DPVT 2010):
///
/// - eq. 13, normalisation over the whole database: s'_ij = (s_ij - s_min) / (s_max - s_min)
///   with s_min = 0 and s_max the largest dissimilarity of all the database's matrices;
/// - eq. 14, classification: c_ij(tau) = 1 ("similar") if s'_ij < tau, else 0;
/// - eq. 12: TPR = ts / (ts + fd), FPR = fs / (fs + td), counting c_ij(tau) against c_ij^GT
///   (ts: true similar, fd: false dissimilar, fs: false similar, td: true dissimilar);
/// - the ROC curve: (FPR(tau), TPR(tau)) for tau sweeping [0, 1], here computed exactly by
///   sorting the scores once, O(n log n), rather than recounting for every threshold; equal
///   scores form one step (a diagonal segment), so ties are neither favoured nor penalised.
///   AUC is the trapezoid area under these points, which equals the probability that a random
///   similar pair scores lower than a random dissimilar one, ties counting one half.
///
/// `RocAccumulator` pools the pairs of many matrices (all people and motions, as in the
/// paper's Figure 6) into one curve with a single global threshold. `PairSelection` says which
/// pairs of a matrix count: all, one triangle of a symmetric self-similarity matrix, and/or
/// excluding the trivial band |i - j| <= b around the diagonal (b = N_t removes the pairs in which
/// each frame lies in the other's window; docs/algorithms.md, "Ground truth and temporal windows").

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include "descry/core/error.hpp"

namespace descry {

/// Binary ground truth: 1 = similar, 0 = dissimilar (one byte per pair).
using GroundTruthMatrix = Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic>;

/// Which entries (i, j) of a matrix are evaluated.
struct PairSelection {
  /// Only i < j (plus the diagonal unless excluded): for symmetric self-similarity matrices,
  /// where (j, i) repeats (i, j).
  bool upper_triangle = false;
  /// Exclude |i - j| <= exclude_band; -1 keeps every pair, 0 drops the diagonal only.
  int exclude_band = -1;

  bool selects(Eigen::Index i, Eigen::Index j) const {
    if (upper_triangle && j < i) return false;
    const Eigen::Index d = i > j ? i - j : j - i;
    return d > exclude_band;
  }
};

/// eq. 13 with s_min = 0: the largest entry over all matrices of a database.
/// \throws InvalidArgument if a matrix has a negative or non-finite entry.
inline double database_max_dissimilarity(std::span<const Eigen::MatrixXd> matrices) {
  double mx = 0;
  for (const auto& S : matrices) {
    if (!S.allFinite()) throw InvalidArgument("database_max_dissimilarity: non-finite dissimilarity");
    if (S.size() == 0) continue;
    if (S.minCoeff() < 0) throw InvalidArgument("database_max_dissimilarity: negative dissimilarity");
    mx = std::max(mx, S.maxCoeff());
  }
  return mx;
}

/// eq. 13: S / s_max (s_min = 0). If s_max == 0 (all shapes identical) the result is all zeros.
/// \throws InvalidArgument for s_max < 0 or non-finite.
inline Eigen::MatrixXd normalise_dissimilarity(const Eigen::MatrixXd& S, double s_max) {
  if (!(s_max >= 0) || !std::isfinite(s_max))
    throw InvalidArgument("normalise_dissimilarity: s_max must be >= 0");
  if (s_max == 0) return Eigen::MatrixXd::Zero(S.rows(), S.cols());
  return S / s_max;
}

/// eq. 14: 1 where s'_ij < tau.
inline GroundTruthMatrix classify_similar(const Eigen::MatrixXd& S_normalised, double tau) {
  return (S_normalised.array() < tau).cast<std::uint8_t>().matrix();
}

/// The four counts of eq. 12.
struct ConfusionCounts {
  std::int64_t ts = 0;  ///< classified similar, ground truth similar
  std::int64_t fs = 0;  ///< classified similar, ground truth dissimilar
  std::int64_t td = 0;  ///< classified dissimilar, ground truth dissimilar
  std::int64_t fd = 0;  ///< classified dissimilar, ground truth similar
  /// TPR = ts / (ts + fd); 0 when there is no similar pair.
  double tpr() const { return ts + fd > 0 ? static_cast<double>(ts) / static_cast<double>(ts + fd) : 0.0; }
  /// FPR = fs / (fs + td); 0 when there is no dissimilar pair.
  double fpr() const { return fs + td > 0 ? static_cast<double>(fs) / static_cast<double>(fs + td) : 0.0; }
};

/// Counts eq. 14 at threshold tau against the ground truth over the selected pairs.
/// \throws InvalidArgument if the sizes differ.
inline ConfusionCounts count_confusion(const Eigen::MatrixXd& S_normalised, const GroundTruthMatrix& gt,
                                       double tau, const PairSelection& sel = {}) {
  if (S_normalised.rows() != gt.rows() || S_normalised.cols() != gt.cols())
    throw InvalidArgument("count_confusion: matrix and ground truth differ in size");
  ConfusionCounts c;
  for (Eigen::Index j = 0; j < gt.cols(); ++j)
    for (Eigen::Index i = 0; i < gt.rows(); ++i) {
      if (!sel.selects(i, j)) continue;
      const bool pred = S_normalised(i, j) < tau, truth = gt(i, j) != 0;
      if (pred && truth)
        ++c.ts;
      else if (pred)
        ++c.fs;
      else if (truth)
        ++c.fd;
      else
        ++c.td;
    }
  return c;
}

/// An ROC curve: points sorted by increasing threshold, from (0, 0) to (1, 1).
struct RocCurve {
  std::vector<double> fpr, tpr;
  /// threshold[k]: the largest normalised score classified "similar" at point k; point k holds
  /// for every tau in (threshold[k], next distinct score]. Point 0 (nothing similar) has 0.
  std::vector<double> threshold;
  double auc = 0;              ///< trapezoid area under (fpr, tpr)
  std::int64_t positives = 0;  ///< ground-truth similar pairs
  std::int64_t negatives = 0;  ///< ground-truth dissimilar pairs

  /// TPR at a given FPR, linear between points; at a vertical step the higher TPR.
  double tpr_at_fpr(double f) const {
    if (fpr.empty()) return 0;
    f = std::clamp(f, 0.0, 1.0);
    const auto it = std::upper_bound(fpr.begin(), fpr.end(), f);
    const std::size_t k = static_cast<std::size_t>(it - fpr.begin());  // first point with fpr > f
    if (k == 0) return tpr.front();
    if (k == fpr.size()) return tpr.back();
    const double f0 = fpr[k - 1], f1 = fpr[k];
    return tpr[k - 1] + (tpr[k] - tpr[k - 1]) * (f - f0) / (f1 - f0);  // f1 > f >= f0
  }
  /// The equal error rate: the FPR where FPR = 1 - TPR (linear between points).
  double equal_error_rate() const {
    for (std::size_t k = 1; k < fpr.size(); ++k) {
      const double g0 = fpr[k - 1] - (1 - tpr[k - 1]), g1 = fpr[k] - (1 - tpr[k]);
      if (g0 <= 0 && g1 >= 0) {
        const double t = g1 > g0 ? -g0 / (g1 - g0) : 0.0;
        return fpr[k - 1] + t * (fpr[k] - fpr[k - 1]);
      }
    }
    return 0.5;
  }
  /// The curve sampled at `n` >= 2 evenly spaced FPR values 0..1 (for plots and JSON).
  RocCurve resampled(std::size_t n) const {
    if (n < 2) throw InvalidArgument("RocCurve::resampled: need n >= 2");
    RocCurve r;
    r.auc = auc;
    r.positives = positives;
    r.negatives = negatives;
    for (std::size_t k = 0; k < n; ++k) {
      const double f = static_cast<double>(k) / static_cast<double>(n - 1);
      r.fpr.push_back(f);
      r.tpr.push_back(tpr_at_fpr(f));
      // threshold of the last original point not beyond f
      const auto it = std::upper_bound(fpr.begin(), fpr.end(), f);
      r.threshold.push_back(it == fpr.begin() ? 0.0
                                              : threshold[static_cast<std::size_t>(it - fpr.begin()) - 1]);
    }
    return r;
  }
};

/// The exact ROC curve of scores (lower = predicted more similar) against labels (non-zero =
/// ground-truth similar), O(n log n).
/// \throws InvalidArgument if sizes differ, a score is non-finite, or one class is empty.
inline RocCurve roc_curve(std::span<const double> scores, std::span<const std::uint8_t> labels) {
  if (scores.size() != labels.size()) throw InvalidArgument("roc_curve: scores and labels differ in length");
  std::vector<std::size_t> order(scores.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (double s : scores)
    if (!std::isfinite(s)) throw InvalidArgument("roc_curve: non-finite score");
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
  RocCurve c;
  for (auto l : labels) (l ? c.positives : c.negatives)++;
  if (c.positives == 0 || c.negatives == 0)
    throw InvalidArgument("roc_curve: need both similar and dissimilar ground-truth pairs (have " +
                          std::to_string(c.positives) + " and " + std::to_string(c.negatives) + ")");
  const double P = static_cast<double>(c.positives), N = static_cast<double>(c.negatives);
  c.fpr.push_back(0);
  c.tpr.push_back(0);
  c.threshold.push_back(0);
  std::int64_t tp = 0, fp = 0;
  for (std::size_t k = 0; k < order.size();) {
    const double v = scores[order[k]];
    while (k < order.size() && scores[order[k]] == v) {  // one step per distinct score
      (labels[order[k]] ? tp : fp)++;
      ++k;
    }
    const double f = static_cast<double>(fp) / N, t = static_cast<double>(tp) / P;
    c.auc += (f - c.fpr.back()) * (t + c.tpr.back()) / 2;
    c.fpr.push_back(f);
    c.tpr.push_back(t);
    c.threshold.push_back(v);
  }
  return c;
}

/// Pools the selected pairs of many (dissimilarity, ground truth) matrices into one ROC curve,
/// normalised by the largest dissimilarity of every matrix added (eq. 13, whole database).
class RocAccumulator {
 public:
  /// Adds the selected pairs of S (raw, non-negative dissimilarities) with their ground truth.
  /// s_max is updated with every entry of S, selected or not.
  /// \throws InvalidArgument if sizes differ or S has negative or non-finite entries.
  void add(const Eigen::MatrixXd& S, const GroundTruthMatrix& gt, const PairSelection& sel = {}) {
    if (S.rows() != gt.rows() || S.cols() != gt.cols())
      throw InvalidArgument("RocAccumulator::add: matrix " + std::to_string(S.rows()) + "x" +
                            std::to_string(S.cols()) + " and ground truth " + std::to_string(gt.rows()) +
                            "x" + std::to_string(gt.cols()) + " differ in size");
    s_max_ = std::max(s_max_, database_max_dissimilarity(std::span<const Eigen::MatrixXd>(&S, 1)));
    for (Eigen::Index j = 0; j < S.cols(); ++j)
      for (Eigen::Index i = 0; i < S.rows(); ++i)
        if (sel.selects(i, j)) {
          scores_.push_back(S(i, j));
          labels_.push_back(gt(i, j) != 0);
        }
  }
  /// The pooled curve; thresholds are normalised scores s / s_max (eq. 13).
  /// \throws InvalidArgument as roc_curve (e.g. no similar pair at all).
  RocCurve curve() const {
    std::vector<double> s(scores_);
    if (s_max_ > 0)
      for (double& v : s) v /= s_max_;
    return roc_curve(s, labels_);
  }
  double s_max() const { return s_max_; }
  std::size_t pairs() const { return scores_.size(); }
  /// Ground-truth similar pairs added so far (pairs() - positives() are dissimilar); O(pairs).
  std::int64_t positives() const {
    return static_cast<std::int64_t>(std::count(labels_.begin(), labels_.end(), std::uint8_t{1}));
  }

 private:
  std::vector<double> scores_;
  std::vector<std::uint8_t> labels_;
  double s_max_ = 0;
};

}  // namespace descry
