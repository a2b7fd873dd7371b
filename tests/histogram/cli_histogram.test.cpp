// SPDX-License-Identifier: MPL-2.0
// Runs the built `descry histogram` (path in env DESCRY_CLI, set by ctest).
#include <doctest/doctest.h>

#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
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
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}
std::string quoted(const std::filesystem::path& p) {
  std::string s(1, '\'');  // built by append: GCC 12 warns (-Wrestrict) on "'" + s + "'"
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

TEST_SUITE("histogram") {
  TEST_CASE("descry histogram --json") {
    const std::string exe = cli();
    const std::string mesh = quoted(descry::test::cgal_mesh("meshes/elephant.off"));
    const Run r = run(exe + " histogram " + mesh + " --grid 40 --json");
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

    const Run s = run(exe + " histogram " + mesh + " --grid 32 --binning shell --bins 4,1,1 --rmax 0.2 --json");
    REQUIRE(s.status == 0);
    const auto k = nlohmann::json::parse(s.out);
    CHECK(k["bins"] == nlohmann::json::array({4, 1, 1}));
    CHECK(k["overflow"].get<long>() > 0);  // the elephant is longer than 0.2 m
    CHECK(k["histogram"].size() == 4);
  }

  TEST_CASE("descry histogram: clear errors") {
    const std::string exe = cli();
    const Run r = run(exe + " histogram " + quoted(descry::test::cgal_mesh("meshes/elephant-with-holes.off")) +
                      " --grid 16");
    CHECK(r.status == 1);
    CHECK(r.out.find("--winding") != std::string::npos);
    const Run w = run(exe + " histogram " + quoted(descry::test::cgal_mesh("meshes/open_cube.off")) +
                      " --grid 16 --winding --json");
    CHECK(w.status == 0);
    CHECK(w.out.find("\"inside_test\": \"winding\"") != std::string::npos);
    const Run b = run(exe + " histogram " + quoted(descry::test::cgal_mesh("meshes/elephant.off")) + " --bins 5,10");
    CHECK(b.status == 1);
    CHECK(r.out.find("descry: error:") != std::string::npos);
  }
}
