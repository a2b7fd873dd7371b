// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The volumetric shape histogram SH(M) of Huang et al. (§2.1, eq. 1-4), with its
/// high-resolution azimuth version SH*(M) (eq. 6):
///  1. occupied voxels of M on an N_g^3 grid (voxelize.hpp); the grid's columns follow `up`;
///  2. centre of mass of the occupied voxel centres, and the binning's coordinates about it in
///     the vertical frame of `up`;
///  3. H(S): occupied voxel centres counted per bin; points outside every bin are counted in
///     `overflow` (never silently dropped);
///  4. SH(M) = H / N_o, N_o the number of occupied voxels (overflow included in N_o, so the bins
///     sum to 1 - overflow / N_o).
/// SH* is built with `azimuth_resolution` (360: 1 degree) azimuth bins, a whole multiple of the
/// coarse count; SH is obtained from it by summing each group of consecutive fine azimuth bins, so
/// the two are consistent by construction.
///
/// Cost: voxelisation O(N_g^2 + F + crossings), then O(#spans * (n0 + n1)) for a ColumnBinning
/// whose vertical axis is the grid's column axis (empty space is never touched, nor is every
/// occupied voxel: a span is binned analytically), else O(N_o) bin_of calls.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/up_axis.hpp"
#include "descry/histogram/binning.hpp"
#include "descry/voxel/voxelize.hpp"

namespace descry {

/// Options of shape_histogram.
struct ShapeHistogramOptions {
  /// Grid placement (default: 200 cells over the bounding cube). Its `up` is replaced by `up` below.
  VoxelGridOptions grid{};
  /// Inside test (default: closed mesh required; InsideTest::winding for open meshes).
  VoxelizeOptions voxelize{};
  /// The vertical axis (eq. 1): the binning's z axis, the axis of the rotation search.
  Vector3 up = default_up();
  /// Scale normalisation for non-metric data: fit the binning to the shape (Binning::fitted), e.g.
  /// r_max = the largest radius of an occupied voxel centre, instead of the metric r_max.
  bool scale_normalised = false;
  /// Azimuth bins of SH* per full turn (360 = 1 degree, eq. 6), rounded to the nearest whole
  /// multiple of the coarse azimuth count (at least one fine bin per coarse bin).
  Index azimuth_resolution = 360;
};

/// SH(M) and SH*(M) of one mesh for a binning B.
template <Binning B>
struct ShapeHistogram {
  /// The coarse binning used (after fitting when scale-normalised).
  B binning;
  /// Coarse bin counts (n0, n1, n2); SH* has (n0, n1, n2 * fine_per_coarse).
  std::array<Index, 3> counts{};
  /// Fine azimuth bins per coarse azimuth bin (1 when the binning has no azimuth).
  Index fine_per_coarse = 1;
  /// N_o: occupied voxels, and how many of them fell outside every bin.
  std::int64_t occupied = 0, overflow = 0;
  /// Centre of mass of the occupied voxel centres, world coordinates (metres).
  Vector3 centre = Vector3::Zero();
  /// The vertical axis used (unit).
  Vector3 up = default_up();
  /// Extent of the occupied voxel centres about the centre (vertical frame, metres).
  ShapeExtent extent{};
  /// SH(M) = H / N_o, flattened r-major: (l0 * n1 + l1) * n2 + l2.
  std::vector<double> coarse{};
  /// SH*(M), same layout with n2 * fine_per_coarse azimuth bins.
  std::vector<double> fine{};
  /// Grid cell size used (metres).
  double cell = 0.0;

