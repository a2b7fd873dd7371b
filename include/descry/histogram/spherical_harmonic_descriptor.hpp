// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The rotation-invariant spherical-harmonic descriptor of Kazhdan, Funkhouser and Rusinkiewicz
/// (2003, "Rotation invariant spherical harmonic representation of 3D shape descriptors") as a
/// `Descriptor` (name "sph"):
///  1. the mesh is voxelised (voxel/voxelize.hpp) on a grid whose columns follow `up`, as SHvr;
///  2. the indicator of the occupied voxel centres is centred on their centre of mass and, when
///     `smoothing` > 0, convolved with a Gaussian of that many cells (standard deviation);
///     r_max is metric or fitted to the shape (SphScale);
///  3. the field is read by trilinear interpolation on N_r concentric spheres of radii
///     r_i = (i + 1/2) r_max / N_r, each sampled on the Gauss-Legendre grid of
///     spherical_harmonics.hpp (2 L rings x 4 L azimuths by default);
///  4. each spherical function f_i(theta, phi) = f(c + r_i u(theta, phi)) is expanded in real
///     harmonics up to degree L - 1, and the norms ||f_{i,l}|| = sqrt(sum_m a_{i,lm}^2) of its
///     frequency components are kept: an N_r x L array, invariant under every rotation about the
///     centre (a rotation mixes the a_{i,lm} of one l by an orthogonal matrix);
///  5. two arrays are compared by the L2 distance, the paper's choice.
/// The norms are taken over the unit sphere (dOmega), so every f_i weighs the same whatever its
/// radius, as in the paper; sum_l ||f_{i,l}||^2 <= 4 pi because the field lies in [0, 1].
///
/// Invariance is exact for the continuous shape; voxelisation and sampling make it approximate
/// (tests/histogram/spherical_harmonic_descriptor.test.cpp measures it on CGAL meshes).
///
/// Cost: voxelisation O(N_g^2 + F + crossings); the field O(box) (times 3 (6 sigma + 1) with
/// smoothing, box = the occupied cells' bounding box); sampling O(N_r * rings * azimuths); the
/// transforms O(N_r * rings * L * (azimuths + L)). Memory: 8 * box bytes for the field, plus
/// 8 * N_r * L per value.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <istream>
#include <numbers>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "descry/core/binary_io.hpp"
#include "descry/core/error.hpp"
#include "descry/core/up_axis.hpp"
#include "descry/histogram/spherical_harmonics.hpp"
#include "descry/mesh/check.hpp"
#include "descry/mesh/eigen_mesh.hpp"
#include "descry/voxel/voxelize.hpp"

namespace descry {

/// How SphericalHarmonicDescriptor sizes its spheres.
enum class SphScale {
  metric,      ///< r_max in metres, as given
  max_radius,  ///< r_max = largest distance of an occupied voxel centre from the centre of mass
  mean_radius  ///< r_max = twice the mean distance of the occupied voxel centres
};

inline std::string to_string(SphScale s) {
  return s == SphScale::metric ? "0" : s == SphScale::max_radius ? "1" : "mean";
}

/// Options of SphericalHarmonicDescriptor. Defaults follow the paper: 32 spheres, 16 frequencies
/// (l = 0..15), a 64-cell grid over the bounding cube; r_max = 1.5 m and +Z up as SHvr.
struct SphericalHarmonicDescriptorOptions {
  /// N_r: concentric spheres, 1..1024.
  Index radii = 32;
  /// L: frequencies l = 0..L-1 kept per sphere, 1..128.
  Index bands = 16;
  /// Radius of the outer sphere's shell, metres (> 0); used when scale = SphScale::metric.
  double r_max = 1.5;
  /// Scale normalisation for non-metric data (r_max is then ignored): `max_radius` sets r_max to
  /// the largest distance of an occupied voxel centre from the centre of mass (SHvr's fitted
  /// r_max); `mean_radius` to twice the mean distance of the occupied voxel centres (voxels
  /// beyond it are left out), which one extreme voxel does not move.
  SphScale scale = SphScale::metric;
  /// Grid placement; its `up` is replaced by `up` below. Default 64 cells over the bounding cube.
  VoxelGridOptions grid = default_grid();
  /// Inside test (closed meshes by default; InsideTest::winding for open ones).
  VoxelizeOptions voxelize{};
  /// The grid's column axis and the harmonics' pole (the result does not depend on it beyond
  /// voxelisation effects).
  Vector3 up = default_up();
  /// Standard deviation of the Gaussian smoothing of the indicator, in cells, at most 16. 0 (the
  /// default): none, the field is the trilinear interpolation of the indicator at the cell
  /// centres, already a one-cell tent filter (docs/algorithms.md says why).
  double smoothing = 0.0;
  /// Sphere sampling: Gauss-Legendre rings and azimuths per ring, 0..1024 (0: 2 L and 4 L).
  Index rings = 0, azimuths = 0;

