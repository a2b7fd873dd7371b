// SPDX-License-Identifier: MPL-2.0
#pragma once
// Memory the descriptors will take, estimated from their options before anything is computed, so
// that absurd requests (--bins 400,400,400) are refused by the budget instead of ending in
// std::bad_alloc.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <descry/core/resource_budget.hpp>
#include <descry/histogram/shape_histogram_descriptor.hpp>
#include <string>
#include <utility>
#include <variant>

namespace descry::cli {

/// Bytes of one SHvr value and its extraction: SH (C N doubles), SH* and its integer counts
/// (C N S each), the rotation table's S offset histograms in double and single precision and its
/// 8-bit copy (shape_histogram_descriptor.hpp: 8 C N (2 S + 2) + 4 S N K), with C = n0 n1 coarse
/// cells, N azimuth bins and S fine bins per coarse bin. \throws InvalidArgument for bad bins.
inline std::uint64_t shvr_value_bytes(const ShapeHistogramDescriptorOptions& o) {
  const AnyBinning b = make_binning(o.binning, o.bins, o.r_max);
  const auto [counts, periodic] = std::visit(
      [](const auto& x) {
        return std::pair{x.counts(), x.periodic_dim() == 2};
      },
      b);
  const auto C = static_cast<std::uint64_t>(counts[0]) * static_cast<std::uint64_t>(counts[1]);
  const auto N = static_cast<std::uint64_t>(counts[2]);
  const double az = static_cast<double>(std::max<Index>(1, o.histogram.azimuth_resolution));
  const std::uint64_t S =
      periodic ? static_cast<std::uint64_t>(std::max<long>(1, std::lround(az / static_cast<double>(N)))) : 1;
  return ResourceBudget::product({C, N, 29 * S + 16});
}

}  // namespace descry::cli
