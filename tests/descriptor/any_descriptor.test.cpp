// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/descriptor/any_descriptor.hpp>
#include <descry/descriptor/extent.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "support/descriptors.hpp"
#include "support/meshes.hpp"

using namespace descry;
using test::CentroidHeight;

namespace {
// A descriptor whose name() is a member (e.g. chosen at run time).
struct Renamed : CentroidHeight {
  std::string label = "renamed";
  std::string name() const { return label; }
};
}  // namespace

TEST_SUITE("descriptor") {
  TEST_CASE("RuntimeDescriptor: every Descriptor, a member name(), and AnyDescriptor itself") {
    static_assert(RuntimeDescriptor<CentroidHeight>);
    static_assert(RuntimeDescriptor<Renamed>);
    static_assert(RuntimeDescriptor<AnyDescriptor>);
    static_assert(!RuntimeDescriptor<int>);
    const AnyDescriptor r(Renamed{});
    CHECK(r.name() == "renamed");
    CHECK(r.parameters() == "v1");
  }

  TEST_CASE("AnyDescriptorValue: empty, typed access, shared copies") {
    const AnyDescriptorValue e;
    CHECK(e.empty());
    CHECK(e.type() == typeid(void));
    CHECK_THROWS_AS(e.get<double>(), InvalidArgument);
    const AnyDescriptorValue v = AnyDescriptorValue::make(2.5);
    CHECK(!v.empty());
    CHECK(v.type() == typeid(double));
    CHECK(v.get<double>() == 2.5);
    CHECK_THROWS_AS(v.get<int>(), InvalidArgument);
    const AnyDescriptorValue w = v;
    CHECK(&w.get<double>() == &v.get<double>());  // immutable and shared, not copied
  }

  TEST_CASE("AnyDescriptor: forwards to the wrapped descriptor; foreign values are refused") {
    std::atomic<int> calls{0};
    const AnyDescriptor d(CentroidHeight{&calls});
    CHECK(d.name() == "centroid-height");
    EigenMesh a = test::tetrahedron(), b = a;
    b.V.col(2).array() += 1.5;
    const AnyDescriptorValue va = d.extract(a), vb = d.extract(b);
    CHECK(calls == 2);
    CHECK(va.get<double>() == CentroidHeight{}.extract(a));
    CHECK(d.dissimilarity(va, vb) == doctest::Approx(1.5));
    std::stringstream ss;
    d.write(ss, vb);
    CHECK(d.read(ss).get<double>() == vb.get<double>());
    CHECK(d.target<CentroidHeight>() != nullptr);
    CHECK(d.target<CentroidHeight>()->calls == &calls);
    CHECK(d.target<ExtentDescriptor>() == nullptr);
    const AnyDescriptor copy = d;
    CHECK(copy.target<CentroidHeight>() == d.target<CentroidHeight>());  // copies share
    const AnyDescriptor x(ExtentDescriptor{});
    CHECK_THROWS_AS(d.dissimilarity(va, x.extract(a)), InvalidArgument);
    CHECK_THROWS_AS(d.write(ss, x.extract(a)), InvalidArgument);
    CHECK_THROWS_AS(d.dissimilarity(va, AnyDescriptorValue{}), InvalidArgument);
  }
}
