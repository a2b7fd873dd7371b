// SPDX-License-Identifier: MPL-2.0
#pragma once
// A minimal Descriptor for the tests of generic code (sequences, matrices, caches, registry):
// the height of the vertex centroid, with a counter of its extractions.

#include <atomic>
#include <cmath>
#include <descry/core/error.hpp>
#include <descry/descriptor/descriptor.hpp>
#include <descry/mesh/eigen_mesh.hpp>
#include <istream>
#include <ostream>
#include <string>

namespace descry::test {

struct CentroidHeight {
  using Value = double;
  std::atomic<int>* calls = nullptr;
  static std::string name() { return "centroid-height"; }
  std::string parameters() const { return "v1"; }
  Value extract(const EigenMesh& m) const {
    if (calls) ++*calls;
    return m.V.col(2).mean();
  }
  double dissimilarity(Value a, Value b) const { return std::abs(a - b); }
  void write(std::ostream& os, const Value& a) const {
    os.write(reinterpret_cast<const char*>(&a), sizeof a);
  }
  Value read(std::istream& is) const {
    Value a;
    if (!is.read(reinterpret_cast<char*>(&a), sizeof a)) throw IoError("<stream>", "", "short");
    return a;
  }
};
static_assert(Descriptor<CentroidHeight>);

}  // namespace descry::test
