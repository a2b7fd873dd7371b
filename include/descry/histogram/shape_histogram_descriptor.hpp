// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// SHvr as a `Descriptor` (descriptor/descriptor.hpp): name "shvr", extraction = the shape
/// histogram SH with SH* and the precomputed rotation table, dissimilarity = eq. 6 with the
/// chosen distance. `BasicShapeHistogram<B, D>` takes the binning and the per-bin distance as
/// policies: any `Binning` (binning.hpp) and any `HistogramDistance` (histogram_distance.hpp),
/// a user's own included. `ShapeHistogramDescriptor` is the run-time choice on top of it that
/// command lines and the registry use: `BasicShapeHistogram<AnyBinning, HistogramMetric>`, the
/// binning a variant of the four stock models and the metric an enum, both picked by options.
///
/// Symmetry: eq. 6 compares SH(p) with rotated SH*(q), which is not exactly symmetric in (p, q)
/// (the fine side is re-binned at every sub-bin offset, the coarse side is not).
/// `dissimilarity(a, b)` orders the pair canonically (by N_o, then the coarse histogram) before
/// applying eq. 6, so it is symmetric and equals eq. 6 for one of the two orders; `match(a, b)`
/// is eq. 6 exactly as written (p = a, q = b) and also returns the angle.
///
/// Memory per value: 8 * C * N * (2 S + 2) bytes plus 4 * S * N * (occupied cells) and small parts,
/// 304 KB + at most 72 KB for 5 x 10 x 20 bins at 1 degree (SH, SH*, the 18 offset histograms of
/// the rotation table and their single-precision copy on the occupied cells).

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "descry/core/binary_io.hpp"
#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/histogram/binning.hpp"
#include "descry/histogram/histogram_distance.hpp"
#include "descry/histogram/rotation_distance.hpp"
#include "descry/histogram/shape_histogram.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry {

/// The stock binning models, chosen at run time.
enum class BinningKind { spherical, shell, sector, cylindrical };

inline std::string to_string(BinningKind k) {
  switch (k) {
    case BinningKind::spherical:
      return "spherical";
    case BinningKind::shell:
      return "shell";
    case BinningKind::sector:
      return "sector";
    case BinningKind::cylindrical:
      return "cylindrical";
  }
  return "?";
}

/// "spherical" | "shell" | "sector" | "cylindrical". \throws InvalidArgument naming the choices.
inline BinningKind parse_binning_kind(std::string_view s) {
  if (s == "spherical") return BinningKind::spherical;
  if (s == "shell") return BinningKind::shell;
  if (s == "sector") return BinningKind::sector;
  if (s == "cylindrical") return BinningKind::cylindrical;
  throw InvalidArgument("unknown binning '" + std::string(s) +
                        "' (choose spherical, shell, sector or cylindrical)");
}

using AnyBinning = std::variant<SphericalBinning, ShellBinning, SectorBinning, CylindricalBinning>;

/// The binning of `kind` from three counts and a radius (metres):
/// spherical (N_r, N_theta, N_phi) over r < r_max; shell uses bins[0] shells over r < r_max;
/// sector uses bins[1] x bins[2] cones over r < r_max; cylindrical (N_rho, N_z, N_phi) over
/// rho < r_max and z in [-r_max, r_max) about the centre.
/// \throws InvalidArgument for counts or r_max outside their domain.
inline AnyBinning make_binning(BinningKind kind, std::array<Index, 3> bins = {5, 10, 20},
                               double r_max = 1.5) {
  switch (kind) {
    case BinningKind::shell:
      return ShellBinning(bins[0], r_max);
    case BinningKind::sector:
      return SectorBinning(bins[1], bins[2], r_max);
    case BinningKind::cylindrical:
      return CylindricalBinning(bins[0], bins[1], bins[2], r_max, -r_max, r_max);
    case BinningKind::spherical:
      break;
  }
  return SphericalBinning(bins[0], bins[1], bins[2], r_max);
}

