// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Retrieval evaluation of a dissimilarity matrix over a labelled shape collection, with the
/// measures of the Princeton Shape Benchmark (Shilane et al., SMI 2004). Every object is a query
/// against all the others (leave-one-out); the others are ranked by increasing dissimilarity,
/// ties broken by object index. With C = (size of the query's class) - 1 relevant objects:
///
/// - nearest neighbour (NN): 1 if the top-ranked object is relevant;
/// - first tier: relevant objects among the top C, divided by C;
/// - second tier: relevant objects among the top 2C, divided by C;
/// - E-measure: 2 / (1/P + 1/R) over the top 32 (P, R: precision and recall there; 0 if none);
/// - DCG: sum_i G_i / log2(i) with G_1 counted in full (G_i = 1 for a relevant i-th result),
///   divided by the ideal DCG 1 + sum_{i=2..C} 1/log2(i), so 1 is a perfect ranking;
/// - precision-recall: after the k-th relevant result, recall k/C and precision k/rank; the
///   interpolated precision at recall r is the largest precision at any recall >= r, evaluated
///   at fixed recall levels (default 0, 0.1, ..., 1: TREC's 11 points).
///
/// Scores are averaged over queries (each query weighs the same, PSB's "micro" average); queries
/// of a class with a single member (C = 0) have no relevant object and are skipped (counted in
/// `skipped_queries`). `class_mean_dissimilarity` gives the class-by-class table of the second
/// paper's Table 1.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <span>
#include <string>
#include <vector>

#include "descry/core/error.hpp"