  static VoxelGridOptions default_grid() {
    VoxelGridOptions g;
    g.resolution = 64;
    return g;
  }
};

/// Names of the string settings `apply_sph_setting` understands.
inline std::vector<std::string> sph_setting_names() {
  return {"radii",  "bands", "rmax", "scale",  "grid",  "cell",    "padding",
          "inside", "fill",  "up",   "smooth", "rings", "azimuths"};
}

namespace detail {
inline double sph_number(const std::string& key, const std::string& value) {
  std::istringstream is(value);
  double v = 0;
  if (!(is >> v) || !(is >> std::ws).eof() || !std::isfinite(v))
    throw InvalidArgument("sph: setting " + key + "='" + value + "' is not a finite number");
  return v;
}
inline Index sph_integer(const std::string& key, const std::string& value) {
  const double v = sph_number(key, value);
  if (v != std::floor(v) || std::abs(v) > 1e9)
    throw InvalidArgument("sph: setting " + key + "='" + value + "' is not an integer");
  return static_cast<Index>(v);
}
}  // namespace detail

/// Sets one option from a string (command lines, the descriptor registry): radii=N_r,
/// bands=L, rmax=metres, scale=0|1|mean (metric, largest radius, twice the mean radius), grid=N_g (bounding
/// cube), cell=metres (fixed cell size), padding=cells, inside=closed|winding|automatic,
/// fill=nonzero|even_odd, up=x,y,z, smooth=sigma in cells, rings=N, azimuths=N (0 = automatic). Values are
/// range-checked when the descriptor is built. \throws InvalidArgument for an unknown key (listing the valid
/// ones) or a malformed value.
inline void apply_sph_setting(SphericalHarmonicDescriptorOptions& o, const std::string& key,
                              const std::string& value) {
  using detail::sph_integer;
  using detail::sph_number;
  if (key == "radii") {
    o.radii = sph_integer(key, value);
  } else if (key == "bands") {
    o.bands = sph_integer(key, value);
  } else if (key == "rmax") {
    o.r_max = sph_number(key, value);
  } else if (key == "scale") {
    if (value == "mean")
      o.scale = SphScale::mean_radius;
    else
      o.scale = sph_number(key, value) != 0.0 ? SphScale::max_radius : SphScale::metric;
  } else if (key == "grid") {
    o.grid.placement = GridPlacement::bounding_cube;
    o.grid.resolution = sph_integer(key, value);
  } else if (key == "cell") {
    o.grid.placement = GridPlacement::fixed_cell;
    o.grid.cell_size = sph_number(key, value);
  } else if (key == "padding") {
    o.grid.padding = sph_integer(key, value);
  } else if (key == "inside") {
    if (value == "closed")
      o.voxelize.method = InsideTest::closed;
    else if (value == "winding")
      o.voxelize.method = InsideTest::winding;
    else if (value == "automatic")
      o.voxelize.method = InsideTest::automatic;
    else
      throw InvalidArgument("sph: inside='" + value + "' (choose closed, winding or automatic)");
  } else if (key == "fill") {
    if (value == "nonzero")
      o.voxelize.fill = FillRule::nonzero;
    else if (value == "even_odd")
      o.voxelize.fill = FillRule::even_odd;
    else
      throw InvalidArgument("sph: fill='" + value + "' (choose nonzero or even_odd)");
  } else if (key == "up") {
    std::vector<double> u;
    std::stringstream ss(value);
    std::string tok;
    while (std::getline(ss, tok, ',')) u.push_back(sph_number(key, tok));
    if (u.size() != 3)
      throw InvalidArgument("sph: setting up='" + value + "' needs 3 comma-separated numbers");
    o.up = Vector3(u[0], u[1], u[2]);
  } else if (key == "smooth") {
    o.smoothing = sph_number(key, value);
  } else if (key == "rings") {
    o.rings = sph_integer(key, value);
  } else if (key == "azimuths") {
    o.azimuths = sph_integer(key, value);
  } else {
    std::string names;
    for (const auto& n : sph_setting_names()) names += (names.empty() ? "" : ", ") + n;
    throw InvalidArgument("descriptor 'sph' has no setting '" + key + "' (valid: " + names + ")");
  }
}

/// One extracted spherical-harmonic descriptor.
struct SphericalHarmonicValue {
  /// N_r and L.
  Index radii = 0, bands = 0;
  /// N_o: occupied voxels.
  std::int64_t occupied = 0;
  /// r_max used (metres; fitted unless SphScale::metric).
  double r_max = 0.0;
  /// Centre of mass of the occupied voxel centres, world coordinates (metres).
  Vector3 centre = Vector3::Zero();
  /// ||f_{r_i, l}||, r-major: norms[i * bands + l].
  std::vector<double> norms;
};

namespace detail {

/// The indicator (optionally smoothed) on the occupied cells' bounding box plus a margin, in the
/// grid's index space: value(i, j, k) at cell (i0 + i, j0 + j, k0 + k).
struct SphField {
  std::array<Index, 3> lo{}, n{};
  std::vector<double> v;
  double at(Index i, Index j, Index k) const {
    return v[(static_cast<std::size_t>(k) * static_cast<std::size_t>(n[1]) + static_cast<std::size_t>(j)) *
                 static_cast<std::size_t>(n[0]) +
             static_cast<std::size_t>(i)];
  }
  /// Trilinear interpolation at continuous cell coordinates u (cell centres at integers + lo);
  /// 0 outside the box.
  double sample(double ux, double uy, double uz) const {
    const double x = ux - lo[0], y = uy - lo[1], z = uz - lo[2];
    if (!(x >= 0.0 && y >= 0.0 && z >= 0.0 && x < n[0] - 1 && y < n[1] - 1 && z < n[2] - 1)) return 0.0;
    const auto i = static_cast<Index>(x), j = static_cast<Index>(y), k = static_cast<Index>(z);
    const double fx = x - i, fy = y - j, fz = z - k;
    const std::size_t sx = 1, sy = static_cast<std::size_t>(n[0]), sz = sy * static_cast<std::size_t>(n[1]);
    const double* p = v.data() + static_cast<std::size_t>(k) * sz + static_cast<std::size_t>(j) * sy +
                      static_cast<std::size_t>(i);
    const double c00 = p[0] + fx * (p[sx] - p[0]), c10 = p[sy] + fx * (p[sy + sx] - p[sy]);
    const double c01 = p[sz] + fx * (p[sz + sx] - p[sz]),
                 c11 = p[sz + sy] + fx * (p[sz + sy + sx] - p[sz + sy]);
    const double c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
    return c0 + fz * (c1 - c0);
  }
};

/// One pass of a normalised 1D Gaussian (radius R taps each side) along axis `axis` of f.
inline void sph_blur_axis(SphField& f, const std::vector<double>& kernel, int axis) {
  const Index R = static_cast<Index>(kernel.size()) - 1;
  const std::array<std::size_t, 3> stride{
      1, static_cast<std::size_t>(f.n[0]),
      static_cast<std::size_t>(f.n[0]) * static_cast<std::size_t>(f.n[1])};
  const Index len = f.n[axis];
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  std::vector<double> line(static_cast<std::size_t>(len));
  for (Index q = 0; q < f.n[a2]; ++q)
    for (Index p = 0; p < f.n[a1]; ++p) {
      double* base =
          f.v.data() + static_cast<std::size_t>(p) * stride[a1] + static_cast<std::size_t>(q) * stride[a2];
      const std::size_t st = stride[axis];
      for (Index t = 0; t < len; ++t)
        line[static_cast<std::size_t>(t)] = base[static_cast<std::size_t>(t) * st];
      for (Index t = 0; t < len; ++t) {
        double s = kernel[0] * line[static_cast<std::size_t>(t)];
        for (Index d = 1; d <= R; ++d) {
          if (t - d >= 0) s += kernel[static_cast<std::size_t>(d)] * line[static_cast<std::size_t>(t - d)];
          if (t + d < len) s += kernel[static_cast<std::size_t>(d)] * line[static_cast<std::size_t>(t + d)];
        }
        base[static_cast<std::size_t>(t) * st] = s;
      }
    }
}

/// The field of the voxels: 1 at occupied cell centres, 0 elsewhere, Gaussian-smoothed by sigma
/// cells. The box has a margin of 1 + ceil(3 sigma) cells so the field vanishes on its border.
/// \throws ResourceError if the box would exceed 2^28 cells.
inline SphField sph_field(const VoxelSpans& vox, double sigma) {
  std::array<Index, 3> lo{vox.grid.dims}, hi{-1, -1, -1};
  for (const VoxelSpan& s : vox.spans) {
    lo = {std::min(lo[0], s.x), std::min(lo[1], s.y), std::min(lo[2], s.z_begin)};
    hi = {std::max(hi[0], s.x), std::max(hi[1], s.y), std::max(hi[2], s.z_end - 1)};
  }
  const Index R = sigma > 0.0 ? static_cast<Index>(std::ceil(3.0 * sigma)) : 0, margin = 1 + R;
  SphField f;
  std::int64_t cells = 1;
  for (int a = 0; a < 3; ++a) {
    f.lo[a] = lo[a] - margin;
    f.n[a] = hi[a] - lo[a] + 1 + 2 * margin;
    cells *= f.n[a];
  }
  if (cells > (std::int64_t(1) << 28))
    throw ResourceError("sph: the occupied voxels' box has " + std::to_string(cells) +
                        " cells (limit 2^28); lower the grid resolution");
  f.v.assign(static_cast<std::size_t>(cells), 0.0);
  for (const VoxelSpan& s : vox.spans)
    for (Index k = s.z_begin; k < s.z_end; ++k)
      f.v[(static_cast<std::size_t>(k - f.lo[2]) * static_cast<std::size_t>(f.n[1]) +
           static_cast<std::size_t>(s.y - f.lo[1])) *
              static_cast<std::size_t>(f.n[0]) +
          static_cast<std::size_t>(s.x - f.lo[0])] = 1.0;
  if (R > 0) {
    std::vector<double> kernel(static_cast<std::size_t>(R + 1));
    double total = 0.0;
    for (Index d = 0; d <= R; ++d) {
      kernel[static_cast<std::size_t>(d)] = std::exp(-0.5 * d * d / (sigma * sigma));
      total += (d == 0 ? 1.0 : 2.0) * kernel[static_cast<std::size_t>(d)];
    }
    for (double& w : kernel) w /= total;
    for (int axis = 0; axis < 3; ++axis) sph_blur_axis(f, kernel, axis);
  }
  return f;
}

/// Largest distance (metres) of an occupied voxel centre from c (grid coordinates); the span ends
/// suffice because the distance is convex along a column.
inline double sph_max_radius(const VoxelSpans& vox, const Vector3& c) {
  double r2 = 0.0;
  for (const VoxelSpan& s : vox.spans)
    for (Index k : {s.z_begin, s.z_end - 1})
      r2 = std::max(r2, (vox.grid.centre_in_grid(s.x, s.y, k) - c).squaredNorm());
  return std::sqrt(r2);
}

/// Mean distance (metres) of the occupied voxel centres from c (grid coordinates). O(N_o).
inline double sph_mean_radius(const VoxelSpans& vox, const Vector3& c) {
  double sum = 0.0;
  vox.for_each_voxel(
      [&](Index i, Index j, Index k) { sum += (vox.grid.centre_in_grid(i, j, k) - c).norm(); });
  return sum / double(vox.occupied);
}

}  // namespace detail

/// The spherical-harmonic descriptor (see the file comment). Thread-safe: extract and
/// dissimilarity are const.
class SphericalHarmonicDescriptor {
 public:
  using Value = SphericalHarmonicValue;
  static constexpr std::uint32_t format_version = 1;

