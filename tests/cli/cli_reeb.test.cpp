// SPDX-License-Identifier: MPL-2.0
// Runs the built `descry reeb` (path in env DESCRY_CLI, set by ctest) on CGAL meshes.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.hpp"
#include "support/meshes.hpp"

namespace {
using descry::test::cli_executable;
using descry::test::CliRun;
using descry::test::run_command;
using descry::test::shell_quoted;
}  // namespace

TEST_SUITE("reeb") {
  TEST_CASE("descry reeb --json: keys and topology of CGAL's double torus") {
    const std::string exe = cli_executable();
    const std::string mesh = shell_quoted(descry::test::cgal_mesh("meshes/double-torus-example.off"));
    for (const char* morse : {"integral-geodesic", "height", "fiedler"}) {
      CAPTURE(morse);
      const CliRun r = run_command(exe + " reeb " + mesh + " --resolution 5 --json --morse " + morse);
      REQUIRE(r.status == 0);
      const auto j = nlohmann::json::parse(r.out);
      for (const char* key : {"nodes", "edges", "loops", "components", "endpoints", "levels"})
        CHECK_MESSAGE(j.contains(key), key);
      CHECK(j["components"] == 1);
      CHECK(j["loops"].get<int>() + j["genus_in_nodes"].get<int>() == 2);
      CHECK(j["levels"].size() == 6);
      CHECK(j["levels"][0] == 1);
      CHECK(j["edges"].get<int>() - j["nodes"].get<int>() + 1 == j["loops"].get<int>());
    }
    const CliRun s = run_command(exe + " reeb " + mesh + " --variant srg --levels 24 --json");
    REQUIRE(s.status == 0);
    const auto j = nlohmann::json::parse(s.out);
    CHECK(j["levels"].size() == 1);
    CHECK(j["components"] == 1);
  }

  TEST_CASE("descry reeb writes JSON and polylines, and fails cleanly") {
    const std::string exe = cli_executable();
    const std::string mesh = shell_quoted(descry::test::cgal_mesh("meshes/sphere.off"));
    const auto out = std::filesystem::temp_directory_path() / "descry_cli_reeb.json";
    REQUIRE(run_command(exe + " reeb " + mesh + " --morse height -o " + shell_quoted(out)).status == 0);
    {
      std::FILE* f = std::fopen(out.string().c_str(), "r");
      REQUIRE(f != nullptr);
      std::fclose(f);
    }
    CHECK(nlohmann::json::parse(std::ifstream(out))["resolutions"].size() == 5);
    std::filesystem::remove(out);
    const CliRun bad = run_command(exe + " reeb /nonexistent.off 2>&1");
    CHECK(bad.status == 1);
    CHECK(bad.out.find("descry: error:") != std::string::npos);
  }
}