namespace descry {

/// Options of `evaluate_retrieval`.
struct RetrievalOptions {
  /// Recall levels of the interpolated precision; empty: 0, 0.1, ..., 1.
  std::vector<double> recall_levels{};
  /// Number of results the E-measure looks at (PSB: 32).
  int e_measure_cutoff = 32;
};

/// Measures of one query.
struct QueryRetrieval {
  double nn = 0, first_tier = 0, second_tier = 0, e_measure = 0, dcg = 0;
  std::vector<double> precision;  ///< interpolated, at the recall levels
};

/// Averages over the queries, plus every query's own scores.
struct RetrievalResult {
  double nn = 0, first_tier = 0, second_tier = 0, e_measure = 0, dcg = 0;
  std::vector<double> recall;             ///< the recall levels
  std::vector<double> precision;          ///< mean interpolated precision at each level
  std::vector<QueryRetrieval> per_query;  ///< one per object (zeros for skipped ones)
  std::vector<bool> evaluated;            ///< false for skipped queries
  int skipped_queries = 0;
};

namespace detail {
inline std::vector<double> default_recall_levels() {
  std::vector<double> r;
  for (int k = 0; k <= 10; ++k) r.push_back(k / 10.0);
  return r;
}
}  // namespace detail

/// Scores of one query from the relevance of its ranked results (1 = relevant), with
/// `relevant_total` = C relevant objects in the collection.
inline QueryRetrieval score_ranking(std::span<const std::uint8_t> relevant, int relevant_total,
                                    const RetrievalOptions& opts = {}) {
  if (relevant_total <= 0) throw InvalidArgument("score_ranking: need at least one relevant object");
  const std::vector<double> levels =
      opts.recall_levels.empty() ? detail::default_recall_levels() : opts.recall_levels;
  const int C = relevant_total, n = static_cast<int>(relevant.size());
  QueryRetrieval q;
  q.nn = n > 0 && relevant[0] ? 1.0 : 0.0;
  int hits = 0;
  double dcg = 0;
  std::vector<double> pr_recall, pr_precision;
  for (int r = 0; r < n; ++r) {
    if (!relevant[static_cast<std::size_t>(r)]) continue;
    ++hits;
    const int rank = r + 1;
    if (rank <= C) q.first_tier += 1;
    if (rank <= 2 * C) q.second_tier += 1;
    dcg += rank == 1 ? 1.0 : 1.0 / std::log2(static_cast<double>(rank));
    pr_recall.push_back(static_cast<double>(hits) / C);
    pr_precision.push_back(static_cast<double>(hits) / rank);
  }
  q.first_tier /= C;
  q.second_tier /= C;
  double ideal = 1;
  for (int i = 2; i <= C; ++i) ideal += 1.0 / std::log2(static_cast<double>(i));
  q.dcg = dcg / ideal;
  const int cut = std::min(opts.e_measure_cutoff, n);
  int in_cut = 0;
  for (int r = 0; r < cut; ++r) in_cut += relevant[static_cast<std::size_t>(r)] ? 1 : 0;
  if (in_cut > 0) {
    const double P = static_cast<double>(in_cut) / cut, R = static_cast<double>(in_cut) / C;
    q.e_measure = 2 / (1 / P + 1 / R);
  }
  // Interpolated precision: running maximum from the high-recall end.
  for (int k = static_cast<int>(pr_precision.size()) - 2; k >= 0; --k)
    pr_precision[static_cast<std::size_t>(k)] =
        std::max(pr_precision[static_cast<std::size_t>(k)], pr_precision[static_cast<std::size_t>(k) + 1]);
  for (double level : levels) {
    const auto it = std::lower_bound(pr_recall.begin(), pr_recall.end(), level - 1e-12);
    q.precision.push_back(
        it == pr_recall.end() ? 0.0 : pr_precision[static_cast<std::size_t>(it - pr_recall.begin())]);
  }
  return q;
}

/// Leave-one-out retrieval over an n by n dissimilarity matrix D (row i: query i against all)
/// with class labels.
/// \throws InvalidArgument if D is not square, labels differ in number, D has non-finite
///         entries, or no class has two members.
inline RetrievalResult evaluate_retrieval(const Eigen::MatrixXd& D, std::span<const int> labels,
                                          const RetrievalOptions& opts = {}) {
  const Eigen::Index n = D.rows();
  if (D.cols() != n) throw InvalidArgument("evaluate_retrieval: the dissimilarity matrix must be square");
  if (static_cast<Eigen::Index>(labels.size()) != n)
    throw InvalidArgument("evaluate_retrieval: " + std::to_string(labels.size()) + " labels for " +
                          std::to_string(n) + " objects");
  if (!D.allFinite()) throw InvalidArgument("evaluate_retrieval: non-finite dissimilarity");
  std::map<int, int> class_size;
  for (int l : labels) ++class_size[l];
  RetrievalResult res;
  res.recall = opts.recall_levels.empty() ? detail::default_recall_levels() : opts.recall_levels;
  res.precision.assign(res.recall.size(), 0.0);
  res.per_query.resize(static_cast<std::size_t>(n));
  res.evaluated.assign(static_cast<std::size_t>(n), false);
  int evaluated = 0;
  std::vector<Eigen::Index> order;
  std::vector<std::uint8_t> rel;
  for (Eigen::Index i = 0; i < n; ++i) {
    const int C = class_size[labels[static_cast<std::size_t>(i)]] - 1;
    if (C <= 0) {
      ++res.skipped_queries;
      continue;
    }
    order.clear();
    for (Eigen::Index j = 0; j < n; ++j)
      if (j != i) order.push_back(j);
    std::stable_sort(order.begin(), order.end(),
                     [&](Eigen::Index a, Eigen::Index b) { return D(i, a) < D(i, b); });
    rel.clear();
    for (Eigen::Index j : order)
      rel.push_back(labels[static_cast<std::size_t>(j)] == labels[static_cast<std::size_t>(i)] ? 1 : 0);
    const QueryRetrieval q = score_ranking(rel, C, opts);
    res.nn += q.nn;
    res.first_tier += q.first_tier;
    res.second_tier += q.second_tier;
    res.e_measure += q.e_measure;
    res.dcg += q.dcg;
    for (std::size_t k = 0; k < res.precision.size(); ++k) res.precision[k] += q.precision[k];
    res.per_query[static_cast<std::size_t>(i)] = q;
    res.evaluated[static_cast<std::size_t>(i)] = true;
    ++evaluated;
  }
  if (evaluated == 0) throw InvalidArgument("evaluate_retrieval: no class has two or more members");
  const double e = evaluated;
  res.nn /= e;
  res.first_tier /= e;
  res.second_tier /= e;
  res.e_measure /= e;
  res.dcg /= e;
  for (double& p : res.precision) p /= e;
  return res;
}

/// Class-by-class mean dissimilarity (the shape of Table 1 of Mohamed & Ben Hamza): entry (a, b)
/// is the mean of D(i, j) over objects i of class a and j of class b, i != j. Classes are the
/// distinct labels in increasing order (returned in `classes` if given). A class with one member
/// has no (a, a) pair: its diagonal entry is NaN.
/// \throws InvalidArgument for a non-square D or a label count mismatch.
inline Eigen::MatrixXd class_mean_dissimilarity(const Eigen::MatrixXd& D, std::span<const int> labels,
                                                std::vector<int>* classes = nullptr) {
  const Eigen::Index n = D.rows();
  if (D.cols() != n || static_cast<Eigen::Index>(labels.size()) != n)
    throw InvalidArgument("class_mean_dissimilarity: need a square matrix and one label per object");
  std::vector<int> cls(labels.begin(), labels.end());
  std::sort(cls.begin(), cls.end());
  cls.erase(std::unique(cls.begin(), cls.end()), cls.end());
  auto idx = [&](int l) { return std::lower_bound(cls.begin(), cls.end(), l) - cls.begin(); };
  const Eigen::Index k = static_cast<Eigen::Index>(cls.size());
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(k, k), cnt = Eigen::MatrixXd::Zero(k, k);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i == j) continue;
      const auto a = idx(labels[static_cast<std::size_t>(i)]), b = idx(labels[static_cast<std::size_t>(j)]);
      sum(a, b) += D(i, j);
      cnt(a, b) += 1;
    }
  Eigen::MatrixXd out(k, k);
  for (Eigen::Index a = 0; a < k; ++a)
    for (Eigen::Index b = 0; b < k; ++b)
      out(a, b) = cnt(a, b) > 0 ? sum(a, b) / cnt(a, b) : std::numeric_limits<double>::quiet_NaN();
  if (classes) *classes = cls;
  return out;
}

}  // namespace descry
