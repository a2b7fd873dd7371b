// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/core/version.hpp>
#include <string>

TEST_SUITE("core") {
  TEST_CASE("version_string is MAJOR.MINOR.PATCH of the macros") {
    const std::string expected = std::to_string(DESCRY_VERSION_MAJOR) + "." +
                                 std::to_string(DESCRY_VERSION_MINOR) + "." +
                                 std::to_string(DESCRY_VERSION_PATCH);
    CHECK(std::string(descry::version_string) == expected);
  }
}