  Index fine_azimuth_bins() const { return counts[2] * fine_per_coarse; }
  /// Sum of the coarse bins, 1 - overflow / N_o.
  double mass() const { return 1.0 - double(overflow) / double(occupied); }
};

/// Shape histogram of voxels already computed (for example to bin one voxelisation several ways).
/// Uses the column fast path when `binning` is a ColumnBinning and the grid's columns run along
/// `opts.up`; otherwise bins every voxel centre.
/// \throws InvalidMeshError if there is no occupied voxel; InvalidArgument for a bad `up` or
///         azimuth_resolution < 1.
template <Binning B>
ShapeHistogram<B> shape_histogram(const VoxelSpans& vox, const B& binning,
                                  const ShapeHistogramOptions& opts = {}) {
  if (vox.occupied <= 0)
    throw InvalidMeshError(
        "shape_histogram: no voxel centre lies inside the mesh (N_o = 0); raise the grid "
        "resolution or check that the mesh encloses a volume");
  if (opts.azimuth_resolution < 1) throw InvalidArgument("shape_histogram: azimuth_resolution must be >= 1");
  const VerticalFrame fr = make_vertical_frame(opts.up);
  const VoxelGrid& g = vox.grid;
  const double h = g.cell;

  const Vector3 c_grid = vox.centroid_in_grid();  // exact integer sums, see VoxelSpans

  ShapeHistogram<B> out{binning};
  out.occupied = vox.occupied;
  out.centre = g.rotation.transpose() * c_grid;
  out.up = fr.up;
  out.cell = h;

  Eigen::Matrix3d F;  // world -> vertical frame
  F.row(0) = fr.e1.transpose();
  F.row(1) = fr.e2.transpose();
  F.row(2) = fr.up.transpose();
  const bool aligned = (F - g.rotation).cwiseAbs().maxCoeff() < 1e-12;
  const Eigen::Matrix3d G2F = F * g.rotation.transpose();  // grid -> frame

  // Extent (needed for scale normalisation; cheap: both ends of every span).
  {
    ShapeExtent e;
    e.z_min = infinity;
    e.z_max = -infinity;
    for (const VoxelSpan& s : vox.spans)
      for (Index k : {s.z_begin, s.z_end - 1}) {
        const Vector3 p = G2F * (g.centre_in_grid(s.x, s.y, k) - c_grid);
        const double rho = std::sqrt(p.x() * p.x() + p.y() * p.y());
        e.rho_max = std::max(e.rho_max, rho);
        e.r_max = std::max(e.r_max, p.norm());
        e.z_min = std::min(e.z_min, p.z());
        e.z_max = std::max(e.z_max, p.z());
      }
    if (!aligned) {  // a rotated grid: the ends of a span are not the vertical extremes
      e = ShapeExtent{};
      e.z_min = infinity;
      e.z_max = -infinity;
      vox.for_each_voxel([&](Index i, Index j, Index k) {
        const Vector3 p = G2F * (g.centre_in_grid(i, j, k) - c_grid);
        e.rho_max = std::max(e.rho_max, std::sqrt(p.x() * p.x() + p.y() * p.y()));
        e.r_max = std::max(e.r_max, p.norm());
        e.z_min = std::min(e.z_min, p.z());
        e.z_max = std::max(e.z_max, p.z());
      });
    }
    out.extent = e;
  }
  if (opts.scale_normalised) out.binning = binning.fitted(out.extent);
  out.counts = out.binning.counts();
  const bool periodic = out.binning.periodic_dim() == 2;
  if (!periodic && out.binning.periodic_dim() != -1)
    throw InvalidArgument("shape_histogram: a binning's periodic dimension must be 2 (the last) or -1");
  const Index n2 = out.counts[2];
  out.fine_per_coarse =
      periodic
          ? std::max<Index>(1, static_cast<Index>(std::lround(double(opts.azimuth_resolution) / double(n2))))
          : 1;
  const Index nf2 = n2 * out.fine_per_coarse;
  const B fine_binning = periodic ? out.binning.with_azimuth_bins(nf2) : out.binning;
  const std::size_t cells = static_cast<std::size_t>(out.counts[0]) * out.counts[1];

  std::vector<std::int64_t> H(cells * static_cast<std::size_t>(nf2), 0);
  std::int64_t overflow = 0;
  auto add = [&](Index bin, Index count) {
    if (bin < 0)
      overflow += count;
    else
      H[static_cast<std::size_t>(bin)] += count;
  };
  if constexpr (ColumnBinning<B>) {
    if (aligned) {
      for (const VoxelSpan& s : vox.spans) {
        const Vector3 p = g.centre_in_grid(s.x, s.y, s.z_begin) - c_grid;
        fine_binning.for_each_column_segment(p.x(), p.y(), p.z(), h, s.size(), add);
      }
    }
  }
  if (!(ColumnBinning<B> && aligned)) {
    vox.for_each_voxel([&](Index i, Index j, Index k) {
      add(fine_binning.bin_of(G2F * (g.centre_in_grid(i, j, k) - c_grid)), 1);
    });
  }
  out.overflow = overflow;

  const double inv = 1.0 / double(vox.occupied);
  out.fine.resize(H.size());
  for (std::size_t b = 0; b < H.size(); ++b) out.fine[b] = double(H[b]) * inv;
  // Coarse bins summed from the normalised fine bins in increasing order, the way the rotation
  // table re-bins SH* at offset 0: SH(M) then equals B(SH*(M), 0) bit for bit, so a histogram is
  // at distance exactly 0 from itself.
  out.coarse.assign(cells * static_cast<std::size_t>(n2), 0.0);
  for (std::size_t c = 0; c < cells; ++c)
    for (Index l = 0; l < n2; ++l) {
      double sum = 0.0;
      for (Index t = 0; t < out.fine_per_coarse; ++t) sum += out.fine[c * nf2 + l * out.fine_per_coarse + t];
      out.coarse[c * n2 + l] = sum;
    }
  return out;
}

/// SH(M) and SH*(M) of a mesh: voxelises on a grid whose columns follow `opts.up`, then bins.
/// \param mesh a closed TriangleMesh (or any mesh with opts.voxelize.method = InsideTest::winding)
/// \param binning e.g. SphericalBinning{} for the paper's 5 x 10 x 20 bins over 1.5 m
/// \throws InvalidMeshError (empty, NaN, open without the winding option, no occupied voxel),
///         InvalidArgument, ResourceError as make_voxel_grid / voxelize.
template <TriangleMesh M, Binning B>
ShapeHistogram<B> shape_histogram(const M& mesh, const B& binning, const ShapeHistogramOptions& opts = {}) {
  VoxelGridOptions go = opts.grid;
  go.up = opts.up;
  check_nonempty(mesh, "shape_histogram");
  const VoxelGrid grid = make_voxel_grid(mesh, go);
  return shape_histogram(voxelize(mesh, grid, opts.voxelize), binning, opts);
}

}  // namespace descry
