// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Hilaga et al.'s two node attributes (SIGGRAPH 2001; docs/algorithms.md,
/// "Multiresolution Reeb graph"), as NodeAttribute models:
///
/// - `RelativeArea` a(m): the area of the node's region (m^2), normalised per resolution to sum
///   to 1 (the builder's regions tile the surface exactly, so no T-set rescaling is needed);
/// - `MuLength` l(m): the sum, over the node's finest-resolution descendants, of the extent
///   value_max - value_min of the Morse function on each, normalised per resolution to sum 1
///   (Hilaga: coarse attributes are sums of their children's).
///
/// Both compare as min(x, y). Hilaga's node similarity is w min(a) + (1 - w) min(l): give them
/// weights w and 1 - w in the AttributeSet (`hilaga_attributes(w)`).

#include <span>
#include <string>
#include <vector>

#include "descry/amrg/node_attribute.hpp"

namespace descry {

/// Relative area of a node's region.
struct RelativeArea {
  std::string name() const { return "area"; }
  std::vector<double> compute(const MrgContext& ctx, const MrgNodeView& v) const {
    double a = 0;
    for (Index d : ctx.finest_descendants(v.resolution, v.index))
      a += ctx.graph().finest().nodes[static_cast<std::size_t>(d)].area;
    return {a};
  }
  double mass(std::span<const double> x) const { return x.empty() ? 0.0 : std::max(0.0, x[0]); }
  double similarity(std::span<const double> x, std::span<const double> y) const {
    return scalar_similarity(x, y);
  }
};

/// Hilaga's mu-length of a node.
struct MuLength {
  std::string name() const { return "mu-length"; }
  std::vector<double> compute(const MrgContext& ctx, const MrgNodeView& v) const {
    double l = 0;
    for (Index d : ctx.finest_descendants(v.resolution, v.index)) {
      const ReebNode& n = ctx.graph().finest().nodes[static_cast<std::size_t>(d)];
      l += std::max(0.0, n.value_max - n.value_min);
    }
    return {l};
  }
  double mass(std::span<const double> x) const { return x.empty() ? 0.0 : std::max(0.0, x[0]); }
  double similarity(std::span<const double> x, std::span<const double> y) const {
    return scalar_similarity(x, y);
  }
};

static_assert(NodeAttribute<RelativeArea>);
static_assert(NodeAttribute<MuLength>);

/// Hilaga's attribute pair: area with weight w, mu-length with 1 - w (times `scale`).
/// \throws InvalidArgument if w is outside [0, 1] or scale < 0.
inline AttributeSet hilaga_attributes(double w = 0.5, double scale = 1.0) {
  if (!(w >= 0 && w <= 1)) throw InvalidArgument("hilaga_attributes: w must lie in [0, 1]");
  if (!(scale >= 0)) throw InvalidArgument("hilaga_attributes: scale must be >= 0");
  AttributeSet s;
  s.add(RelativeArea{}, w * scale);
  s.add(MuLength{}, (1 - w) * scale);
  return s;
}

}  // namespace descry
