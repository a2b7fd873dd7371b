// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Run-time choice of a geodesic backend by name, for the command line and for descriptors whose
/// backend is a parameter.
///
/// Two ways, pick by need:
/// - `visit_backend(method, mesh, f)` builds the concrete backend and calls the generic callable
///   `f(backend)` with it: no virtual calls, full access to the concrete type (workspaces, the
///   Dijkstra tree). Prefer it in hot code.
/// - `AnyGeodesicBackend` is a type-erased backend that itself models `GeodesicBackend`, for
///   storing "some backend" in a member or passing it across an ABI boundary.
///
/// \code
/// auto method = descry::parse_geodesic_method("fmm");
/// double far = descry::visit_backend(method, mesh, [&](const auto& b) {
///   return b.distance(sources).maxCoeff();
/// });
/// descry::AnyGeodesicBackend any(mesh, {.method = method});
/// \endcode

#include <array>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "descry/core/concepts.hpp"
#include "descry/core/error.hpp"
#include "descry/core/types.hpp"
#include "descry/geodesic/dijkstra.hpp"
#include "descry/geodesic/fast_marching.hpp"
#include "descry/geodesic/geodesic_backend.hpp"
#include "descry/geodesic/heat_method.hpp"

namespace descry {

/// The geodesic backends selectable at run time.
enum class GeodesicMethod {
  dijkstra,  ///< DijkstraGeodesics: exact edge-graph distances (metrication bias), fastest
  heat,      ///< HeatMethod: Crane et al., two sparse solves per source after one factorisation
  fmm,       ///< FastMarchingGeodesics: first-order accurate surface distances
};

/// The command-line name of a method: "dijkstra", "heat" or "fmm".
inline const char* geodesic_method_name(GeodesicMethod m) {
  switch (m) {
    case GeodesicMethod::dijkstra:
      return "dijkstra";
    case GeodesicMethod::heat:
      return "heat";
    case GeodesicMethod::fmm:
      return "fmm";
  }
  return "?";
}

/// All valid names, in enum order, e.g. for a CLI check list.
inline constexpr std::array<const char*, 3> geodesic_method_names{"dijkstra", "heat", "fmm"};

/// Parses a method name (exact, lowercase).
/// \throws InvalidArgument for an unknown name, listing the valid ones.
inline GeodesicMethod parse_geodesic_method(std::string_view name) {
  if (name == "dijkstra") return GeodesicMethod::dijkstra;
  if (name == "heat") return GeodesicMethod::heat;
  if (name == "fmm") return GeodesicMethod::fmm;
  throw InvalidArgument("unknown geodesic backend '" + std::string(name) + "' (valid: dijkstra, heat, fmm)");
}

/// Options of every selectable backend; only the chosen method's are used.
struct GeodesicBackendOptions {
  GeodesicMethod method = GeodesicMethod::dijkstra;
  DijkstraOptions dijkstra = {};
  FastMarchingOptions fmm = {};
  HeatMethodOptions heat = {};
};

namespace detail {
[[noreturn]] inline void bad_geodesic_method(GeodesicMethod m) {
  throw InvalidArgument("unknown GeodesicMethod value " + std::to_string(static_cast<int>(m)));
}
}  // namespace detail

/// Builds the backend `method` for `mesh` and returns `f(backend)`.
/// \tparam F a callable accepting `const B&` for every backend type B (a generic lambda).
/// \throws whatever the backend's constructor throws (InvalidMeshError, ...) or `f` throws.
template <TriangleMesh M, class F>
decltype(auto) visit_backend(GeodesicMethod method, const M& mesh, F&& f,
                             const GeodesicBackendOptions& opts = {}) {
  switch (method) {
    case GeodesicMethod::dijkstra: {
      const DijkstraGeodesics b(mesh, opts.dijkstra);
      return std::forward<F>(f)(b);
    }
    case GeodesicMethod::fmm: {
      const FastMarchingGeodesics b(mesh, opts.fmm);
      return std::forward<F>(f)(b);
    }
    case GeodesicMethod::heat: {
      const HeatMethod b(mesh, opts.heat);
      return std::forward<F>(f)(b);
    }
  }
  detail::bad_geodesic_method(method);
}

/// A type-erased geodesic backend chosen at run time; models `GeodesicBackend` itself.
/// Copyable (copies share the prepared, immutable backend); `distance` is thread-safe.
class AnyGeodesicBackend {
 public:
  using Options = GeodesicBackendOptions;

  /// Prepares backend `opts.method` for `mesh`.
  /// \throws whatever the chosen backend's constructor throws.
  template <TriangleMesh M>
  explicit AnyGeodesicBackend(const M& mesh, const Options& opts = {}) : method_(opts.method) {
    switch (opts.method) {
      case GeodesicMethod::dijkstra:
        impl_ = std::make_shared<Model<DijkstraGeodesics>>(mesh, opts.dijkstra);
        return;
      case GeodesicMethod::fmm:
        impl_ = std::make_shared<Model<FastMarchingGeodesics>>(mesh, opts.fmm);
        return;
      case GeodesicMethod::heat:
        impl_ = std::make_shared<Model<HeatMethod>>(mesh, opts.heat);
        return;
    }
    detail::bad_geodesic_method(opts.method);
  }

  GeodesicMethod method() const { return method_; }
  const char* name() const { return geodesic_method_name(method_); }
  Index num_vertices() const { return impl_->num_vertices(); }
  /// See GeodesicBackend: metres, +inf where unreachable. \throws InvalidArgument for bad sources.
  VertexField distance(std::span<const Index> sources) const { return impl_->distance(sources, infinity); }
  VertexField distance(std::span<const Index> sources, double radius) const {
    return impl_->distance(sources, radius);
  }

 private:
  struct Concept {
    virtual ~Concept() = default;
    virtual Index num_vertices() const = 0;
    virtual VertexField distance(std::span<const Index> sources, double radius) const = 0;
  };
  template <class B>
  struct Model final : Concept {
    template <class M, class O>
    Model(const M& mesh, const O& o) : b(mesh, o) {}
    Index num_vertices() const override { return backend_num_vertices(b); }
    VertexField distance(std::span<const Index> s, double r) const override { return b.distance(s, r); }
    B b;
  };

  GeodesicMethod method_;
  std::shared_ptr<const Concept> impl_;
};

static_assert(GeodesicBackend<AnyGeodesicBackend>);

}  // namespace descry
