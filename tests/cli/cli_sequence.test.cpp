// SPDX-License-Identifier: MPL-2.0
// Runs the built `descry` executable (path in env DESCRY_CLI, set by ctest) on toy sequences.
#include <doctest/doctest.h>

#include <cmath>
#include <descry/sequence/npy.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "support/cli.hpp"
#include "support/meshes.hpp"
#include "support/sequences.hpp"

namespace {
using descry::test::cli_executable;
using descry::test::CliRun;
using descry::test::run_command;
using descry::test::shell_quoted;
// A toy gait (support/sequences.hpp): an ellipsoid whose x radius and height follow the phase.
std::filesystem::path toy_sequence(const std::filesystem::path& root, const std::string& name, int frames,
                                   int shift) {
  const auto dir = root / name;
  std::filesystem::create_directories(dir);
  for (int k = 0; k < frames; ++k) {
    const double ph = 2 * std::numbers::pi * (k + shift) / 20 + (shift ? 0.05 : 0.0);
    char file[32];
    std::snprintf(file, sizeof file, "frame_%04d.off", k);
    descry::test::write_off(dir / file, descry::test::toy_frame(ph));
  }
  return dir;
}
}  // namespace

TEST_SUITE("sequence") {
  TEST_CASE("descry matrix / transitions / keyframes / query on toy sequences") {
    const auto root = std::filesystem::temp_directory_path() / "descry_test_sequence_cli";
    std::filesystem::remove_all(root);
    const auto a = toy_sequence(root, "A", 30, 0), b = toy_sequence(root, "B", 30, 7);
    const std::string d = cli_executable();
    // matrix: symmetric self-similarity, npy readable, png written.
    CliRun r = run_command(d + " matrix " + shell_quoted(a) + " --descriptor extent --window 2 -o " +
                           shell_quoted(root / "S.npy") + " --png " + shell_quoted(root / "S.png") +
                           " --json --quiet");
    REQUIRE(r.status == 0);
    auto j = nlohmann::json::parse(r.out);
    CHECK(j["rows"] == 30);
    CHECK(j["cols"] == 30);
    CHECK(j["filter"]["window"] == 2);
    const Eigen::MatrixXd S = descry::read_npy(root / "S.npy");
    CHECK(S.rows() == 30);
    CHECK((S - S.transpose()).cwiseAbs().maxCoeff() < 1e-15);
    CHECK(S(3, 23) < 1e-9);  // one period (20 frames) apart
    CHECK(std::filesystem::file_size(root / "S.png") > 30 * 30);
    // transitions A -> B: B(j) is A(j + 7).
    r = run_command(d + " transitions " + shell_quoted(a) + " " + shell_quoted(b) +
                    " --descriptor extent --window 2 --count 2 --margin 2 "
                    "--separation 4 --json --quiet");
    REQUIRE(r.status == 0);
    j = nlohmann::json::parse(r.out);
    REQUIRE(j["transitions"].size() == 2);
    for (const auto& t : j["transitions"]) {
      const int i = t["from_frame"], k = t["to_frame"];
      CHECK(((i - k - 7) % 20 + 20) % 20 == 0);
    }
    // keyframes with a fixed count.
    r = run_command(d + " keyframes " + shell_quoted(a) + " --descriptor extent --count 4 --json --quiet");
    REQUIRE(r.status == 0);
    j = nlohmann::json::parse(r.out);
    CHECK(j["keyframes"].size() == 4);
    CHECK(j["rate_distortion"]["count"].size() == j["rate_distortion"]["distortion"].size());
    // query frame 5 of A in A: itself and one period later.
    r = run_command(d + " query " + shell_quoted(a) +
                    " --frame 5 --descriptor extent --window 1 --threshold 0.05 --json --quiet");
    REQUIRE(r.status == 0);
    j = nlohmann::json::parse(r.out);
    CHECK(j["curve"].size() == 30);
    REQUIRE(j["matches"].size() == 2);
    CHECK(j["matches"][0]["frame"].get<int>() % 20 == 5);
    CHECK(j["matches"][1]["frame"].get<int>() % 20 == 5);
    // distance between two frames; errors are one line, exit 1.
    r = run_command(d + " distance " + shell_quoted(a / "frame_0000.off") + " " +
                    shell_quoted(a / "frame_0020.off") + " --descriptor extent --json");
    REQUIRE(r.status == 0);
    CHECK(nlohmann::json::parse(r.out)["distance"].get<double>() < 1e-9);
    r = run_command(d + " matrix " + shell_quoted(a) + " --descriptor nope 2>&1");
    CHECK(r.status == 1);
    CHECK(r.out.find("descry: error: unknown descriptor 'nope' (valid: ") == 0);
    r = run_command(d + " query " + shell_quoted(a) + " --frame 99 --descriptor extent 2>&1");
    CHECK(r.status == 1);
    std::filesystem::remove_all(root);
  }
}
