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
/// | `d.extract(mesh)`           | descriptor of one mesh (an EigenMesh, metres) |
/// | `d.dissimilarity(a, b)`     | >= 0, 0 for identical shapes, symmetric |
/// | `d.write(os, a)`            | versioned binary serialisation of a Value |
/// | `d.read(is)`                | the inverse; throws IoError on a bad or foreign stream |
/// | `d.parameters()`            | a string naming every parameter value (keys caches) |
///
/// `extract` and `dissimilarity` are `const` and safe to call from several threads at once.

#include <concepts>
#include <istream>
#include <ostream>
#include <string>

#include "descry/mesh/eigen_mesh.hpp"

namespace descry {

template <class D>
concept Descriptor = requires(const D& d, const EigenMesh& m, const typename D::Value& a, std::ostream& os,
                              std::istream& is) {
  typename D::Value;
  { D::name() } -> std::convertible_to<std::string>;
  { d.extract(m) } -> std::same_as<typename D::Value>;
  { d.dissimilarity(a, a) } -> std::convertible_to<double>;
  { d.write(os, a) };
  { d.read(is) } -> std::same_as<typename D::Value>;
  { d.parameters() } -> std::convertible_to<std::string>;
};

}  // namespace descry