/// Options of ShapeHistogramDescriptor. The defaults are the paper's SHvr: spherical 5 x 10 x 20
/// bins over 1.5 m, 1 degree SH*, N_g = 200 over the bounding cube, +Z up, L1.
struct ShapeHistogramDescriptorOptions {
  BinningKind binning = BinningKind::spherical;
  std::array<Index, 3> bins{5, 10, 20};
  double r_max = 1.5;
  ShapeHistogramOptions histogram{};
  HistogramMetric metric = HistogramMetric::l1;
};

/// Names of the string settings `apply_shvr_setting` understands.
inline std::vector<std::string> shvr_setting_names() {
  return {"metric",  "binning", "bins", "rmax",  "grid", "cell",
          "padding", "inside",  "fill", "scale", "up",   "azimuth"};
}

/// Sets one option from a string (command lines, the descriptor registry):
/// metric=l1|l2|chi2|intersection, binning=spherical|shell|sector|cylindrical, bins=R,T,P,
/// rmax=M (metres), grid=N_g (bounding cube), cell=metres (fixed cell size), padding=cells,
/// inside=closed|winding|automatic, fill=nonzero|even_odd, scale=0|1 (scale-normalised),
/// up=x,y,z, azimuth=fine bins per turn.
/// \throws InvalidArgument for an unknown key (listing the valid ones) or a bad value.
inline void apply_shvr_setting(ShapeHistogramDescriptorOptions& o, const std::string& key,
                               const std::string& value) {
  auto number = [&](const std::string& s) {
    std::istringstream is(s);
    double v = 0;
    if (!(is >> v) || !(is >> std::ws).eof() || !std::isfinite(v))
      throw InvalidArgument("shvr: setting " + key + "='" + value + "' is not a finite number");
    return v;
  };
  auto list = [&](std::size_t n) {
    std::vector<double> out;
    std::stringstream ss(value);
    std::string tok;
    while (std::getline(ss, tok, ',')) out.push_back(number(tok));
    if (out.size() != n)
      throw InvalidArgument("shvr: setting " + key + "='" + value + "' needs " + std::to_string(n) +
                            " comma-separated numbers");
    return out;
  };
  auto integer = [&](double v) {
    if (v != std::floor(v) || std::abs(v) > 1e9)
      throw InvalidArgument("shvr: setting " + key + "='" + value + "' is not an integer");
    return static_cast<Index>(v);
  };
  if (key == "metric") {
    o.metric = parse_histogram_metric(value);
  } else if (key == "binning") {
    o.binning = parse_binning_kind(value);
  } else if (key == "bins") {
    const auto b = list(3);
    o.bins = {integer(b[0]), integer(b[1]), integer(b[2])};
  } else if (key == "rmax") {
    o.r_max = number(value);
  } else if (key == "grid") {
    o.histogram.grid.placement = GridPlacement::bounding_cube;
    o.histogram.grid.resolution = integer(number(value));
  } else if (key == "cell") {
    o.histogram.grid.placement = GridPlacement::fixed_cell;
    o.histogram.grid.cell_size = number(value);
  } else if (key == "padding") {
    o.histogram.grid.padding = integer(number(value));
  } else if (key == "inside") {
    if (value == "closed")
      o.histogram.voxelize.method = InsideTest::closed;
    else if (value == "winding")
      o.histogram.voxelize.method = InsideTest::winding;
    else if (value == "automatic")
      o.histogram.voxelize.method = InsideTest::automatic;
    else
      throw InvalidArgument("shvr: inside='" + value + "' (choose closed, winding or automatic)");
  } else if (key == "fill") {
    if (value == "nonzero")
      o.histogram.voxelize.fill = FillRule::nonzero;
    else if (value == "even_odd")
      o.histogram.voxelize.fill = FillRule::even_odd;
    else
      throw InvalidArgument("shvr: fill='" + value + "' (choose nonzero or even_odd)");
  } else if (key == "scale") {
    o.histogram.scale_normalised = number(value) != 0.0;
  } else if (key == "up") {
    const auto u = list(3);
    o.histogram.up = Vector3(u[0], u[1], u[2]);
  } else if (key == "azimuth") {
    o.histogram.azimuth_resolution = integer(number(value));
  } else {
    std::string names;
    for (const auto& n : shvr_setting_names()) names += (names.empty() ? "" : ", ") + n;
    throw InvalidArgument("descriptor 'shvr' has no setting '" + key + "' (valid: " + names + ")");
  }
}

