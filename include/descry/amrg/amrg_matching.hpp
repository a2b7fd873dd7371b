// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Coarse-to-fine topological matching of two attributed MRGs: Hilaga et al.'s algorithm
/// (SIGGRAPH 2001 §5; docs/algorithms.md, "Multiresolution Reeb graph") with Tung and Schmitt's
/// topological consistency, and the similarity of eq. 10 of Huang et al. summed over resolutions.
///
/// **Node similarity.** sim(m, n) = sum_k lambda_k s_k(m, n) over the attributes k, where s_k is
/// the attribute's own similarity of the normalised values (min(x, y) for Hilaga's a and l and
/// the volume; min(mass) (1 - EMD) for histograms) and lambda_k = weight_k / sum of the weights
/// of the attributes present in both graphs (an attribute whose total is 0 in either graph, such
/// as the volume of a flat sheet, is left out). Because every attribute's masses sum to 1 per
/// resolution, sum_{m} sim(m, m) = 1 at every resolution.
///
/// **The search** (Hilaga's NLIST/MPAIR/MLIST):
/// 1. NLIST holds the nodes of the coarsest resolution of both graphs.
/// 2. Take the node x of largest importance sim(x, x) from either list (ties: first graph, lower
///    resolution, lower index).
/// 3. Its candidates are the nodes y of the other list with (a) the same resolution and interval
///    (identical mu range), (b) parents matched to each other (directly or through a group),
///    (c) the same MLIST label set, and
///    (d) Tung and Schmitt's consistency: the checks selected in `TopologyConsistency`.
/// 4. The candidate (or candidate group, below) of largest mat(x, y) = -loss(x, y) - loss(up(x), up(y)) -
/// loss(down(x),
///    down(y)) is matched, with loss(m, n) = (sim(m, m) + sim(n, n)) / 2 - sim(m, n) and up(.)
///    / down(.) the attribute sums of the neighbours in the next higher / lower interval.
/// 5. Label propagation: the new pair gets id p; every node reachable from x by a strictly
///    ascending path in x's resolution gets label +p, by a descending path -p, and the same from
///    y in the other graph, so later pairs stay on corresponding sides of earlier ones.
/// 6. The children of x and y join NLIST. A node without candidate leaves NLIST. Stop when
///    either list is empty.
///
/// **Similarity** (eq. 10, normalised): SIM(M, N) = (1 / |S|) sum_{r in S} sum_{(m, n) in C_r}
/// sim(m, n), over the compared resolutions S (default: all). Each resolution contributes at
/// most 1, so SIM lies in [0, 1], and SIM(M, M) = 1 when every node matches itself (it always
/// can: mat(m, m) = 0 is the largest possible score). The greedy search is not exactly symmetric
/// under ties; `amrg_similarity` averages both orders.
///
/// **Candidate groups** (Hilaga; `max_group`): besides single nodes, a set of 2..max_group
/// candidates that pass (a)-(c) and share a neighbour (a node split in one graph but not in the
/// other) competes as one candidate with summed attributes and neighbour sums; the topology
/// checks (d) apply to single candidates only. A matched group yields one pair per member, the
/// group's sim(x, group) shared among them in proportion to their importance. Singles are
/// tried first and win ties, so self-matching is unaffected.

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "descry/amrg/attributed_mrg.hpp"
#include "descry/amrg/node_attribute.hpp"
#include "descry/core/error.hpp"
#include "descry/reeb/reeb_matcher.hpp"

namespace descry {

/// Tung and Schmitt's topological consistency checks (their `topoConsistent` mask).
struct TopologyConsistency {
  /// Both nodes have neighbours above, or neither; the same below (both end nodes or neither).
  bool same_end_status = true;
  /// Equal numbers of distinct neighbours above and below.
  bool same_neighbour_counts = false;
  /// Equal up_end_nodes and down_end_nodes counts.
  bool same_end_node_counts = false;
};

/// Options of match_amrg().
struct AmrgMatchOptions {
  /// Resolutions whose pairs are summed (S above); empty = all. Resolutions coarser than the
  /// finest compared one are always *matched* (the search is coarse to fine), only not scored.
  std::vector<Index> resolutions = {};
  TopologyConsistency topology = {};
  /// Hilaga's candidate groups: up to this many unmatched same-range nodes of the other graph
  /// that share a neighbour may match one node jointly (their attributes summed); < 2 disables.
  Index max_group = 5;
};

/// One matched pair.
struct AmrgPair {
  Index resolution = 0;
  Index first = -1, second = -1;  ///< node indices in the first and second graph
  double similarity = 0;          ///< sim(first, second), before the 1/|S| factor
};

/// Result of match_amrg().
struct AmrgMatch {
  /// SIM(M, N) in [0, 1].
  double similarity = 0;
  /// Sum of sim over the pairs of each resolution (each in [0, 1]).
  std::vector<double> per_resolution;
  /// All matched pairs, in the order found (including resolutions not scored).
  std::vector<AmrgPair> pairs;
};

namespace detail {

struct AmrgSimilarity {
  const AttributeSet& set;
  std::vector<double> lambda;  // per attribute, normalised over the present ones

