// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cmath>
#include <descry/descriptor/extent.hpp>
#include <descry/descriptor/registry.hpp>
#include <descry/registry/builtin_descriptors.hpp>
#include <descry/sequence/similarity_matrix.hpp>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "support/descriptors.hpp"
#include "support/meshes.hpp"

using namespace descry;
using test::CentroidHeight;

namespace {
// A composed descriptor with extract and dissimilarity only: the scaled centroid height.
struct ScaledHeight {
  using Value = double;
  double scale = 1;
  Value extract(const EigenMesh& m) const { return scale * m.V.col(2).mean(); }
  double dissimilarity(Value a, Value b) const { return std::abs(a - b); }
};
}  // namespace

TEST_SUITE("descriptor") {
  TEST_CASE(
      "DescriptorRegistry: add, contains, sorted names, descriptions, create; unknown names list the valid") {
    DescriptorRegistry reg;
    CHECK(reg.names().empty());
    CHECK_THROWS_WITH_AS(reg.create("x"), "unknown descriptor 'x' (valid: )", InvalidArgument);
    reg.add(
        "zeta", [](const DescriptorSettings&) { return AnyDescriptor(CentroidHeight{}); }, "last");
    reg.add("alpha", [](const DescriptorSettings& s) {
      check_settings("alpha", s, {"k"});
      return AnyDescriptor(CentroidHeight{});
    });
    CHECK(reg.contains("zeta"));
    CHECK(!reg.contains("Zeta"));
    CHECK(reg.names() == std::vector<std::string>{"alpha", "zeta"});
    CHECK(reg.description("zeta") == "last");
    CHECK(reg.description("alpha").empty());
    CHECK(reg.create("alpha", {{"k", "1"}}).name() == "centroid-height");
    CHECK_THROWS_WITH_AS(reg.create("alpha", {{"q", "1"}}),
                         "descriptor 'alpha' has no setting 'q' (valid: k)", InvalidArgument);
    CHECK_THROWS_WITH_AS(reg.create("beta"), "unknown descriptor 'beta' (valid: alpha, zeta)",
                         InvalidArgument);
    reg.add(
        "zeta", [](const DescriptorSettings&) { return AnyDescriptor(CentroidHeight{}); }, "replaced");
    CHECK(reg.description("zeta") == "replaced");
    CHECK(reg.names().size() == 2);
  }

  TEST_CASE("check_settings and setting_number: unknown keys, numbers, integers and ranges named as typed") {
    CHECK_NOTHROW(check_settings("d", {{"a", "1"}}, {"a", "b"}));
    CHECK_THROWS_WITH_AS(check_settings("d", {{"c", "1"}}, {}),
                         "descriptor 'd' has no setting 'c' (valid: none)", InvalidArgument);
    const DescriptorSettings s = {
        {"n", "12"}, {"x", "0.5"}, {"bad", "12abc"}, {"inf", "inf"}, {"half", "2.5"}};
    CHECK(setting_number("d", s, "n", 3) == 12);
    CHECK(setting_number("d", s, "missing", 3) == 3);
    CHECK(setting_number("d", s, "x", 0, {.lo = 0, .hi = 1, .lo_open = true}) == 0.5);
    CHECK_THROWS_WITH_AS(setting_number("d", s, "bad", 0),
                         "descriptor 'd': setting bad='12abc' is not a number", InvalidArgument);
    CHECK_THROWS_WITH_AS(setting_number("d", s, "inf", 0),
                         "descriptor 'd': setting inf='inf' is not a finite number", InvalidArgument);
    CHECK_THROWS_WITH_AS(setting_number("d", s, "half", 0, {.integer = true}),
                         "descriptor 'd': setting half='2.5' is not an integer", InvalidArgument);
    CHECK_THROWS_WITH_AS(setting_number("d", s, "n", 0, {.lo = 0, .hi = 10}),
                         "descriptor 'd': setting n='12' is out of range (must be in [0, 10])",
                         InvalidArgument);
    CHECK_THROWS_WITH_AS(setting_number("d", s, "x", 0, {.lo = 0.5, .lo_open = true}),
                         "descriptor 'd': setting x='0.5' is out of range (must be > 0.5)", InvalidArgument);
    CHECK_THROWS_WITH_AS(setting_number("d", s, "n", 0, {.hi = 4}),
                         "descriptor 'd': setting n='12' is out of range (must be <= 4)", InvalidArgument);
  }

  TEST_CASE("register_descriptor: a composed descriptor by name, settings checked, serialisation derived") {
    DescriptorRegistry reg;
    register_descriptor<ScaledHeight>(
        reg, "scaled", "centroid height times a scale", {"scale"},
        [](const DescriptorSettings& s) { return ScaledHeight{setting_number("scaled", s, "scale", 1.0)}; });
    CHECK(reg.description("scaled") == "centroid height times a scale");
    const AnyDescriptor d = reg.create("scaled", {{"scale", "2"}});
    CHECK(d.name() == "scaled");
    CHECK(d.parameters() == "scaled;scale=2");
    CHECK(reg.create("scaled").parameters() == "scaled");
    EigenMesh a = test::tetrahedron(), b = a;
    b.V.col(2).array() += 1;
    CHECK(d.dissimilarity(d.extract(a), d.extract(b)) == doctest::Approx(2.0));
    std::stringstream ss;
    d.write(ss, d.extract(b));
    CHECK(d.read(ss).get<double>() == d.extract(b).get<double>());
    CHECK_THROWS_AS(reg.create("scaled", {{"scael", "2"}}), InvalidArgument);
    CHECK_THROWS_AS(reg.create("scaled", {{"scale", "two"}}), InvalidArgument);
  }

  // With the built-in descriptors (registry/builtin_descriptors.hpp) and the generic code over them.
  TEST_CASE(
      "the built-in registry plus a user descriptor: type-erased values, unknown names list the valid ones") {
    DescriptorRegistry reg = builtin_descriptors();
    CHECK(reg.contains("extent"));
    reg.add("centroid-height", [](const DescriptorSettings& s) {
      check_settings("centroid-height", s, {});
      return AnyDescriptor(CentroidHeight{});
    });
    const AnyDescriptor d = reg.create("centroid-height");
    CHECK(d.name() == "centroid-height");
    CHECK(d.target<CentroidHeight>() != nullptr);
    CHECK(d.target<ExtentDescriptor>() == nullptr);
    EigenMesh a = test::tetrahedron(), b = a;
    b.V.col(2).array() += 2;
    CHECK(d.dissimilarity(d.extract(a), d.extract(b)) == doctest::Approx(2));
    std::stringstream ss;
    d.write(ss, d.extract(b));
    CHECK(d.dissimilarity(d.read(ss), d.extract(a)) == doctest::Approx(2));
    const AnyDescriptor e = reg.create("extent");
    CHECK_THROWS_AS(d.dissimilarity(d.extract(a), e.extract(a)), InvalidArgument);
    CHECK_THROWS_WITH_AS(reg.create("nope"), doctest::Contains("centroid-height, extent"), InvalidArgument);
    CHECK_THROWS_WITH_AS(reg.create("extent", {{"bins", "3"}}), doctest::Contains("no setting 'bins'"),
                         InvalidArgument);
    // The type-erased descriptor drives the same generic code.
    const std::vector<AnyDescriptorValue> vals = {e.extract(a), e.extract(b)};
    const Eigen::MatrixXd S = self_similarity_matrix(e, std::span<const AnyDescriptorValue>(vals));
    CHECK(S(0, 1) == doctest::Approx(0.0));  // translation invariant
  }
}