/// One extracted SHvr: SH, SH*, what they were computed with, and the rotation table.
struct ShapeHistogramValue {
  std::array<Index, 3> counts{};
  Index fine_per_coarse = 1;
  std::int64_t occupied = 0, overflow = 0;
  Vector3 centre = Vector3::Zero();
  /// Binning::describe() of the binning used (after fitting when scale-normalised).
  std::string binning;
  std::vector<double> coarse, fine;
  RotationTable table;
};

namespace detail {

template <class T>
struct is_binning_variant : std::false_type {};
template <Binning... Bs>
struct is_binning_variant<std::variant<Bs...>> : std::true_type {};

/// The "DSHV" stream of every BasicShapeHistogram (see BasicShapeHistogram::write).
inline void write_shape_histogram(std::ostream& os, const ShapeHistogramValue& v,
                                  std::uint32_t format_version) {
  BinaryWriter w(os, "shvr");
  w.bytes("DSHV", 4);
  w.put(format_version);
  for (Index n : v.counts) w.put(n);
  w.put(v.fine_per_coarse);
  w.put(v.occupied);
  w.put(v.overflow);
  for (int k = 0; k < 3; ++k) w.put(v.centre[k]);
  w.put(static_cast<std::uint32_t>(v.binning.size()));
  w.bytes(v.binning.data(), v.binning.size());
  w.put_items(v.coarse.data(), v.coarse.size());
  w.put_items(v.fine.data(), v.fine.size());
}

/// The inverse of write_shape_histogram. \throws IoError on a foreign, truncated, newer or
/// inconsistent stream.
inline ShapeHistogramValue read_shape_histogram(std::istream& is, std::uint32_t format_version) {
  BinaryReader rd(is, "shvr");
  if (!rd.tag("DSHV", 4)) rd.fail("not a shape histogram (shvr) descriptor");
  const auto version = rd.get<std::uint32_t>();
  if (version != format_version)
    rd.fail("shvr format version " + std::to_string(version) + " (this build reads " +
            std::to_string(format_version) + ")");
  ShapeHistogramValue v;
  for (auto& n : v.counts) n = rd.get<Index>();
  v.fine_per_coarse = rd.get<Index>();
  // Each factor is bounded before it multiplies, so the products cannot overflow.
  constexpr std::int64_t max_values = std::int64_t(1) << 26;
  std::int64_t total = 1;
  for (Index n : v.counts) {
    if (n < 1 || n > 100000) rd.fail("bad bin count " + std::to_string(n));
    total *= n;
    if (total > max_values) rd.fail("bad histogram size");
  }
  if (v.fine_per_coarse < 1 || v.fine_per_coarse > max_values / total) rd.fail("bad histogram size");
  v.occupied = rd.get<std::int64_t>();
  v.overflow = rd.get<std::int64_t>();
  if (v.occupied < 1 || v.overflow < 0 || v.overflow > v.occupied) rd.fail("bad voxel counts");
  for (int k = 0; k < 3; ++k) v.centre[k] = rd.get<double>();
  const auto len = rd.get<std::uint32_t>();
  if (len > 4096) rd.fail("bad binning description");
  v.binning.resize(len);
  rd.raw(v.binning.data(), len);
  rd.get_items(v.coarse, static_cast<std::size_t>(total));
  rd.get_items(v.fine, static_cast<std::size_t>(total * v.fine_per_coarse));
  for (double x : v.coarse)
    if (!std::isfinite(x) || !(x >= 0.0 && x <= 1.0)) rd.fail("histogram value outside [0, 1]");
  for (double x : v.fine)
    if (!std::isfinite(x) || !(x >= 0.0 && x <= 1.0)) rd.fail("histogram value outside [0, 1]");
  if (!v.centre.allFinite()) rd.fail("non-finite centre");
  v.table = make_rotation_table(v.coarse, v.fine, v.counts, v.fine_per_coarse);
  return v;
}

}  // namespace detail