  /// \throws InvalidArgument for radii, bands, r_max, smoothing, rings or azimuths outside their
  ///         domains (see SphericalHarmonicDescriptorOptions), checked here once.
  explicit SphericalHarmonicDescriptor(SphericalHarmonicDescriptorOptions o = {})
      : opts_(std::move(o)), sht_(checked(opts_).bands - 1, opts_.rings, opts_.azimuths) {}

  static std::string name() { return "sph"; }
  const SphericalHarmonicDescriptorOptions& options() const { return opts_; }
  /// The sphere sampling and transform in use.
  const SphericalHarmonicTransform& transform() const { return sht_; }

  std::string parameters() const {
    const auto& g = opts_.grid;
    std::ostringstream s;
    s.precision(17);
    s << "sph v" << format_version << " radii=" << opts_.radii << " bands=" << opts_.bands
      << " rmax=" << opts_.r_max << " scale=" << to_string(opts_.scale);
    if (g.placement == GridPlacement::bounding_cube)
      s << " grid=cube:" << g.resolution;
    else
      s << " grid=cell:" << g.cell_size;
    s << " padding=" << g.padding << " inside="
      << (opts_.voxelize.method == InsideTest::closed    ? "closed"
          : opts_.voxelize.method == InsideTest::winding ? "winding"
                                                         : "automatic")
      << " fill=" << (opts_.voxelize.fill == FillRule::nonzero ? "nonzero" : "even_odd")
      << " up=" << opts_.up.x() << "," << opts_.up.y() << "," << opts_.up.z() << " smooth=" << opts_.smoothing
      << " rings=" << sht_.rings() << " azimuths=" << sht_.azimuths();
    return s.str();
  }

