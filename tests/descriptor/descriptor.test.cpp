// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/descriptor/descriptor.hpp>
#include <sstream>
#include <string>

#include "support/descriptors.hpp"
#include "support/meshes.hpp"

using namespace descry;

namespace {
// CentroidHeight without read(): cannot be cached or loaded, so not a Descriptor.
struct NoRead {
  using Value = double;
  static std::string name() { return "no-read"; }
  std::string parameters() const { return ""; }
  Value extract(const EigenMesh&) const { return 0; }
  double dissimilarity(Value, Value) const { return 0; }
  void write(std::ostream&, const Value&) const {}
};
// name() a member, not static: a RuntimeDescriptor (any_descriptor.hpp) but not a Descriptor.
struct MemberName : test::CentroidHeight {
  std::string name() const { return "member"; }
};
// extract returning another type than Value.
struct WrongValue : test::CentroidHeight {
  float extract(const EigenMesh&) const { return 0.f; }
};
}  // namespace

TEST_SUITE("descriptor") {
  TEST_CASE("Descriptor: Value, static name, extract, dissimilarity, write, read, parameters") {
    static_assert(Descriptor<test::CentroidHeight>);
    static_assert(!Descriptor<NoRead>);
    static_assert(!Descriptor<MemberName>);
    static_assert(!Descriptor<WrongValue>);
    static_assert(!Descriptor<int>);
    // The test model behaves as the table of the header says.
    const test::CentroidHeight d;
    EigenMesh a = test::tetrahedron(), b = a;
    b.V.col(2).array() += 3;
    CHECK(d.dissimilarity(d.extract(a), d.extract(b)) == doctest::Approx(3));
    CHECK(d.dissimilarity(d.extract(a), d.extract(a)) == 0);
    std::stringstream ss;
    d.write(ss, d.extract(b));
    CHECK(d.read(ss) == d.extract(b));
    CHECK_THROWS_AS(d.read(ss), IoError);  // the stream is exhausted
  }
}