  double sim(const std::vector<std::vector<double>>& x, const std::vector<std::vector<double>>& y) const {
    double s = 0;
    for (std::size_t k = 0; k < lambda.size(); ++k)
      if (lambda[k] > 0) s += lambda[k] * set.entries()[k].similarity(x[k], y[k]);
    return s;
  }
};

// Attribute sums over `ids` (all-zero values of the right lengths when `ids` is empty, so an
// attribute never sees an empty vector).
inline std::vector<std::vector<double>> amrg_sum(const std::vector<AmrgNode>& nodes,
                                                 const std::vector<Index>& ids, std::size_t na) {
  std::vector<std::vector<double>> s(na);
  if (!nodes.empty())
    for (std::size_t k = 0; k < na && k < nodes.front().attributes.size(); ++k)
      s[k].assign(nodes.front().attributes[k].size(), 0.0);
  for (Index i : ids) {
    const auto& a = nodes[static_cast<std::size_t>(i)].attributes;
    for (std::size_t k = 0; k < na; ++k) {
      if (s[k].size() < a[k].size()) s[k].resize(a[k].size(), 0.0);
      for (std::size_t c = 0; c < a[k].size(); ++c) s[k][c] += a[k][c];
    }
  }
  return s;
}

inline void amrg_propagate(const std::vector<AmrgNode>& nodes, Index start, bool up, int label,
                           std::vector<std::vector<int>>& labels) {
  std::vector<char> seen(nodes.size(), 0);
  std::vector<Index> stack{start};
  seen[static_cast<std::size_t>(start)] = 1;
  while (!stack.empty()) {
    const Index x = stack.back();
    stack.pop_back();
    for (Index y : up ? nodes[static_cast<std::size_t>(x)].up : nodes[static_cast<std::size_t>(x)].down)
      if (!seen[static_cast<std::size_t>(y)]) {
        seen[static_cast<std::size_t>(y)] = 1;
        auto& l = labels[static_cast<std::size_t>(y)];
        l.insert(std::upper_bound(l.begin(), l.end(), label), label);
        stack.push_back(y);
      }
  }
}

}  // namespace detail

namespace detail {

// The graphs must come from the same cuts and attribute set. \throws InvalidArgument otherwise.
inline void check_matchable(const AttributedMrg& a, const AttributedMrg& b, const AttributeSet& set) {
  const Index R = a.num_resolutions();
  if (R != b.num_resolutions() || R == 0)
    throw InvalidArgument("match_amrg: the graphs have different (or no) resolutions: " + std::to_string(R) +
                          " and " + std::to_string(b.num_resolutions()));
  for (Index r = 0; r < R; ++r)
    if (a.resolutions[r].num_intervals != b.resolutions[r].num_intervals)
      throw InvalidArgument("match_amrg: resolution " + std::to_string(r) + " has different interval counts");
  const std::size_t na = set.size();
  if (a.attribute_names.size() != na || b.attribute_names.size() != na)
    throw InvalidArgument("match_amrg: the attribute set does not match the graphs' attributes");
  for (std::size_t k = 0; k < na; ++k)
    if (a.attribute_names[k] != set.entries()[k].name || b.attribute_names[k] != set.entries()[k].name)
      throw InvalidArgument("match_amrg: attribute " + std::to_string(k) + " is '" + a.attribute_names[k] +
                            "' / '" + b.attribute_names[k] + "', the set has '" + set.entries()[k].name +
                            "'");
}

// lambda_k: the attribute weights over the attributes present (total > 0) in both graphs, summing to 1.
inline AmrgSimilarity present_weights(const AttributedMrg& a, const AttributedMrg& b,
                                      const AttributeSet& set) {
  const std::size_t na = set.size();
  AmrgSimilarity S{set, std::vector<double>(na, 0.0)};
  double wsum = 0;
  for (std::size_t k = 0; k < na; ++k) {
    bool present = true;
    for (Index r = 0; r < a.num_resolutions(); ++r)
      present =
          present && a.resolutions[r].attribute_totals[k] > 0 && b.resolutions[r].attribute_totals[k] > 0;
    if (present) {
      S.lambda[k] = set.entries()[k].weight;
      wsum += S.lambda[k];
    }
  }
  if (wsum > 0)
    for (double& l : S.lambda) l /= wsum;
  return S;
}

// Per graph, per resolution: partner, MLIST labels, importance sim(m, m), and the attribute
// sums of the neighbours above / below with their self-similarities (for mat).
struct AmrgSideState {
  using Attrs = std::vector<std::vector<double>>;
  std::vector<std::vector<Index>> partner;
  std::vector<std::vector<std::vector<int>>> labels;
  std::vector<std::vector<double>> importance;
  std::vector<std::vector<Attrs>> up_sum, down_sum;
  std::vector<std::vector<double>> up_self, down_self;

