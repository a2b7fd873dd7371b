// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/core/error.hpp>
#include <string>
#include <type_traits>

TEST_SUITE("core") {
  TEST_CASE("error hierarchy: what callers can catch each exception as") {
    using namespace descry;
    static_assert(std::is_base_of_v<std::invalid_argument, InvalidArgument>);
    static_assert(std::is_base_of_v<InvalidArgument, InvalidMeshError>);
    static_assert(std::is_base_of_v<std::runtime_error, IoError>);
    static_assert(std::is_base_of_v<std::runtime_error, NumericalError>);
    static_assert(std::is_base_of_v<NumericalError, ConvergenceError>);
    static_assert(std::is_base_of_v<std::runtime_error, ResourceError>);
    CHECK_THROWS_AS(throw ConvergenceError("x"), NumericalError);
    CHECK_THROWS_AS(throw InvalidMeshError("x"), std::invalid_argument);
  }

  TEST_CASE("IoError: the message is file[:where]: reason, and file() is kept") {
    const descry::IoError a("m.off", "line 3", "bad count");
    CHECK(std::string(a.what()) == "m.off:line 3: bad count");
    CHECK(a.file() == "m.off");
    const descry::IoError b("m.off", "", "cannot open");
    CHECK(std::string(b.what()) == "m.off: cannot open");
  }

  TEST_CASE("InvalidMeshError keeps the offending elements") {
    const descry::InvalidMeshError e("face 7 bad", {7, 9});
    CHECK(std::string(e.what()) == "face 7 bad");
    REQUIRE(e.elements().size() == 2);
    CHECK(e.elements()[0] == 7);
    CHECK(e.elements()[1] == 9);
    CHECK(descry::InvalidMeshError("x").elements().empty());
  }
}
