// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Query by frame (Figure 7 of Huang, Tung et al.): the similarity curve of one query frame
/// against every frame of a sequence (a row of the, usually time-filtered, dissimilarity matrix)
/// and the frames where it has a local minimum below a threshold: the frames "similar in shape
/// and motion" to the query.
///
/// The curve is normalised to [0, 1] by its maximum (unless `normalise` is false), and the
/// threshold applies to the normalised curve. A local minimum is a frame j with c_j <= c_{j-1}
/// and c_j < c_{j+1} (the first frame of a flat bottom; an end frame compares with its only
/// neighbour). Matches are returned best first, each at least `min_separation` frames from
/// the better ones.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

#include "descry/core/error.hpp"

namespace descry {

/// Options of `query_matches`.
struct QueryOptions {
  double threshold = 0.2;  ///< keep minima with (normalised) value < threshold
  bool normalise = true;   ///< divide the curve by its maximum first
  int min_separation = 1;  ///< frames between two reported matches
  int max_matches = -1;    ///< at most this many (-1: all)
};

/// The curve and its thresholded local minima.
struct QueryResult {
  Eigen::VectorXd curve;              ///< (normalised) dissimilarity to each frame
  std::vector<Eigen::Index> matches;  ///< frames, best first
};

/// Local minima of `curve` below the threshold.
/// \throws InvalidArgument for an empty or non-finite curve, negative separation.
inline QueryResult query_matches(const Eigen::VectorXd& curve, const QueryOptions& o = {}) {
  if (curve.size() == 0) throw InvalidArgument("query_matches: empty curve");
  if (!curve.allFinite()) throw InvalidArgument("query_matches: non-finite dissimilarity");
  if (o.min_separation < 0) throw InvalidArgument("query_matches: min_separation must be >= 0");
  QueryResult r;
  r.curve = curve;
  const double mx = curve.maxCoeff();
  if (o.normalise && mx > 0) r.curve /= mx;
  const Eigen::Index n = r.curve.size();
  const auto& c = r.curve;
  std::vector<Eigen::Index> minima;
  for (Eigen::Index j = 0; j < n; ++j) {
    const bool left = j == 0 || c(j) <= c(j - 1);
    const bool right = j == n - 1 || c(j) < c(j + 1);
    if (n > 1 && left && right && c(j) < o.threshold) minima.push_back(j);
    if (n == 1 && c(j) < o.threshold) minima.push_back(j);
  }
  std::stable_sort(minima.begin(), minima.end(), [&](Eigen::Index a, Eigen::Index b) { return c(a) < c(b); });
  for (Eigen::Index j : minima) {
    bool far = true;
    for (Eigen::Index k : r.matches)
      if (std::abs(k - j) < o.min_separation) far = false;
    if (!far) continue;
    r.matches.push_back(j);
    if (o.max_matches >= 0 && static_cast<int>(r.matches.size()) >= o.max_matches) break;
  }
  return r;
}

}  // namespace descry