  AmrgSideState(const AttributedMrg& g, const AmrgSimilarity& S) {
    const Index R = g.num_resolutions();
    const std::size_t na = S.lambda.size(), nr = static_cast<std::size_t>(R);
    partner.resize(nr), labels.resize(nr), importance.resize(nr);
    up_sum.resize(nr), down_sum.resize(nr), up_self.resize(nr), down_self.resize(nr);
    for (Index r = 0; r < R; ++r) {
      const auto& nodes = g.resolutions[r].nodes;
      partner[r].assign(nodes.size(), -1);
      labels[r].assign(nodes.size(), {});
      importance[r].resize(nodes.size());
      up_sum[r].resize(nodes.size()), down_sum[r].resize(nodes.size());
      up_self[r].resize(nodes.size()), down_self[r].resize(nodes.size());
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        if (nodes[i].attributes.size() != na)
          throw InvalidArgument("match_amrg: a node lacks attribute values");
        importance[r][i] = S.sim(nodes[i].attributes, nodes[i].attributes);
        up_sum[r][i] = amrg_sum(nodes, nodes[i].up, na);
        down_sum[r][i] = amrg_sum(nodes, nodes[i].down, na);
        up_self[r][i] = S.sim(up_sum[r][i], up_sum[r][i]);
        down_self[r][i] = S.sim(down_sum[r][i], down_sum[r][i]);
      }
    }
  }
};

// Hilaga's search (the file comment's steps 1-6) over two graphs: the lists, the state of each
// side, and one method per step.
class AmrgSearch {
 public:
  using Attrs = std::vector<std::vector<double>>;

  AmrgSearch(const AttributedMrg& a, const AttributedMrg& b, const AmrgSimilarity& S,
             const AmrgMatchOptions& opts, Index finest_matched)
      : S_(S),
        opts_(opts),
        finest_(finest_matched),
        G_{&a, &b},
        st_{AmrgSideState(a, S), AmrgSideState(b, S)} {
    for (int s = 0; s < 2; ++s)
      for (Index i = 0; i < static_cast<Index>(G_[s]->resolutions[0].nodes.size()); ++i)
        list_[s].emplace_back(0, i);
    out_.per_resolution.assign(static_cast<std::size_t>(a.num_resolutions()), 0.0);
  }

  // Every iteration removes at least one entry from a list; entries are added only as children
  // of a new pair, so the loop is bounded by the total node count.
  AmrgMatch run() {
    while (!list_[0].empty() && !list_[1].empty()) {
      const auto [side, r, x] = take_most_important();
      std::vector<std::size_t> best;  // positions in list[o] of the chosen node or group
      double best_mat = -infinity;
      const std::vector<std::size_t> eligible = best_single(side, r, x, best, best_mat);
      if (opts_.max_group >= 2 && eligible.size() >= 2) best_group(side, r, x, eligible, best, best_mat);
      if (!best.empty()) commit(side, r, x, best);  // else x leaves NLIST
    }
    return std::move(out_);
  }

 private:
  struct Taken {
    int side;
    int r, x;
  };

