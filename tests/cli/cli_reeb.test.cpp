// SPDX-License-Identifier: MPL-2.0
// Runs the built `descry reeb` (path in env DESCRY_CLI, set by ctest) on CGAL meshes.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "cli/cli_files.hpp"
#include "support/cli.hpp"
#include "support/meshes.hpp"

namespace {
using descry::test::cli_executable;
using descry::test::CliRun;
using descry::test::run_command;
using descry::test::shell_quoted;
using descry::test::cli::check_cli_error;
using descry::test::cli::json_keys;
using descry::test::cli::run_cli_json;

// A short generated walk (`descry synth sequence`), written once per test process.
const std::filesystem::path& small_walk() {
  static const std::filesystem::path dir = [] {
    const auto d = descry::test::scratch_dir() / "reeb_walk";
    const CliRun r = run_command(cli_executable() + " synth sequence --person 0 --motion walk --frames 5 " +
                                 "--vertices 400 -o " + shell_quoted(d) + " --json");
    REQUIRE(r.status == 0);
    return d;
  }();
  return dir;
}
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

  TEST_CASE("descry reeb FOLDER: per-frame counts and the topology-flip rate") {
    const std::string dir = shell_quoted(small_walk());
    const auto j = run_cli_json("reeb " + dir + " --resolution 2 --threads 1");
    CHECK(json_keys(j) == std::set<std::string>{"sequence", "variant", "morse", "resolution", "normalization",
                                                "frames", "pairs", "per_frame", "node_range",
                                                "endpoint_range", "flips", "node_flips", "endpoint_flips",
                                                "flip_rate", "node_flip_rate", "endpoint_flip_rate",
                                                "seconds"});
    CHECK(j["variant"] == "mrg");
    CHECK(j["morse"] == "integral-geodesic");
    CHECK(j["normalization"] == "range");
    CHECK(j["resolution"] == 2);
    REQUIRE(j["frames"] == 5);
    CHECK(j["pairs"] == 4);
    REQUIRE(j["per_frame"].size() == 5);
    int flips = 0, node_flips = 0, endpoint_flips = 0, lo = 1 << 30, hi = 0;
    for (int k = 0; k < 5; ++k) {
      CAPTURE(k);
      const auto& f = j["per_frame"][k];
      CHECK(json_keys(f) == std::set<std::string>{"file", "nodes", "endpoints", "mu_range"});
      char name[32];
      std::snprintf(name, sizeof name, "frame_%04d.off", k);
      CHECK(f["file"] == name);
      // The same counts as `descry reeb` on the frame alone (one thread, so the same sums).
      const auto one =
          run_cli_json("reeb " + shell_quoted(small_walk() / name) + " --resolution 2 --threads 1");
      CHECK(f["nodes"] == one["nodes"]);
      CHECK(f["endpoints"] == one["endpoints"]);
      CHECK(f["mu_range"][0].get<double>() > 0.0);
      CHECK(f["mu_range"][1].get<double>() > f["mu_range"][0].get<double>());
      lo = std::min(lo, f["nodes"].get<int>());
      hi = std::max(hi, f["nodes"].get<int>());
      if (k == 0) continue;
      const auto& p = j["per_frame"][k - 1];
      const bool n = f["nodes"] != p["nodes"], e = f["endpoints"] != p["endpoints"];
      node_flips += n;
      endpoint_flips += e;
      flips += n || e;
    }
    CHECK(j["node_range"] == nlohmann::json::array({lo, hi}));
    CHECK(j["flips"] == flips);
    CHECK(j["node_flips"] == node_flips);
    CHECK(j["endpoint_flips"] == endpoint_flips);
    CHECK(j["flip_rate"].get<double>() == doctest::Approx(flips / 4.0));
    CHECK(j["node_flip_rate"].get<double>() == doctest::Approx(node_flips / 4.0));
    CHECK(j["endpoint_flip_rate"].get<double>() == doctest::Approx(endpoint_flips / 4.0));

    // fixed without a reference: the sequence's own range of mu / A^1.5, shared by all frames;
    // the same reference given explicitly gives the same graphs.
    const auto f = run_cli_json("reeb " + dir + " --resolution 2 --threads 1 --normalization fixed");
    CHECK(f["normalization"] == "fixed");
    CHECK(f["mu_reference_source"] == "sequence");
    double mu_lo = 1e300, mu_hi = -1e300;
    for (const auto& fr : f["per_frame"]) {
      mu_lo = std::min(mu_lo, fr["mu_range"][0].get<double>());
      mu_hi = std::max(mu_hi, fr["mu_range"][1].get<double>());
    }
    CHECK(f["mu_reference"][0].get<double>() == mu_lo);
    CHECK(f["mu_reference"][1].get<double>() == mu_hi);
    char ref[96];
    std::snprintf(ref, sizeof ref, " --mu-lo %.17g --mu-hi %.17g", mu_lo, mu_hi);
    const auto g = run_cli_json("reeb " + dir + " --resolution 2 --threads 1 --normalization fixed" + ref);
    CHECK(g["mu_reference_source"] == "given");
    for (int k = 0; k < 5; ++k) {
      CHECK(g["per_frame"][k]["nodes"] == f["per_frame"][k]["nodes"]);
      CHECK(g["per_frame"][k]["endpoints"] == f["per_frame"][k]["endpoints"]);
    }
    // hilaga and the SRG run on a folder too.
    CHECK(run_cli_json("reeb " + dir + " --resolution 2 --normalization hilaga")["frames"] == 5);
    const auto srg = run_cli_json("reeb " + dir + " --variant srg --levels 16");
    CHECK(srg["variant"] == "srg");
    CHECK_FALSE(srg.contains("normalization"));
    CHECK(srg["per_frame"].size() == 5);
  }

