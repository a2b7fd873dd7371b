// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `BasicMds<Backend, SetDistance>`: the bending-invariant MDS canonical form (Elad & Kimmel;
/// §2.2 and eq. 7-8 of Huang et al.) as a model of the `Descriptor` concept, over a geodesic
/// backend (any GeodesicBackend) and a point-set distance (any PointSetDistance);
/// `MdsDescriptor` is its run-time choice (GeodesicMethod, MdsDistance) that the CLI uses. The
/// value is the canonical point set (centred, principal axes); the dissimilarity is the
/// Hausdorff (or Chamfer) distance after alignment (8 sign flips, optional ICP). No scale normalisation:
/// within a sequence of one subject the scale is information.

#include <algorithm>
#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <istream>
#include <ostream>
#include <sstream>
#include <string>
#include <typeinfo>
#include <utility>

#include "descry/core/binary_io.hpp"
#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/geodesic/geodesic_backend.hpp"
#include "descry/mds/alignment.hpp"
#include "descry/mds/canonical_form.hpp"
#include "descry/mds/hausdorff.hpp"

namespace descry {

/// Which point-set distance MdsDescriptor uses.
enum class MdsDistance {
  hausdorff,  ///< symmetric Hausdorff, eq. 8
  chamfer,    ///< symmetric mean nearest distance
};

/// The backend policy of BasicMds: `GeodesicMethod` (the stock backends chosen at run time by
/// `form.backend`) or a GeodesicBackend type built on each mesh from `backend` options.
template <class B>
concept GeodesicBackendChoice = std::same_as<B, GeodesicMethod> || GeodesicBackend<B>;

/// The point-set distance policy of BasicMds: `MdsDistance` (chosen at run time) or a
/// PointSetDistance model (HausdorffDistance, ChamferDistance, a user's own).
template <class S>
concept PointSetDistanceChoice = std::same_as<S, MdsDistance> || PointSetDistance<S>;

namespace detail {
/// Options of a backend type; nothing for GeodesicMethod (its options are in `form`).
struct RuntimeBackendOptions {};
template <class B>
struct mds_backend_options {
  using type = typename B::Options;
};
template <>
struct mds_backend_options<GeodesicMethod> {
  using type = RuntimeBackendOptions;
};

template <class B>
std::string mds_backend_name(const CanonicalFormOptions& f) {
  if constexpr (std::same_as<B, GeodesicMethod>)
    return geodesic_method_name(f.backend);
  else if constexpr (requires { B::name(); })
    return std::string(B::name());
  else
    return typeid(B).name();  // distinct per type, so cache keys stay distinct
}

/// f(policy object) for the chosen point-set distance.
template <class S, class F>
decltype(auto) visit_point_set_distance(const S& s, F&& f) {
  if constexpr (std::same_as<S, MdsDistance>) {
    if (s == MdsDistance::chamfer) return std::forward<F>(f)(ChamferDistance{});
    return std::forward<F>(f)(HausdorffDistance{});
  } else {
    return std::forward<F>(f)(s);
  }
}
}  // namespace detail

/// Options of BasicMds.
template <class Backend, class SetDistance>
struct BasicMdsOptions {
  /// Canonical form; by default landmark/full chosen automatically and 1000 farthest-point
  /// samples kept as the descriptor (even coverage, bounded size). `form.backend` and
  /// `form.backend_options` choose the backend only when Backend is GeodesicMethod.
  CanonicalFormOptions form = [] {
    CanonicalFormOptions o;
    o.keep_points = 1000;
    return o;
  }();
  AlignmentOptions alignment = {};
  SetDistance distance = {};
  /// Options of a Backend type (unused for GeodesicMethod).
  typename detail::mds_backend_options<Backend>::type backend = {};
};

/// The MDS canonical form (see the file comment) over a geodesic backend policy and a point-set
/// distance policy. Thread-safe: extract and dissimilarity are const and stateless.
/// \tparam Backend GeodesicMethod (run-time choice) or a GeodesicBackend type constructible from
///         `(mesh, typename Backend::Options)`; its static `name()`, if any, enters parameters()
/// \tparam SetDistance MdsDistance (run-time choice) or a PointSetDistance model
/// \code
/// descry::BasicMds<MyBackend, descry::ChamferDistance> d;
/// double x = d.dissimilarity(d.extract(mesh_a), d.extract(mesh_b));
/// \endcode
template <GeodesicBackendChoice Backend = GeodesicMethod, PointSetDistanceChoice SetDistance = MdsDistance>
class BasicMds {
 public:
  using Options = BasicMdsOptions<Backend, SetDistance>;
  /// The canonical point set, n x 3, metres.
  using Value = PointMatrix;