  // Step 2: the node of largest importance from either list (ties: first graph, lower
  // resolution, lower index), removed from its list.
  Taken take_most_important() {
    int side = -1;
    std::size_t pos = 0;
    double best_imp = 0;
    Index best_r = 0, best_i = 0;
    for (int s = 0; s < 2; ++s)
      for (std::size_t p = 0; p < list_[s].size(); ++p) {
        const auto [r, i] = list_[s][p];
        const double imp = st_[s].importance[r][static_cast<std::size_t>(i)];
        const bool better = side < 0 || imp > best_imp ||
                            (imp == best_imp && s == side && (r < best_r || (r == best_r && i < best_i)));
        if (better) side = s, pos = p, best_imp = imp, best_r = r, best_i = i;
      }
    const Taken t{side, list_[side][pos].first, list_[side][pos].second};
    list_[side].erase(list_[side].begin() + static_cast<std::ptrdiff_t>(pos));
    return t;
  }

  bool consistent(const AmrgNode& x, const AmrgNode& y) const {
    const TopologyConsistency& tc = opts_.topology;
    if (tc.same_end_status && ((x.up.empty() != y.up.empty()) || (x.down.empty() != y.down.empty())))
      return false;
    if (tc.same_neighbour_counts && (x.up.size() != y.up.size() || x.down.size() != y.down.size()))
      return false;
    if (tc.same_end_node_counts && (x.up_end_nodes != y.up_end_nodes || x.down_end_nodes != y.down_end_nodes))
      return false;
    return true;
  }

  // mat = -loss(x, y) - loss(up) - loss(down), loss(m, n) = (sim(m,m) + sim(n,n)) / 2 - sim(m, n).
  double mat(int side, int r, int x, const Attrs& y_attr, double y_self, const Attrs& y_up, double y_up_self,
             const Attrs& y_down, double y_down_self) const {
    const AmrgSideState& sx = st_[side];
    const std::size_t xi = static_cast<std::size_t>(x);
    const AmrgNode& X = G_[side]->resolutions[r].nodes[xi];
    return -(0.5 * (sx.importance[r][xi] + y_self) - S_.sim(X.attributes, y_attr)) -
           (0.5 * (sx.up_self[r][xi] + y_up_self) - S_.sim(sx.up_sum[r][xi], y_up)) -
           (0.5 * (sx.down_self[r][xi] + y_down_self) - S_.sim(sx.down_sum[r][xi], y_down));
  }

  // Step 3-4 for single candidates: the eligible nodes of the other list (same resolution and
  // interval, matched parents, same labels), and among the consistent ones the best by mat.
  std::vector<std::size_t> best_single(int side, int r, int x, std::vector<std::size_t>& best,
                                       double& best_mat) const {
    const int o = 1 - side;
    const AmrgNode& X = G_[side]->resolutions[r].nodes[static_cast<std::size_t>(x)];
    const auto& xl = st_[side].labels[r][static_cast<std::size_t>(x)];
    const auto& ys = G_[o]->resolutions[r].nodes;
    std::vector<std::size_t> eligible;
    for (std::size_t p = 0; p < list_[o].size(); ++p) {
      const auto [ry, y] = list_[o][p];
      if (ry != r) continue;
      const AmrgNode& Y = ys[static_cast<std::size_t>(y)];
      if (Y.interval != X.interval) continue;
      if (r > 0 && st_[side].partner[r - 1][static_cast<std::size_t>(X.parent)] != Y.parent &&
          st_[o].partner[r - 1][static_cast<std::size_t>(Y.parent)] != X.parent)
        continue;
      if (st_[o].labels[r][static_cast<std::size_t>(y)] != xl) continue;
      eligible.push_back(p);
      if (!consistent(X, Y)) continue;
      const std::size_t yi = static_cast<std::size_t>(y);
      const AmrgSideState& so = st_[o];
      const double m = mat(side, r, x, Y.attributes, so.importance[r][yi], so.up_sum[r][yi],
                           so.up_self[r][yi], so.down_sum[r][yi], so.down_self[r][yi]);
      if (m > best_mat) best_mat = m, best = {p};
    }
    return eligible;
  }

