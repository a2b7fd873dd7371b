// SPDX-License-Identifier: MPL-2.0
// Runs the built `descry histogram` (path in env DESCRY_CLI, set by ctest).
#include <doctest/doctest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.hpp"
#include "support/meshes.hpp"

namespace {
using descry::test::cli_executable;
using descry::test::CliRun;
using descry::test::shell_quoted;
// These cases check the error messages too: stderr is captured with stdout.
CliRun run(const std::string& cmd) { return descry::test::run_command(cmd + " 2>&1"); }
}  // namespace

TEST_SUITE("cli") {
  TEST_CASE("descry histogram --json") {
    const std::string exe = cli_executable();
    const std::string mesh = shell_quoted(descry::test::cgal_mesh("meshes/elephant.off"));
    const CliRun r = run(exe + " histogram " + mesh + " --grid 40 --json");
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j["bins"] == nlohmann::json::array({5, 10, 20}));
    CHECK(j["occupied"].get<long>() > 1000);
    CHECK(j["overflow"] == 0);
    CHECK(j["centre"].size() == 3);
    REQUIRE(j["histogram"].size() == 1000);
    double sum = 0;
    for (const auto& x : j["histogram"]) sum += x.get<double>();
    CHECK(sum == doctest::Approx(1.0));

    const CliRun s =
        run(exe + " histogram " + mesh + " --grid 32 --binning shell --bins 4,1,1 --rmax 0.2 --json");
    REQUIRE(s.status == 0);
    const auto k = nlohmann::json::parse(s.out);
    CHECK(k["bins"] == nlohmann::json::array({4, 1, 1}));
    CHECK(k["overflow"].get<long>() > 0);  // the elephant is longer than 0.2 m
    CHECK(k["histogram"].size() == 4);
  }

  TEST_CASE("descry histogram: clear errors") {
    const std::string exe = cli_executable();
    const CliRun r =
        run(exe + " histogram " + shell_quoted(descry::test::cgal_mesh("meshes/elephant-with-holes.off")) +
            " --grid 16");
    CHECK(r.status == 1);
    CHECK(r.out.find("--winding") != std::string::npos);
    const CliRun w = run(exe + " histogram " + shell_quoted(descry::test::cgal_mesh("meshes/open_cube.off")) +
                         " --grid 16 --winding --json");
    CHECK(w.status == 0);
    CHECK(w.out.find("\"inside_test\": \"winding\"") != std::string::npos);
    const CliRun b = run(exe + " histogram " + shell_quoted(descry::test::cgal_mesh("meshes/elephant.off")) +
                         " --bins 5,10");
    CHECK(b.status == 1);
    CHECK(r.out.find("descry: error:") != std::string::npos);
  }
}