  /// The N_r x L norms of a mesh (metres).
  /// \throws InvalidMeshError (empty, NaN, open without inside=winding, no occupied voxel),
  ///         InvalidArgument, ResourceError as make_voxel_grid / voxelize.
  template <TriangleMesh M>
  Value extract(const M& mesh) const {
    check_nonempty(mesh, "sph");
    VoxelGridOptions go = opts_.grid;
    go.up = opts_.up;
    return from_voxels(voxelize(mesh, make_voxel_grid(mesh, go), opts_.voxelize));
  }

  /// The descriptor of voxels already at hand (their grid's frame gives the harmonics' pole).
  /// \throws InvalidMeshError if no voxel is occupied; ResourceError for a huge occupied box.
  Value from_voxels(const VoxelSpans& vox) const {
    if (vox.occupied <= 0)
      throw InvalidMeshError(
          "sph: no voxel centre lies inside the mesh (N_o = 0); raise the grid resolution or "
          "check that the mesh encloses a volume");
    const VoxelGrid& g = vox.grid;
    const Vector3 c = vox.centroid_in_grid();
    Value out;
    out.radii = opts_.radii;
    out.bands = opts_.bands;
    out.occupied = vox.occupied;
    out.centre = g.rotation.transpose() * c;
    out.r_max = opts_.scale == SphScale::metric
                    ? opts_.r_max
                    : std::max(opts_.scale == SphScale::max_radius ? detail::sph_max_radius(vox, c)
                                                                   : 2.0 * detail::sph_mean_radius(vox, c),
                               0.5 * g.cell);
    const detail::SphField field = detail::sph_field(vox, opts_.smoothing);
    out.norms.resize(static_cast<std::size_t>(out.radii) * static_cast<std::size_t>(out.bands));
    std::vector<double> samples(sht_.num_samples());
    std::vector<Vector3> dirs(samples.size());
    for (Index j = 0; j < sht_.rings(); ++j)
      for (Index k = 0; k < sht_.azimuths(); ++k)
        dirs[static_cast<std::size_t>(j * sht_.azimuths() + k)] = sht_.direction(j, k) / g.cell;
    const Vector3 u0 = (c - g.origin) / g.cell - Vector3::Constant(0.5);  // centre in cell-centre units
    for (Index i = 0; i < out.radii; ++i) {
      const double r = (i + 0.5) * out.r_max / out.radii;
      for (std::size_t s = 0; s < samples.size(); ++s) {
        const Vector3 u = u0 + r * dirs[s];
        samples[s] = field.sample(u.x(), u.y(), u.z());
      }
      sht_.band_norms(samples, std::span<double>(out.norms.data() + static_cast<std::size_t>(i) * out.bands,
                                                 static_cast<std::size_t>(out.bands)));
    }
    return out;
  }