  // Hilaga's candidate groups: eligible nodes sharing a neighbour, matched jointly (at most
  // max_group of them, the most important first).
  void best_group(int side, int r, int x, const std::vector<std::size_t>& eligible,
                  std::vector<std::size_t>& best, double& best_mat) const {
    const int o = 1 - side;
    const auto& ys = G_[o]->resolutions[r].nodes;
    const std::size_t na = S_.lambda.size();
    auto node_at = [&](std::size_t p) -> const AmrgNode& {
      return ys[static_cast<std::size_t>(list_[o][p].second)];
    };
    std::vector<std::pair<Index, bool>> shared;  // (neighbour, above)
    for (std::size_t p : eligible) {
      for (Index z : node_at(p).up) shared.emplace_back(z, true);
      for (Index z : node_at(p).down) shared.emplace_back(z, false);
    }
    std::sort(shared.begin(), shared.end());
    shared.erase(std::unique(shared.begin(), shared.end()), shared.end());
    for (const auto& [z, above] : shared) {
      std::vector<std::size_t> group;
      for (std::size_t p : eligible) {
        const auto& nb = above ? node_at(p).up : node_at(p).down;
        if (std::binary_search(nb.begin(), nb.end(), z)) group.push_back(p);
      }
      if (group.size() < 2) continue;
      std::stable_sort(group.begin(), group.end(), [&](std::size_t u, std::size_t v) {
        return st_[o].importance[r][static_cast<std::size_t>(list_[o][u].second)] >
               st_[o].importance[r][static_cast<std::size_t>(list_[o][v].second)];
      });
      if (group.size() > static_cast<std::size_t>(opts_.max_group))
        group.resize(static_cast<std::size_t>(opts_.max_group));
      std::vector<Index> ids, up_ids, down_ids;
      for (std::size_t p : group) {
        ids.push_back(list_[o][p].second);
        up_ids.insert(up_ids.end(), node_at(p).up.begin(), node_at(p).up.end());
        down_ids.insert(down_ids.end(), node_at(p).down.begin(), node_at(p).down.end());
      }
      for (auto* v : {&up_ids, &down_ids}) {
        std::sort(v->begin(), v->end());
        v->erase(std::unique(v->begin(), v->end()), v->end());
      }
      const Attrs g = amrg_sum(ys, ids, na), gu = amrg_sum(ys, up_ids, na), gd = amrg_sum(ys, down_ids, na);
      const double m = mat(side, r, x, g, S_.sim(g, g), gu, S_.sim(gu, gu), gd, S_.sim(gd, gd));
      if (m > best_mat) best_mat = m, best = group;
    }
  }

  // Steps 5-6: record the pair(s), propagate labels, and queue the children.
  void commit(int side, int r, int x, std::vector<std::size_t> best) {
    const int o = 1 - side;
    const auto& xs = G_[side]->resolutions[r].nodes;
    const auto& ys = G_[o]->resolutions[r].nodes;
    const std::size_t xi = static_cast<std::size_t>(x), na = S_.lambda.size();
    std::vector<Index> ids;
    for (std::size_t p : best) ids.push_back(list_[o][p].second);
    std::sort(best.rbegin(), best.rend());
    for (std::size_t p : best) list_[o].erase(list_[o].begin() + static_cast<std::ptrdiff_t>(p));
    const Attrs joint = amrg_sum(ys, ids, na);
    const double joint_sim = S_.sim(xs[xi].attributes, joint), joint_self = S_.sim(joint, joint);
    st_[side].partner[r][xi] = ids.front();
    const int label = next_label_++;
    amrg_propagate(xs, x, true, label, st_[side].labels[r]);
    amrg_propagate(xs, x, false, -label, st_[side].labels[r]);
    if (r < finest_)
      for (Index c : xs[xi].children) list_[side].emplace_back(r + 1, c);
    for (Index y : ids) {
      const std::size_t yi = static_cast<std::size_t>(y);
      st_[o].partner[r][yi] = x;
      AmrgPair pr;
      pr.resolution = r;
      pr.first = side == 0 ? x : y;
      pr.second = side == 0 ? y : x;
      // A group's similarity is shared among its members in proportion to their importance.
      pr.similarity = ids.size() == 1
                          ? joint_sim
                          : (joint_self > 0 ? joint_sim * st_[o].importance[r][yi] / joint_self : 0.0);
      out_.pairs.push_back(pr);
      out_.per_resolution[static_cast<std::size_t>(r)] += pr.similarity;
      amrg_propagate(ys, y, true, label, st_[o].labels[r]);
      amrg_propagate(ys, y, false, -label, st_[o].labels[r]);
      if (r < finest_)
        for (Index c : ys[yi].children) list_[o].emplace_back(r + 1, c);
    }
  }

