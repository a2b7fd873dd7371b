// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/core/format.hpp>
#include <limits>

TEST_CASE("format_number: small, huge and whole numbers as a user writes them") {
  using descry::format_number;
  CHECK(format_number(1e-9) == "1e-09");
  CHECK(format_number(200.0) == "200");
  CHECK(format_number(0.25) == "0.25");
  CHECK(format_number(std::numeric_limits<double>::max()) == "1.79769e+308");
  CHECK(format_number(2147483648.0) == "2.14748e+09");
  CHECK(format_number(2147483648.0, 12) == "2147483648");
}