/// A binning policy of BasicShapeHistogram: one Binning model, or a `std::variant` of Binning
/// models (a run-time choice such as AnyBinning, visited once per extraction, never per voxel).
template <class B>
concept BinningChoice = Binning<B> || detail::is_binning_variant<B>::value;

/// Calls f(model) with the chosen Binning model of a BinningChoice; returns what f returns.
template <Binning B, class F>
decltype(auto) visit_binning(const B& b, F&& f) {
  return std::forward<F>(f)(b);
}
template <Binning... Bs, class F>
decltype(auto) visit_binning(const std::variant<Bs...>& b, F&& f) {
  return std::visit(std::forward<F>(f), b);
}

/// A distance policy of BasicShapeHistogram: one HistogramDistance model, or `HistogramMetric`
/// (the four stock distances chosen at run time, visited once per comparison).
template <class D>
concept HistogramDistanceChoice = HistogramDistance<D> || std::same_as<D, HistogramMetric>;

/// Calls f(model) with the chosen HistogramDistance model of a HistogramDistanceChoice.
template <HistogramDistance D, class F>
decltype(auto) visit_distance(const D& d, F&& f) {
  return std::forward<F>(f)(d);
}
template <class F>
decltype(auto) visit_distance(HistogramMetric m, F&& f) {
  return visit_metric(m, std::forward<F>(f));
}

/// SHvr over a binning policy and a distance policy (see the file comment).
/// \tparam B a BinningChoice: a Binning model (e.g. SphericalBinning, or a user's own) or a
///           variant of them (AnyBinning)
/// \tparam D a HistogramDistanceChoice: a HistogramDistance model (L1Distance, a user's own) or
///           HistogramMetric
/// `extract` and `dissimilarity` are const and stateless, so thread-safe.
/// \code
/// descry::BasicShapeHistogram<MyBinning, descry::L2Distance> d(MyBinning{8});
/// double x = d.dissimilarity(d.extract(mesh_a), d.extract(mesh_b));
/// \endcode
template <BinningChoice B, HistogramDistanceChoice D = L1Distance>
class BasicShapeHistogram {
 public:
  using Value = ShapeHistogramValue;
  using BinningPolicy = B;
  using DistancePolicy = D;
  static constexpr std::uint32_t format_version = 1;

  /// \param binning the coarse binning (SH* uses it with_azimuth_bins), metres
  /// \param distance the per-bin distance of eq. 6
  /// \param histogram voxel grid, inside test, up axis, scale normalisation, SH* resolution
  explicit BasicShapeHistogram(B binning, D distance = {}, ShapeHistogramOptions histogram = {})
      : binning_(std::move(binning)), distance_(std::move(distance)), histogram_(std::move(histogram)) {}
  BasicShapeHistogram() requires std::default_initializable<B> : BasicShapeHistogram(B{}) {}

  static std::string name() { return "shvr"; }
  const B& binning() const { return binning_; }
  const D& distance() const { return distance_; }
  const ShapeHistogramOptions& histogram_options() const { return histogram_; }

  /// "shvr v1 binning=<Binning::describe()> grid=... metric=<HistogramDistance::name()>".
  std::string parameters() const {
    const auto& h = histogram_;
    std::ostringstream s;
    s.precision(17);
    s << "shvr v" << format_version
      << " binning=" << visit_binning(binning_, [](const auto& b) { return std::string(b.describe()); });
    if (h.grid.placement == GridPlacement::bounding_cube)
      s << " grid=cube:" << h.grid.resolution;
    else
      s << " grid=cell:" << h.grid.cell_size;
    s << " padding=" << h.grid.padding << " inside="
      << (h.voxelize.method == InsideTest::closed    ? "closed"
          : h.voxelize.method == InsideTest::winding ? "winding"
                                                     : "automatic")
      << " fill=" << (h.voxelize.fill == FillRule::nonzero ? "nonzero" : "even_odd") << " up=" << h.up.x()
      << "," << h.up.y() << "," << h.up.z() << " scale=" << (h.scale_normalised ? 1 : 0)
      << " azimuth=" << h.azimuth_resolution
      << " metric=" << visit_distance(distance_, [](const auto& d) { return std::string(d.name()); });
    return s.str();
  }

