// SPDX-License-Identifier: MPL-2.0
// Runs the built `descry reeb` (path in env DESCRY_CLI, set by ctest) on CGAL meshes.
#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/meshes.hpp"

namespace {
struct Run {
  int status = -1;
  std::string out;
};
Run run(const std::string& cmd) {
  Run r;
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}
std::string quoted(const std::filesystem::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}
std::string cli() {
  const char* e = std::getenv("DESCRY_CLI");
  if (!e) FAIL("DESCRY_CLI is not set (run through ctest, or export the path of the built descry)");
  if (!std::filesystem::exists(e)) FAIL("DESCRY_CLI=" << e << " does not exist (build target descry_cli)");
  return quoted(e);
}
}  // namespace

TEST_SUITE("reeb") {
  TEST_CASE("descry reeb --json: keys and topology of CGAL's double torus") {
    const std::string exe = cli();
    const std::string mesh = quoted(descry::test::cgal_mesh("meshes/double-torus-example.off"));
    for (const char* morse : {"integral-geodesic", "height", "fiedler"}) {
      CAPTURE(morse);
      const Run r = run(exe + " reeb " + mesh + " --resolution 5 --json --morse " + morse);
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
    const Run s = run(exe + " reeb " + mesh + " --variant srg --levels 24 --json");
    REQUIRE(s.status == 0);
    const auto j = nlohmann::json::parse(s.out);
    CHECK(j["levels"].size() == 1);
    CHECK(j["components"] == 1);
  }

  TEST_CASE("descry reeb writes JSON and polylines, and fails cleanly") {
    const std::string exe = cli();
    const std::string mesh = quoted(descry::test::cgal_mesh("meshes/sphere.off"));
    const auto out = std::filesystem::temp_directory_path() / "descry_cli_reeb.json";
    REQUIRE(run(exe + " reeb " + mesh + " --morse height -o " + quoted(out)).status == 0);
    {
      std::FILE* f = std::fopen(out.string().c_str(), "r");
      REQUIRE(f != nullptr);
      std::fclose(f);
    }
    CHECK(nlohmann::json::parse(std::ifstream(out))["resolutions"].size() == 5);
    std::filesystem::remove(out);
    const Run bad = run(exe + " reeb /nonexistent.off 2>&1");
    CHECK(bad.status == 1);
    CHECK(bad.out.find("descry: error:") != std::string::npos);
  }
}