  /// L2 distance between the two N_r x L arrays: symmetric, >= 0, 0 for identical values.
  /// \throws InvalidArgument if the values have different N_r or L.
  double dissimilarity(const Value& a, const Value& b) const {
    if (a.radii != b.radii || a.bands != b.bands || a.norms.size() != b.norms.size())
      throw InvalidArgument("sph: descriptors of " + std::to_string(a.radii) + " x " +
                            std::to_string(a.bands) + " and " + std::to_string(b.radii) + " x " +
                            std::to_string(b.bands) + " (radii x bands) cannot be compared");
    double s = 0.0;
    for (std::size_t i = 0; i < a.norms.size(); ++i) {
      const double d = a.norms[i] - b.norms[i];
      s += d * d;
    }
    return std::sqrt(s);
  }

  /// Versioned binary form (core/binary_io.hpp, little-endian): "DSPH", version, N_r, L, N_o,
  /// r_max, centre, norms.
  void write(std::ostream& os, const Value& v) const {
    BinaryWriter w(os, "sph");
    w.bytes("DSPH", 4);
    w.put(format_version);
    w.put(v.radii);
    w.put(v.bands);
    w.put(v.occupied);
    w.put(v.r_max);
    for (int k = 0; k < 3; ++k) w.put(v.centre[k]);
    w.put_items(v.norms.data(), v.norms.size());
  }

