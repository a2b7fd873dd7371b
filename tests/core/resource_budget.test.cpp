// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cstdlib>
#include <descry/core/resource_budget.hpp>

using namespace descry;

TEST_CASE("resource budget: products saturate, sizes parse, requests above the budget are refused") {
  CHECK(ResourceBudget::product({400, 400, 400}) == 64000000u);
  CHECK(ResourceBudget::product({0, ResourceBudget::saturated}) == 0u);
  CHECK(ResourceBudget::product({1u << 31, 1u << 31, 1u << 31}) == ResourceBudget::saturated);
  CHECK(ResourceBudget::bytes_of(1000, 8) == 8000u);
  CHECK(ResourceBudget::parse_bytes("2G", "--max-memory") == (std::uint64_t{2} << 30));
  CHECK(ResourceBudget::parse_bytes("1.5k", "--max-memory") == 1536u);
  CHECK(ResourceBudget::parse_bytes("4096", "--max-memory") == 4096u);
  for (const char* bad : {"", "G", "-1G", "0", "nan", "1e40", "2GB", "1 G"})
    CHECK_THROWS_WITH_AS(ResourceBudget::parse_bytes(bad, "--max-memory"), doctest::Contains("--max-memory"),
                         InvalidArgument);

  const ResourceBudget b{1 << 20};
  CHECK_NOTHROW(b.require(1 << 17, 8, "fits"));
  CHECK_THROWS_WITH_AS(b.require(1 << 18, 8, "--bins 400,400,400"),
                       doctest::Contains("--bins 400,400,400 needs 2 MiB, above the memory budget of 1 MiB"),
                       ResourceError);
  CHECK_THROWS_WITH_AS(b.require(ResourceBudget::saturated, "x"), doctest::Contains("more than 16 EiB"),
                       ResourceError);
  CHECK(ResourceBudget{}.bytes == ResourceBudget::default_bytes);
}

TEST_CASE("resource budget: DESCRY_MAX_MEMORY sets the budget, a malformed value is named") {
  ::setenv("DESCRY_MAX_MEMORY", "3M", 1);
  CHECK(ResourceBudget::from_environment().bytes == 3u << 20);
  ::setenv("DESCRY_MAX_MEMORY", "lots", 1);
  CHECK_THROWS_WITH_AS(ResourceBudget::from_environment(), doctest::Contains("DESCRY_MAX_MEMORY: 'lots'"),
                       InvalidArgument);
  ::unsetenv("DESCRY_MAX_MEMORY");
  CHECK(ResourceBudget::from_environment().bytes == ResourceBudget::default_bytes);
}
