// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `BasicMds<Backend, SetDistance>`: the bending-invariant MDS canonical form (Elad & Kimmel;
/// §2.2 and eq. 7-8 of Huang et al.) as a model of the `Descriptor` concept, over a geodesic
/// backend (any GeodesicBackend) and a point-set distance (any PointSetDistance);
/// `MdsDescriptor` is its run-time choice (GeodesicMethod, MdsDistance) that the CLI uses. The
/// value is the canonical surface (every vertex embedded, centred, principal axes, the mesh's
/// triangles, and 1000 farthest-point samples as query points); the dissimilarity is the Hausdorff
/// (or Chamfer) distance from each surface's samples to the other's triangles after alignment (8
/// sign flips, optional ICP), so two samplings of one surface are 0 apart and a rigidly moved copy
/// of a mesh is at rounding distance. A user policy that models only PointSetDistance compares the
/// samples as point sets. No scale normalisation: within a sequence of one subject the scale is
/// information.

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
#include <type_traits>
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

/// The distance policy of BasicMds: `MdsDistance` (chosen at run time), a SurfaceDistance model
/// (HausdorffDistance, ChamferDistance: points to surfaces) or a PointSetDistance model (a user's
/// own: the samples compared as point sets).
template <class S>
concept PointSetDistanceChoice = std::same_as<S, MdsDistance> || SurfaceDistance<S> || PointSetDistance<S>;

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
  /// The canonical surface (vertices in metres, triangles, samples).
  using Value = CanonicalSurface;

  BasicMds() = default;
  explicit BasicMds(Options opts) : opts_(std::move(opts)) {}

  static std::string name() { return "mds"; }
  const Options& options() const { return opts_; }

  /// Canonical surface of any TriangleMesh (keep_points, the sample count, is clamped to #V).
  /// Cost: the backend's preparation, then as canonical_form, then the BVH (O(F log F)).
  /// \throws as canonical_form (InvalidMeshError for a disconnected mesh, ...).
  template <TriangleMesh M>
  Value extract(const M& mesh) const {
    CanonicalFormOptions f = opts_.form;
    f.keep_points = std::min<Index>(f.keep_points, num_vertices(mesh));
    f.principal_axes = true;
    if constexpr (std::same_as<Backend, GeodesicMethod>) {
      return canonical_surface(mesh, f);
    } else {
      detail::check_canonical_form_input(mesh, f);  // before the backend sees the mesh
      const Backend backend(mesh, opts_.backend);
      return detail::canonical_surface_of(backend, mesh, f);
    }
  }

  /// Aligned distance (metres), >= 0, symmetric up to the alignment's search (the principal-axes
  /// alignment is symmetric; ICP moves the first argument): samples to surfaces
  /// (aligned_surface_distance), or samples to samples for a PointSetDistance-only policy.
  /// Cost: O((n_a + n_b) log F) per alignment candidate (8, or 192 with the coarse search).
  /// \throws InvalidArgument for empty (default-constructed) values.
  double dissimilarity(const Value& a, const Value& b) const {
    if (a.empty() || b.empty()) throw InvalidArgument("mds: empty canonical surface");
    return detail::visit_point_set_distance(opts_.distance, [&](const auto& s) {
      if constexpr (SurfaceDistance<std::decay_t<decltype(s)>>)
        return aligned_surface_distance(a, b, opts_.alignment, s).distance;
      else
        return aligned_distance(a.sample_points(), b.sample_points(), opts_.alignment, s).distance;
    });
  }

  /// Binary (core/binary_io.hpp, little-endian): magic "DSCYMDS\0", uint32 version (2), uint64
  /// #V, #V x 3 doubles, uint64 #F, #F x 3 int32 corners, uint64 #S, #S int32 samples. Version 1
  /// (a bare point set) is refused, never misread. \throws IoError if the stream fails.
  void write(std::ostream& os, const Value& v) const {
    BinaryWriter w(os, "mds");
    w.bytes(kMagic, 8);
    w.put<std::uint32_t>(kVersion);
    const PointMatrix& V = v.vertices();
    w.put<std::uint64_t>(static_cast<std::uint64_t>(V.rows()));
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      for (int k = 0; k < 3; ++k) w.put<double>(V(i, k));
    const FaceMatrix& F = v.triangles();
    w.put<std::uint64_t>(static_cast<std::uint64_t>(F.rows()));
    for (Eigen::Index i = 0; i < F.rows(); ++i)
      for (int k = 0; k < 3; ++k) w.put<std::int32_t>(F(i, k));
    w.put_vector(v.samples());
    w.finish();
  }

  /// \throws IoError on a foreign, truncated, older (version 1) or newer stream, a non-finite
  /// point or an index out of range.
  Value read(std::istream& is) const {
    BinaryReader rd(is, "mds");
    if (!rd.tag(kMagic, 8)) rd.fail("not an MDS descriptor (bad magic)");
    const auto version = rd.get<std::uint32_t>();
    if (version == 1)
      rd.fail(
          "MDS descriptor version 1 (a bare point set, from before the point-to-surface distance) is no "
          "longer read: extract it again (a cache entry of it is recomputed)");
    if (version != kVersion) rd.fail("MDS descriptor version " + std::to_string(version) + " unsupported");
    constexpr std::uint64_t limit = std::uint64_t{1} << 31;
    // Grown as the items arrive, so a forged count cannot drive the allocation.
    std::vector<double> xyz;
    rd.get_items(xyz, 3 * rd.count(limit));
    for (double x : xyz)
      if (!std::isfinite(x)) rd.fail("MDS descriptor point is not finite");
    std::vector<std::int32_t> corners;
    rd.get_items(corners, 3 * rd.count(limit));
    const std::vector<std::int32_t> samples = rd.get_vector<std::int32_t>(limit);
    const auto nv = static_cast<std::int64_t>(xyz.size() / 3);
    for (auto c : corners)
      if (c < 0 || c >= nv) rd.fail("MDS descriptor triangle corner " + std::to_string(c) + " out of range");
    for (auto c : samples)
      if (c < 0 || c >= nv) rd.fail("MDS descriptor sample " + std::to_string(c) + " out of range");
    if (nv == 0 || samples.empty()) rd.fail("MDS descriptor without vertices or samples");
    PointMatrix V(nv, 3);
    for (Eigen::Index i = 0; i < V.rows(); ++i)
      for (int k = 0; k < 3; ++k)
        V(i, k) = xyz[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(k)];
    FaceMatrix F(static_cast<Eigen::Index>(corners.size() / 3), 3);
    for (Eigen::Index i = 0; i < F.rows(); ++i)
      for (int k = 0; k < 3; ++k)
        F(i, k) = corners[3 * static_cast<std::size_t>(i) + static_cast<std::size_t>(k)];
    return Value(std::move(V), std::move(F), std::vector<Index>(samples.begin(), samples.end()));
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
           std::string n = d.name();
           n += SurfaceDistance<std::decay_t<decltype(d)>> ? ",to=surface" : ",to=points";
           return n;
         });
    return s.str();
  }

 private:
  static constexpr char kMagic[8] = {'D', 'S', 'C', 'Y', 'M', 'D', 'S', '\0'};
  static constexpr std::uint32_t kVersion = 2;

  Options opts_;
};

/// The run-time MDS descriptor of the command line and the registry: backend (`form.backend`)
/// and point-set distance (`distance`) chosen by options.
using MdsDescriptorOptions = BasicMdsOptions<GeodesicMethod, MdsDistance>;
using MdsDescriptor = BasicMds<GeodesicMethod, MdsDistance>;

}  // namespace descry