  /// \throws IoError on a foreign, truncated, newer or inconsistent stream (sizes out of range,
  ///         non-finite or negative values, a sphere whose band energies exceed 4 pi).
  Value read(std::istream& is) const {
    BinaryReader rd(is, "sph");
    if (!rd.tag("DSPH", 4)) rd.fail("not a spherical-harmonic (sph) descriptor");
    const auto version = rd.get<std::uint32_t>();
    if (version != format_version)
      rd.fail("sph format version " + std::to_string(version) + " (this build reads " +
              std::to_string(format_version) + ")");
    Value v;
    v.radii = rd.get<Index>();
    v.bands = rd.get<Index>();
    if (v.radii < 1 || v.radii > 1024 || v.bands < 1 || v.bands > max_harmonic_degree + 1)
      rd.fail("bad size " + std::to_string(v.radii) + " x " + std::to_string(v.bands) + " (radii x bands)");
    v.occupied = rd.get<std::int64_t>();
    if (v.occupied < 1) rd.fail("bad voxel count");
    v.r_max = rd.get<double>();
    if (!std::isfinite(v.r_max) || !(v.r_max > 0.0)) rd.fail("bad r_max");  // isfinite first: no NaN compare
    for (int k = 0; k < 3; ++k) v.centre[k] = rd.get<double>();
    if (!v.centre.allFinite()) rd.fail("non-finite centre");
    rd.get_items(v.norms, static_cast<std::size_t>(v.radii) * static_cast<std::size_t>(v.bands));
    const double bound = 4.0 * std::numbers::pi * (1.0 + 1e-9);  // Bessel: the field lies in [0, 1]
    for (Index i = 0; i < v.radii; ++i) {
      double e = 0.0;
      for (Index l = 0; l < v.bands; ++l) {
        const double x = v.norms[static_cast<std::size_t>(i * v.bands + l)];
        if (!std::isfinite(x) || !(x >= 0.0)) rd.fail("norm outside [0, inf)");
        e += x * x;
      }
      if (!std::isfinite(e) || !(e <= bound))
        rd.fail("sphere " + std::to_string(i) + " has more energy than a function in [0, 1] can");
    }
    return v;
  }

 private:
  static const SphericalHarmonicDescriptorOptions& checked(const SphericalHarmonicDescriptorOptions& o) {
    if (o.radii < 1 || o.radii > 1024)
      throw InvalidArgument("sph: radii=" + std::to_string(o.radii) + " (need 1..1024)");
    // The transform's tables grow as rings * bands^2: these caps keep one descriptor below
    // ~100 MB, far above the paper's 16 bands on a 64-cell grid (finer bands are voxel noise).
    constexpr Index max_bands = 128, max_samples_per_axis = 1024;
    if (o.bands < 1 || o.bands > max_bands)
      throw InvalidArgument("sph: bands=" + std::to_string(o.bands) + " (need 1.." +
                            std::to_string(max_bands) + ")");
    if (o.rings < 0 || o.rings > max_samples_per_axis || o.azimuths < 0 || o.azimuths > max_samples_per_axis)
      throw InvalidArgument("sph: rings=" + std::to_string(o.rings) + ", azimuths=" +
                            std::to_string(o.azimuths) + " (need 0..1024 each; 0 picks 2 bands and 4 bands)");
    if (!std::isfinite(o.r_max) || !(o.r_max > 0.0))  // isfinite first: no ordered compare of a NaN
      throw InvalidArgument("sph: rmax must be a finite positive number of metres");
    if (!std::isfinite(o.smoothing) || !(o.smoothing >= 0.0 && o.smoothing <= 16.0))
      throw InvalidArgument("sph: smooth (Gaussian sigma in cells) must lie in [0, 16]");
    if (!o.up.allFinite() || o.up.norm() == 0.0)
      throw InvalidArgument("sph: up must be a finite non-zero vector");
    return o;
  }

  SphericalHarmonicDescriptorOptions opts_;
  SphericalHarmonicTransform sht_;
};

}  // namespace descry
