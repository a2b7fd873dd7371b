// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/core/up_axis.hpp>
#include <limits>

#include "support/fpe.hpp"

namespace {
void check_frame(const descry::VerticalFrame& fr, const descry::Vector3& up) {
  CHECK((fr.up - up.normalized()).norm() < 1e-14);
  CHECK(std::abs(fr.e1.norm() - 1) < 1e-14);
  CHECK(std::abs(fr.e2.norm() - 1) < 1e-14);
  CHECK(std::abs(fr.e1.dot(fr.up)) < 1e-14);
  CHECK(std::abs(fr.e1.dot(fr.e2)) < 1e-14);
  CHECK((fr.e1.cross(fr.e2) - fr.up).norm() < 1e-14);  // right-handed
}
}  // namespace

TEST_SUITE("core") {
  TEST_CASE("vertical frame: +Z gives (X, Y, Z); any up gives a right-handed orthonormal frame") {
    using namespace descry;
    CHECK(default_up() == Vector3::UnitZ());
    const auto z = make_vertical_frame(Vector3(0, 0, 2));
    CHECK(z.e1 == Vector3::UnitX());
    CHECK(z.e2 == Vector3::UnitY());
    CHECK(z.up == Vector3::UnitZ());
    // +Y up: the least aligned world axis is X (first of the ties X, Z), so e1 = X, e2 = Y x X = -Z.
    const auto y = make_vertical_frame(Vector3::UnitY());
    CHECK(y.e1 == Vector3::UnitX());
    CHECK(y.e2 == -Vector3::UnitZ());
    for (const Vector3& up : {Vector3(1, 2, 3), Vector3(-1, 0, 0), Vector3(0.3, -0.9, 0.1)})
      check_frame(make_vertical_frame(up), up);
  }

  TEST_CASE("vertical frame: a zero or non-finite axis is an InvalidArgument") {
    using namespace descry;
    const test::UntrappedFpe untrapped;  // infinities on purpose (support/fpe.hpp)
    CHECK_THROWS_AS(make_vertical_frame(Vector3::Zero()), InvalidArgument);
    CHECK_THROWS_AS(make_vertical_frame(Vector3(0, 0, std::numeric_limits<double>::infinity())),
                    InvalidArgument);
    CHECK_THROWS_AS(make_vertical_frame(Vector3(0, std::numeric_limits<double>::quiet_NaN(), 1)),
                    InvalidArgument);
  }
}
