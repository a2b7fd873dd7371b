// SPDX-License-Identifier: MPL-2.0
// Runs the built `descry` executable (path in env DESCRY_CLI, set by ctest) on real meshes.
#include <doctest/doctest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "support/cli.hpp"
#include "support/meshes.hpp"
#include "support/temp_dir.hpp"

namespace {
using descry::test::cli_executable;
using descry::test::CliRun;
using descry::test::run_command;
using descry::test::shell_quoted;
}  // namespace

TEST_SUITE("io") {
  TEST_CASE("descry info --json on CGAL meshes") {
    const std::string exe = cli_executable();
    {
      const CliRun r =
          run_command(exe + " info --json " + shell_quoted(descry::test::cgal_mesh("meshes/elephant.off")));
      REQUIRE(r.status == 0);
      const auto j = nlohmann::json::parse(r.out);
      for (const char* key :
           {"vertices", "faces", "edges", "components", "boundary_loops", "euler_characteristic", "genus",
            "manifold", "area", "volume", "bbox_min", "bbox_max", "topology_faces", "repeated_index_faces",
            "out_of_range_faces", "degenerate_faces"})
        CHECK_MESSAGE(j.contains(key), key);
      CHECK(j.size() == 16);
      // chi = V - E + F over the faces the topology uses.
      CHECK(j["euler_characteristic"].get<int>() ==
            j["vertices"].get<int>() - j["edges"].get<int>() + j["topology_faces"].get<int>());
      CHECK(j["vertices"] == 2775);
      CHECK(j["faces"] == 5558);
      CHECK(j["edges"] == 8337);
      CHECK(j["components"] == 1);
      CHECK(j["boundary_loops"] == 0);
      CHECK(j["euler_characteristic"] == -4);
      CHECK(j["genus"] == 3);
      CHECK(j["manifold"] == true);
      CHECK(j["area"].get<double>() > 0);
      CHECK(j["volume"].get<double>() > 0);
      REQUIRE(j["bbox_min"].size() == 3);
      CHECK(j["bbox_min"][1].get<double>() == doctest::Approx(-0.5));
      CHECK(j["bbox_max"][1].get<double>() == doctest::Approx(0.5));
    }
    {
      const CliRun r =
          run_command(exe + " info --json " + shell_quoted(descry::test::cgal_mesh("meshes/cube.off")));
      REQUIRE(r.status == 0);
      const auto j = nlohmann::json::parse(r.out);
      CHECK(j["area"].get<double>() == doctest::Approx(24.0));  // [-1,1]^3
      CHECK(j["volume"].get<double>() == doctest::Approx(8.0));
      CHECK(j["genus"] == 0);
      CHECK(j["euler_characteristic"] == 2);
    }
    {
      const CliRun r =
          run_command(exe + " info --json " + shell_quoted(descry::test::cgal_mesh("meshes/holes.off")));
      REQUIRE(r.status == 0);
      const auto j = nlohmann::json::parse(r.out);
      CHECK(j["boundary_loops"] == 7);
      CHECK(j["euler_characteristic"] == -5);
      CHECK(j["genus"] == 0);  // the sum runs over closed components only
    }
  }
  TEST_CASE("descry info on a bad file: exit 1 and a one-line error") {
    const std::string exe = cli_executable();
    const auto bad =
        descry::test::write_bytes("bad_counts.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
    const CliRun r = run_command(exe + " info --json " + shell_quoted(bad) + " 2>&1");
    CHECK(r.status == 1);
    CHECK(r.out.rfind("descry: error: ", 0) == 0);
    CHECK(r.out.find("line 6") != std::string::npos);
    CHECK(r.out.find("outside [0, 3)") != std::string::npos);
    CHECK(r.out.find('\n') == r.out.size() - 1);  // exactly one line
    const CliRun missing =
        run_command(exe + " info " + shell_quoted(descry::test::scratch_dir() / "nope.off") + " 2>&1");
    CHECK(missing.status == 1);
    CHECK(missing.out.find("file does not exist") != std::string::npos);
  }
}