  BasicMds() = default;
  explicit BasicMds(Options opts) : opts_(std::move(opts)) {}

  static std::string name() { return "mds"; }
  const Options& options() const { return opts_; }

  /// Canonical form of any TriangleMesh (keep_points is clamped to #V). Cost: the backend's
  /// preparation, then as canonical_form.
  /// \throws as canonical_form (InvalidMeshError for a disconnected mesh, ...).
  template <TriangleMesh M>
  Value extract(const M& mesh) const {
    CanonicalFormOptions f = opts_.form;
    f.keep_points = std::min<Index>(f.keep_points, num_vertices(mesh));
    f.principal_axes = true;
    if constexpr (std::same_as<Backend, GeodesicMethod>) {
      return canonical_form(mesh, f).points;
    } else {
      detail::check_canonical_form_input(mesh, f);  // before the backend sees the mesh
      const Backend backend(mesh, opts_.backend);
      return detail::canonical_form_of(backend, num_vertices(mesh), f).points;
    }
  }

  /// Aligned point-set distance (metres), >= 0, symmetric up to the alignment's search (the
  /// principal-axes alignment is symmetric; ICP moves the first argument).
  /// \throws InvalidArgument for empty or non-finite values.
  double dissimilarity(const Value& a, const Value& b) const {
    return detail::visit_point_set_distance(
        opts_.distance, [&](const auto& s) { return aligned_distance(a, b, opts_.alignment, s).distance; });
  }

  /// Binary (core/binary_io.hpp, little-endian): magic "DSCYMDS\0", uint32 version (1), uint64
  /// rows, rows x 3 doubles. \throws IoError if the stream fails.
  void write(std::ostream& os, const Value& v) const {
    BinaryWriter w(os, "mds");
    w.bytes(kMagic, 8);
    w.put<std::uint32_t>(1);
    w.put<std::uint64_t>(static_cast<std::uint64_t>(v.rows()));
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      for (int k = 0; k < 3; ++k) w.put<double>(v(i, k));
    w.finish();
  }

  /// \throws IoError on a foreign, truncated or newer stream, or a non-finite point.
  Value read(std::istream& is) const {
    BinaryReader rd(is, "mds");
    if (!rd.tag(kMagic, 8)) rd.fail("not an MDS descriptor (bad magic)");
    const auto version = rd.get<std::uint32_t>();
    if (version != 1) rd.fail("MDS descriptor version " + std::to_string(version) + " unsupported");
    const auto rows = rd.get<std::uint64_t>();
    if (rows > (std::uint64_t{1} << 31)) rd.fail("implausible row count");
    // Grown as the points arrive, so a forged row count cannot drive the allocation.
    std::vector<double> xyz;
    rd.get_items(xyz, 3 * static_cast<std::size_t>(rows));
    for (double x : xyz)
      if (!std::isfinite(x)) rd.fail("MDS descriptor point is not finite");
    Value v(static_cast<Eigen::Index>(rows), 3);
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      for (int k = 0; k < 3; ++k)
        v(i, k) = xyz[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(k)];
    return v;
  }

  /// Every parameter value, for cache keys.
  std::string parameters() const {
    std::ostringstream s;
    const auto& f = opts_.form;
    s << "mds:backend=" << detail::mds_backend_name<Backend>(f) << ",method="
      << (f.method == MdsMethod::automatic ? "auto"
          : f.method == MdsMethod::full    ? "full"
                                           : "landmark")
      << ",landmarks=" << f.landmarks << ",full_limit=" << f.full_limit << ",points=" << f.keep_points
      << ",alignment="
      << (opts_.alignment.method == AlignmentMethod::none             ? "none"
          : opts_.alignment.method == AlignmentMethod::principal_axes ? "pca8"
                                                                      : "pca8+icp")
      << ",icp_iterations=" << opts_.alignment.icp_iterations
      << ",distance=" << detail::visit_point_set_distance(opts_.distance, [](const auto& d) {
           return std::string(d.name());
         });
    return s.str();
  }

 private:
  static constexpr char kMagic[8] = {'D', 'S', 'C', 'Y', 'M', 'D', 'S', '\0'};

  Options opts_;
};

/// The run-time MDS descriptor of the command line and the registry: backend (`form.backend`)
/// and point-set distance (`distance`) chosen by options.
using MdsDescriptorOptions = BasicMdsOptions<GeodesicMethod, MdsDistance>;
using MdsDescriptor = BasicMds<GeodesicMethod, MdsDistance>;

}  // namespace descry
