// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// The concept every shape descriptor models, so that sequences, similarity matrices, ROC and
/// retrieval work with SHvr, aMRG, SRG, MDS and a user's own descriptor alike.
///
/// | expression                  | meaning |
/// |-----------------------------|---------|
/// | `typename D::Value`         | the extracted descriptor (histogram, graph, point set...) |
/// | `D::name()`                 | short lowercase name used on the command line ("shvr") |
/// | `d.extract(mesh)`           | descriptor of one mesh of type `M` (any TriangleMesh, metres) |
/// | `d.dissimilarity(a, b)`     | >= 0, 0 for identical shapes, symmetric |
/// | `d.write(os, a)`            | versioned binary serialisation of a Value |
/// | `d.read(is)`                | the inverse; throws IoError on a bad or foreign stream |
/// | `d.parameters()`            | a string naming every parameter value (keys caches) |
///
/// `extract` and `dissimilarity` are `const` and safe to call from several threads at once.
/// `Descriptor<D>` checks extraction from an `EigenMesh`; `Descriptor<D, M>` from meshes of type
/// `M`. descry's descriptors extract from any `TriangleMesh` model.
///
/// This concept sits above the descriptors that model it (histogram, amrg, srg, mds do not
/// include it); registry/builtin_descriptors.hpp checks that each of them models it.

#include <concepts>
#include <istream>
#include <ostream>
#include <string>

#include "descry/core/concepts.hpp"
#include "descry/mesh/eigen_mesh.hpp"

namespace descry {

template <class D, class M = EigenMesh>
concept Descriptor = TriangleMesh<M> &&
    requires(const D& d, const M& m, const typename D::Value& a, std::ostream& os, std::istream& is) {
  typename D::Value;
  { D::name() } -> std::convertible_to<std::string>;
  { d.extract(m) } -> std::same_as<typename D::Value>;
  { d.dissimilarity(a, a) } -> std::convertible_to<double>;
  {d.write(os, a)};
  { d.read(is) } -> std::same_as<typename D::Value>;
  { d.parameters() } -> std::convertible_to<std::string>;
};

}  // namespace descry