  const AmrgSimilarity& S_;
  const AmrgMatchOptions& opts_;
  Index finest_;  // children are queued only below this resolution
  const AttributedMrg* G_[2];
  AmrgSideState st_[2];
  std::vector<std::pair<Index, Index>> list_[2];  // (resolution, node): small, scanned linearly
  AmrgMatch out_;
  int next_label_ = 1;
};

}  // namespace detail

/// Matches two attributed MRGs built with the same cuts and attribute set (see the file comment).
/// \param a, b attributed MRGs with the same number of resolutions, intervals and attributes.
/// \param set the attribute set they were computed with (its similarities and weights).
/// \throws InvalidArgument if the graphs differ in resolutions, interval counts or attribute
///         names, the set does not match them, or a compared resolution does not exist.
inline AmrgMatch match_amrg(const AttributedMrg& a, const AttributedMrg& b, const AttributeSet& set,
                            const AmrgMatchOptions& opts = {}) {
  detail::check_matchable(a, b, set);
  const Index R = a.num_resolutions();
  std::vector<char> scored(static_cast<std::size_t>(R), opts.resolutions.empty() ? 1 : 0);
  Index finest_scored = opts.resolutions.empty() ? R - 1 : 0;
  for (Index r : opts.resolutions) {
    if (r < 0 || r >= R)
      throw InvalidArgument("match_amrg: compared resolution " + std::to_string(r) + " outside [0, " +
                            std::to_string(R - 1) + "]");
    scored[static_cast<std::size_t>(r)] = 1;
    finest_scored = std::max(finest_scored, r);
  }
  Index num_scored = 0;
  for (char s : scored) num_scored += s;
  const detail::AmrgSimilarity S = detail::present_weights(a, b, set);
  AmrgMatch out = detail::AmrgSearch(a, b, S, opts, finest_scored).run();
  for (Index r = 0; r < R; ++r)
    if (scored[static_cast<std::size_t>(r)])
      out.similarity += out.per_resolution[static_cast<std::size_t>(r)];
  out.similarity = std::clamp(out.similarity / static_cast<double>(num_scored), 0.0, 1.0);
  return out;
}

/// Symmetric similarity: the mean of match_amrg(a, b) and match_amrg(b, a), in [0, 1].
/// \throws as match_amrg.
inline double amrg_similarity(const AttributedMrg& a, const AttributedMrg& b, const AttributeSet& set,
                              const AmrgMatchOptions& opts = {}) {
  return 0.5 * (match_amrg(a, b, set, opts).similarity + match_amrg(b, a, set, opts).similarity);
}

/// The aMRG's default matcher as a `ReebMatcher` (reeb/reeb_matcher.hpp): dissimilarity =
/// 1 - amrg_similarity with the attribute set and options it holds. Cost: two greedy matchings,
/// O(N^2) node comparisons per resolution for N nodes.
struct TungMatcher {
  AttributeSet set{};
  AmrgMatchOptions options{};

  std::string tag() const {
    std::string s = "tung:S=";
    if (options.resolutions.empty()) s += "all";
    for (std::size_t i = 0; i < options.resolutions.size(); ++i) {
      if (i) s += ',';
      s += std::to_string(options.resolutions[i]);
    }
    const auto& t = options.topology;
    s += ";topo=";
    for (bool on : {t.same_end_status, t.same_neighbour_counts, t.same_end_node_counts}) s += on ? '1' : '0';
    return s;
  }
  /// SIM in [0, 1], symmetric. \throws as match_amrg.
  double similarity(const AttributedMrg& a, const AttributedMrg& b) const {
    return amrg_similarity(a, b, set, options);
  }
  /// 1 - SIM. \throws as match_amrg.
  double dissimilarity(const AttributedMrg& a, const AttributedMrg& b) const {
    return 1.0 - similarity(a, b);
  }
  /// The matching of a against b (one order), with its pairs.
  AmrgMatch match(const AttributedMrg& a, const AttributedMrg& b) const {
    return match_amrg(a, b, set, options);
  }
};

static_assert(ReebMatcher<TungMatcher, AttributedMrg>);

}  // namespace descry