  TEST_CASE("descry reeb --min-leaf-area: the graph of the flattened function, on a mesh and a folder") {
    const std::string walk = shell_quoted(small_walk());
    const std::string frame = shell_quoted(small_walk() / "frame_0000.off");
    const auto plain = run_cli_json("reeb " + frame + " --resolution 2 --threads 1");
    CHECK_FALSE(plain.contains("flattened_leaves"));
    // A share of one half flattens every limb-tip leaf: fewer nodes.
    const auto all = run_cli_json("reeb " + frame + " --resolution 2 --threads 1 --min-leaf-area 0.5");
    CHECK(all["min_leaf_area"] == 0.5);
    CHECK(all["flattened_leaves"].get<int>() > 0);
    CHECK(all["nodes"].get<int>() < plain["nodes"].get<int>());
    // A tiny share changes nothing here, and the folder mode reports the setting and the same counts
    // as the frames alone.
    const auto tiny = run_cli_json("reeb " + frame + " --resolution 2 --threads 1 --min-leaf-area 1e-9");
    CHECK(tiny["flattened_leaves"] == 0);
    CHECK(tiny["nodes"] == plain["nodes"]);
    const auto seq = run_cli_json("reeb " + walk + " --resolution 2 --threads 1 --min-leaf-area 0.5");
    CHECK(seq["min_leaf_area"] == 0.5);
    CHECK(seq["per_frame"][0]["nodes"] == all["nodes"]);
    check_cli_error("reeb " + frame + " --variant srg --min-leaf-area 0.01", "--min-leaf-area");
    check_cli_error("reeb " + frame + " --min-leaf-area 1", "--min-leaf-area");
  }

  TEST_CASE("descry reeb FOLDER of identical frames: flip rate 0") {
    const auto d = descry::test::scratch_dir() / "reeb_still";
    std::filesystem::create_directories(d);
    for (const char* name : {"a_1.off", "a_2.off", "a_10.off", "a_3.off"})
      std::filesystem::copy_file(small_walk() / "frame_0002.off", d / name,
                                 std::filesystem::copy_options::overwrite_existing);
    for (const char* norm : {"range", "hilaga", "fixed"}) {
      CAPTURE(norm);
      const auto j = run_cli_json("reeb " + shell_quoted(d) + " --resolution 3 --normalization " + norm);
      CHECK(j["frames"] == 4);
      CHECK(j["per_frame"][3]["file"] == "a_10.off");  // natural order
      CHECK(j["flips"] == 0);
      CHECK(j["flip_rate"] == 0.0);
      CHECK(j["node_flip_rate"] == 0.0);
      CHECK(j["endpoint_flip_rate"] == 0.0);
    }
    // One frame: no pairs, rates 0.
    const auto one = descry::test::scratch_dir() / "reeb_one";
    std::filesystem::create_directories(one);
    std::filesystem::copy_file(small_walk() / "frame_0000.off", one / "f.off",
                               std::filesystem::copy_options::overwrite_existing);
    const auto j = run_cli_json("reeb " + shell_quoted(one));
    CHECK(j["pairs"] == 0);
    CHECK(j["flip_rate"] == 0.0);
  }

  TEST_CASE("descry reeb FOLDER and --normalization fixed fail cleanly") {
    const auto root = descry::test::scratch_dir() / "reeb_bad";
    std::filesystem::create_directories(root / "empty");
    check_cli_error("reeb " + shell_quoted(root / "empty"), "no mesh files");
    std::filesystem::create_directories(root / "text");
    std::ofstream(root / "text" / "notes.txt") << "not a mesh\n";
    check_cli_error("reeb " + shell_quoted(root / "text"), "no mesh files");
    std::filesystem::create_directories(root / "broken");
    std::filesystem::copy_file(small_walk() / "frame_0000.off", root / "broken" / "frame_0000.off",
                               std::filesystem::copy_options::overwrite_existing);
    std::ofstream(root / "broken" / "frame_0001.off") << "OFF\n3 1 0\n0 0 0\n";
    check_cli_error("reeb " + shell_quoted(root / "broken"), "frame_0001.off");
    const std::string walk = shell_quoted(small_walk());
    const std::string mesh = shell_quoted(small_walk() / "frame_0000.off");
    check_cli_error("reeb " + walk + " -o " + shell_quoted(root / "g.json"), "-o");
    check_cli_error("reeb " + mesh + " --normalization fixed", "--mu-lo");
    check_cli_error("reeb " + walk + " --normalization fixed --mu-lo 0.5", "--mu-hi");
    check_cli_error("reeb " + mesh + " --normalization fixed --mu-lo 0.5 --mu-hi 0.5", "--mu-hi");
    check_cli_error("reeb " + mesh + " --mu-lo 0.5 --mu-hi 0.9", "--mu-lo");
    check_cli_error("reeb " + mesh + " --normalization fixed --mu-lo nan --mu-hi 1", "--mu-lo");
    check_cli_error("reeb " + mesh + " --normalization fixed --morse height --mu-lo 0 --mu-hi 1", "--morse");
    check_cli_error("reeb " + mesh + " --normalization bogus", "--normalization");
    // A reference on one mesh is accepted and used.
    const auto j =
        run_cli_json("reeb " + mesh + " --resolution 2 --normalization fixed --mu-lo 0.3 --mu-hi 1.5");
    CHECK(j["nodes"].get<int>() > 0);
  }
}
