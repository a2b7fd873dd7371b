// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Best transition frames between two sequences (§5 of Huang, Tung et al.; Huang et al. 2009
/// for concatenative synthesis): given the temporal dissimilarity S^t between sequence A (rows)
/// and B (columns), a transition "play A up to frame i, continue with B from frame j" is best
/// where S^t_ij is smallest: the shapes *and* the motions around i and j agree, so the cut is
/// seamless. Candidates can be restricted to windows of each sequence, kept away from the ends
/// (`margin`: the filter's window is truncated there and a transition needs frames to blend),
/// and, for A == B (loops), away from the trivial diagonal. Several transitions are returned
/// best first, each at least `min_separation` frames (in i or j) from the better ones.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "descry/core/error.hpp"

namespace descry {

/// Options of `find_transitions`. Frame ranges are half-open [begin, end); end < 0 means "to the end".
struct TransitionOptions {
  int count = 1;                ///< how many transitions (best first)
  int margin = 0;               ///< exclude the first and last `margin` frames of both sequences
  int a_begin = 0, a_end = -1;  ///< allowed frames of A (rows)
  int b_begin = 0, b_end = -1;  ///< allowed frames of B (columns)
  int exclude_band = -1;        ///< exclude |i - j| <= exclude_band (for A == B); -1: none
  int min_separation = 1;       ///< a further transition differs by >= this in i or in j
};

/// One transition: leave A after frame `i`, enter B at frame `j`, at dissimilarity `cost`.
struct Transition {
  Eigen::Index i = 0, j = 0;
  double cost = 0;
};

/// The best transitions under the options, best (lowest S^t) first; fewer than `count` if the
/// allowed region is exhausted, none if it is empty.
/// \throws InvalidArgument for count < 1, negative margin or separation, or non-finite entries.
inline std::vector<Transition> find_transitions(const Eigen::MatrixXd& S, const TransitionOptions& o = {}) {
  if (o.count < 1) throw InvalidArgument("find_transitions: count must be >= 1");
  if (o.margin < 0 || o.min_separation < 0)
    throw InvalidArgument("find_transitions: margin and separation must be >= 0");
  if (!S.allFinite()) throw InvalidArgument("find_transitions: non-finite dissimilarity");
  const Eigen::Index na = S.rows(), nb = S.cols();
  const Eigen::Index i0 = std::max<Eigen::Index>(o.a_begin, o.margin);
  const Eigen::Index i1 = std::min<Eigen::Index>(o.a_end < 0 ? na : o.a_end, na - o.margin);
  const Eigen::Index j0 = std::max<Eigen::Index>(o.b_begin, o.margin);
  const Eigen::Index j1 = std::min<Eigen::Index>(o.b_end < 0 ? nb : o.b_end, nb - o.margin);
  struct Cand {
    double c;
    Eigen::Index i, j;
  };
  std::vector<Cand> cands;
  for (Eigen::Index i = i0; i < i1; ++i)
    for (Eigen::Index j = j0; j < j1; ++j) {
      if (o.exclude_band >= 0 && std::abs(i - j) <= o.exclude_band) continue;
      cands.push_back({S(i, j), i, j});
    }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
    return a.c < b.c || (a.c == b.c && (a.i < b.i || (a.i == b.i && a.j < b.j)));
  });
  std::vector<Transition> out;
  for (const Cand& c : cands) {
    bool far = true;
    for (const Transition& t : out)
      if (std::abs(t.i - c.i) < o.min_separation && std::abs(t.j - c.j) < o.min_separation) far = false;
    if (!far) continue;
    out.push_back({c.i, c.j, c.c});
    if (static_cast<int>(out.size()) == o.count) break;
  }
  return out;
}

}  // namespace descry