  /// SH, SH* and the rotation table of any TriangleMesh (metres; voxelised in place, no copy).
  /// Cost: as shape_histogram plus the rotation table.
  /// \throws InvalidMeshError (empty, NaN, open without inside=winding, no occupied voxel),
  ///         InvalidArgument, ResourceError as shape_histogram.
  template <TriangleMesh M>
  Value extract(const M& mesh) const {
    return visit_binning(binning_,
                         [&](const auto& b) { return make_value(shape_histogram(mesh, b, histogram_)); });
  }

  /// A Value from a shape histogram computed elsewhere (e.g. from voxels already at hand).
  template <Binning Bn>
  static Value make_value(const ShapeHistogram<Bn>& h) {
    Value v;
    v.counts = h.counts;
    v.fine_per_coarse = h.fine_per_coarse;
    v.occupied = h.occupied;
    v.overflow = h.overflow;
    v.centre = h.centre;
    v.binning = h.binning.describe();
    v.coarse = h.coarse;
    v.fine = h.fine;
    v.table = make_rotation_table(v.coarse, v.fine, v.counts, v.fine_per_coarse);
    return v;
  }

  /// Eq. 6 as written: min over rotations of q = b of the distance between SH(a) and B(SH*(b)).
  /// \throws InvalidArgument if the values have different bin layouts.
  RotationMatch match(const Value& a, const Value& b) const {
    return visit_distance(distance_, [&](const auto& d) { return rotation_distance(a.table, b.table, d); });
  }
  /// Symmetric eq. 6 (canonical order, see the file comment). >= 0, 0 for identical values.
  double dissimilarity(const Value& a, const Value& b) const {
    return canonical_less(b, a) ? match(b, a).distance : match(a, b).distance;
  }
  /// Rotation-invariant lower bound of both match(a, b) and match(b, a) (k-NN pruning),
  /// O(N_r N_theta); for distances that state their merge factor (MergeBoundedDistance).
  double lower_bound(const Value& a, const Value& b) const
      requires(MergeBoundedDistance<D> || std::same_as<D, HistogramMetric>) {
    return visit_distance(distance_,
                          [&](const auto& d) { return rotation_lower_bound(a.table, b.table, d); });
  }

  /// Versioned binary form (core/binary_io.hpp, little-endian): "DSHV", version, layout, N_o,
  /// overflow, centre, binning description, SH, SH*. The rotation table is rebuilt on read.
  void write(std::ostream& os, const Value& v) const { detail::write_shape_histogram(os, v, format_version); }
  /// \throws IoError on a foreign, truncated, newer or inconsistent stream.
  Value read(std::istream& is) const { return detail::read_shape_histogram(is, format_version); }

 private:
  static bool canonical_less(const Value& a, const Value& b) {
    if (a.occupied != b.occupied) return a.occupied < b.occupied;
    return a.coarse < b.coarse;
  }

  B binning_;
  D distance_;
  ShapeHistogramOptions histogram_;
};

/// The run-time SHvr of the command line and the registry: binning and metric chosen by
/// ShapeHistogramDescriptorOptions (and `--set` keys), built on BasicShapeHistogram.
class ShapeHistogramDescriptor : public BasicShapeHistogram<AnyBinning, HistogramMetric> {
 public:
  /// \throws InvalidArgument for bins or r_max outside their domain (checked here, once).
  explicit ShapeHistogramDescriptor(ShapeHistogramDescriptorOptions o = {})
      : BasicShapeHistogram(make_binning(o.binning, o.bins, o.r_max), o.metric, o.histogram),
        opts_(std::move(o)) {}

  const ShapeHistogramDescriptorOptions& options() const { return opts_; }

 private:
  ShapeHistogramDescriptorOptions opts_;
};

}  // namespace descry
