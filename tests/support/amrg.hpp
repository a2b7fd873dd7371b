// SPDX-License-Identifier: MPL-2.0
#pragma once
// Attributed multiresolution Reeb graphs for the aMRG tests: graphs of a tilted height function,
// a node count, a rigid motion with scaling, a user attribute and fast descriptor options.

#include <Eigen/Geometry>
#include <algorithm>
#include <descry/amrg/amrg_descriptor.hpp>
#include <descry/amrg/attributed_mrg.hpp>
#include <descry/amrg/node_attribute.hpp>
#include <descry/morse/height.hpp>
#include <descry/reeb/build_reeb_graph.hpp>
#include <span>
#include <string>
#include <vector>

#include "support/meshes.hpp"

namespace descry::test {

inline AttributedMrg height_amrg_via_context(const EigenMesh& m, Index R, const AttributeSet& set) {
  const VertexField f = normalize_to_unit_range(HeightFunction{Vector3(0.02, 0.01, 1.0)}.values(m));
  const ReebGraph g = build_reeb_graph(m, f, {.resolution = R});
  const MrgContext ctx(m, f, g);
  return attribute_mrg(ctx, set);
}
inline AttributedMrg height_amrg(const EigenMesh& m, Index R, const AttributeSet& set) {
  const VertexField f = normalize_to_unit_range(HeightFunction{Vector3(0.02, 0.01, 1.0)}.values(m));
  return build_amrg(m, f, R, set);
}
inline Index node_count(const AttributedMrg& a) {
  Index n = 0;
  for (const auto& r : a.resolutions) n += static_cast<Index>(r.nodes.size());
  return n;
}
/// The aMRG tests' similarity transform of `m` (support/meshes.hpp's rigidly_moved).
inline EigenMesh moved(const EigenMesh& m, double scale) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vector3(1, 2, 3).normalized()).toRotationMatrix();
  return rigidly_moved(m, scale, R, Vector3(3, -1, 2));
}
// A user attribute: the number of mesh vertices in a node (extensive, a count).
struct VertexCount {
  std::string name() const { return "vertex-count"; }
  std::vector<double> compute(const MrgContext& ctx, const MrgNodeView& v) const {
    double n = 0;
    for (Index d : ctx.finest_descendants(v.resolution, v.index))
      n += static_cast<double>(ctx.graph().finest().nodes[d].vertices.size());
    return {n};
  }
  double mass(std::span<const double> x) const { return x[0]; }
  double similarity(std::span<const double> x, std::span<const double> y) const {
    return std::min(x[0], y[0]);
  }
};
static_assert(NodeAttribute<VertexCount>);

inline AmrgOptions test_options() {
  AmrgOptions o;
  o.mu.threads = 1;
  o.mu.c = 0.01;  // fewer mu bases than Hilaga's 0.005: the tests stay fast under ASan
  return o;
}

}  // namespace descry::test
