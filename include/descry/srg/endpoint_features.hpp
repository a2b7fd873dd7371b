// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The three endpoint features of Mohamed & Ben Hamza (§3, eq. 5; docs/algorithms.md,
/// "Spectral Reeb graph"). For each skeleton endpoint v_i (degree-1 node) of a skeleton with root c:
///
/// - relative node area   a_i  = node_area(v_i) / total area,
/// - relative node path   dv_i = sum_k delta(v_i, v_k) / sum_k delta(c, v_k),
/// - relative centroid path dc_i = delta(c, v_i) / sum_k delta(c, v_k),
///
/// where k runs over all endpoints and delta is the Dijkstra shortest-path distance along the
/// skeleton (edge weight = skeleton length, i.e. centroid-to-centroid distance). node_area() is
/// the area of the endpoint's terminal branch (see srg/skeleton_graph.hpp), the reading of "the
/// area of the neighbouring triangles of the endpoint" that does not depend on the number of
/// levels. All three are ratios, hence invariant to rigid motion and uniform scale.
///
/// Degenerate cases: no endpoint gives an empty feature set; if sum_k delta(c, v_k) = 0 (the
/// only endpoint is the root) dv and dc are 0.

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <vector>

#include "descry/core/error.hpp"
#include "descry/srg/skeleton_graph.hpp"

namespace descry {

/// Feature vectors w_i = (a_i, dv_i, dc_i) of the endpoints of one skeleton.
struct EndpointFeatures {
  /// Skeleton node index of each endpoint, ascending.
  std::vector<Index> endpoints;
  /// #endpoints by 3: columns a (relative node area), dv (relative node path), dc (relative
  /// centroid path). Dimensionless.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 3> w;

  Index size() const { return static_cast<Index>(endpoints.size()); }
};

/// Endpoint features of `g` relative to its root `g.root`.
/// \throws InvalidArgument if the root is not set, the graph is malformed, an endpoint is not
///         reachable from the root (a disconnected skeleton), or total_area is not positive.
inline EndpointFeatures compute_endpoint_features(const SkeletonGraph& g) {
  check_skeleton(g, "compute_endpoint_features");
  if (g.root < 0) throw InvalidArgument("compute_endpoint_features: the skeleton has no root node");
  if (!(g.total_area > 0)) throw InvalidArgument("compute_endpoint_features: total_area must be positive");
  EndpointFeatures f;
  f.endpoints = endpoints(g);
  const Index n = f.size();
  f.w.setZero(n, 3);
  if (n == 0) return f;
  const auto from_root = skeleton_distances(g, g.root);
  Scalar root_sum = 0;
  for (Index i = 0; i < n; ++i) {
    const Scalar d = from_root[static_cast<std::size_t>(f.endpoints[static_cast<std::size_t>(i)])];
    if (!std::isfinite(d))
      throw InvalidArgument("compute_endpoint_features: endpoint node " +
                            std::to_string(f.endpoints[static_cast<std::size_t>(i)]) +
                            " is not connected to the root (disconnected skeleton)");
    root_sum += d;
  }
  for (Index i = 0; i < n; ++i) {
    const Index v = f.endpoints[static_cast<std::size_t>(i)];
    f.w(i, 0) = node_area(g, v) / g.total_area;
    if (root_sum > 0) {
      const auto from_v = skeleton_distances(g, v);
      Scalar s = 0;
      for (Index k = 0; k < n; ++k)
        s += from_v[static_cast<std::size_t>(f.endpoints[static_cast<std::size_t>(k)])];
      f.w(i, 1) = s / root_sum;
      f.w(i, 2) = from_root[static_cast<std::size_t>(v)] / root_sum;
    }
  }
  return f;
}

}  // namespace descry
