// SPDX-License-Identifier: MPL-2.0
// `descry geodesic` (issue 3): JSON keys backend, sources, max, mean; -o one distance per vertex
// per line; values against the library and analytic distances; bad input.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <descry/geodesic/backend.hpp>
#include <descry/geodesic/dijkstra.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "cli/cli_files.hpp"
#include "support/meshes.hpp"

namespace {

using descry::test::shell_quoted;
namespace tc = descry::test::cli;

/// Parses the -o file of `descry geodesic`: one number (or "inf") per line.
std::vector<double> read_distance_file(const std::filesystem::path& p) {
  std::vector<double> d;
  for (const auto& toks : tc::read_token_lines(p)) {
    REQUIRE(toks.size() == 1);
    d.push_back(toks[0] == "inf" ? descry::infinity : std::stod(toks[0]));
  }
  return d;
}

}  // namespace

TEST_SUITE("cli") {
  TEST_CASE("descry geodesic: Dijkstra on a flat grid equals the analytic graph distance") {
    // Grid squares split along the (i,j)-(i+1,j+1) diagonal: from corner 0 the shortest edge
    // path to vertex (i,j) takes min(i,j) diagonals and |i-j| axis steps.
    const int n = 8;
    const descry::EigenMesh g = descry::test::grid(n, n);
    const auto file = tc::write_scratch_mesh("grid8.off", g);
    const auto out = descry::test::scratch_dir() / "grid8_dist.txt";
    const auto j = tc::run_cli_json("geodesic " + shell_quoted(file) + " --source 0 -o " + shell_quoted(out));
    CHECK(tc::json_keys(j) == std::set<std::string>{"backend", "sources", "max", "mean", "vertices",
                                                    "reachable", "seconds", "output"});
    CHECK(j["backend"] == "dijkstra");  // the default
    CHECK(j["sources"] == nlohmann::json::array({0}));
    CHECK(j["vertices"] == (n + 1) * (n + 1));
    CHECK(j["reachable"] == (n + 1) * (n + 1));
    CHECK(j["output"] == out.string());
    CHECK(j["seconds"].get<double>() >= 0);
    const std::vector<double> d = read_distance_file(out);
    REQUIRE(d.size() == static_cast<std::size_t>((n + 1) * (n + 1)));
    double sum = 0;
    for (int jy = 0; jy <= n; ++jy)
      for (int ix = 0; ix <= n; ++ix) {
        const double expect = (std::numbers::sqrt2 * std::min(ix, jy) + std::abs(ix - jy)) / n;
        CHECK(d[static_cast<std::size_t>(jy * (n + 1) + ix)] == doctest::Approx(expect).epsilon(1e-14));
        sum += expect;
      }
    CHECK(j["max"].get<double>() == doctest::Approx(std::numbers::sqrt2).epsilon(1e-14));
    CHECK(j["mean"].get<double>() == doctest::Approx(sum / ((n + 1) * (n + 1))).epsilon(1e-13));
  }

  TEST_CASE("descry geodesic: every backend matches the library exactly and the sphere's great circles") {
    const descry::EigenMesh s = descry::test::icosphere(3);  // 642 vertices, unit radius
    const auto file = tc::write_scratch_mesh("sphere3.off", s);
    const descry::Index nv = num_vertices(s);
    const std::vector<descry::Index> src{0};
    for (const std::string name : {"dijkstra", "heat", "fmm"}) {
      CAPTURE(name);
      const auto out = descry::test::scratch_dir() / (std::string("sphere3_") + name + ".txt");
      const auto j = tc::run_cli_json("geodesic " + shell_quoted(file) + " --source 0 --backend " + name +
                                      " -o " + shell_quoted(out));
      CHECK(j["backend"] == name);
      CHECK(j["sources"] == nlohmann::json::array({0}));
      CHECK(j["vertices"] == nv);
      CHECK(j["reachable"] == nv);
      const std::vector<double> d = read_distance_file(out);
      REQUIRE(d.size() == static_cast<std::size_t>(nv));
      // The CLI reads back the exact coordinates (shortest round-trip decimals) and prints 17
      // digits, so it reproduces the library's values.
      const descry::VertexField lib = descry::visit_backend(descry::parse_geodesic_method(name), s,
                                                            [&](const auto& b) { return b.distance(src); });
      double max_diff = 0, err = 0, mx = 0, sum = 0;
      for (descry::Index v = 0; v < nv; ++v) {
        max_diff = std::max(max_diff, std::abs(d[static_cast<std::size_t>(v)] - lib[v]));
        const double cosang = std::clamp(s.V.row(v).dot(s.V.row(0)), -1.0, 1.0);
        err = std::max(err, std::abs(d[static_cast<std::size_t>(v)] - std::acos(cosang)));
        mx = std::max(mx, d[static_cast<std::size_t>(v)]);
        sum += d[static_cast<std::size_t>(v)];
      }
      CHECK(max_diff <= 1e-12);
      CHECK(j["max"].get<double>() == doctest::Approx(mx).epsilon(1e-15));
      CHECK(j["mean"].get<double>() == doctest::Approx(sum / nv).epsilon(1e-12));
      CHECK(d[0] == 0.0);
      // The antipode of vertex 0 is a vertex at great-circle distance pi.
      if (std::string(name) == "dijkstra") {
        CHECK(mx >= std::numbers::pi - 1e-9);  // edge paths are never shorter than great circles
        CHECK(mx <= std::numbers::pi * 1.10);  // metrication, measured 1.056 pi here
      } else {
        CAPTURE(err);
        CHECK(err < 0.08);  // measured 0.044 (fmm) and 0.051 (heat) at 642 vertices
        CHECK(mx == doctest::Approx(std::numbers::pi).epsilon(0.03));  // measured 0.994 pi, 0.984 pi
      }
    }
  }

  TEST_CASE("descry geodesic: several sources, unreachable components and a radius") {
    const descry::EigenMesh two =
        descry::test::disjoint_union(descry::test::grid(4, 4), descry::test::grid(3, 3), {5, 0, 0});
    const auto file = tc::write_scratch_mesh("two_grids.off", two);
    const auto out = descry::test::scratch_dir() / "two_grids.txt";
    const auto j =
        tc::run_cli_json("geodesic " + shell_quoted(file) + " --source 0,24 -o " + shell_quoted(out));
    CHECK(j["sources"] == nlohmann::json::array({0, 24}));
    CHECK(j["vertices"] == 25 + 16);
    CHECK(j["reachable"] == 25);  // the second grid has no source
    const std::vector<double> d = read_distance_file(out);
    REQUIRE(d.size() == 41u);
    const std::vector<descry::Index> src{0, 24};
    const descry::VertexField lib = descry::dijkstra_distance(two, src);
    double mx = 0;
    for (std::size_t v = 0; v < 41; ++v) {
      CHECK(d[v] == lib[static_cast<descry::Index>(v)]);
      if (v >= 25) CHECK(d[v] == descry::infinity);  // written as "inf"
      if (v < 25) mx = std::max(mx, d[v]);
    }
    CHECK(d[0] == 0.0);
    CHECK(d[24] == 0.0);
    CHECK(std::isfinite(j["max"].get<double>()));  // over reachable vertices only
    CHECK(j["max"].get<double>() == mx);

    const auto jr = tc::run_cli_json("geodesic " + shell_quoted(file) + " --source 0 --radius 0.3");
    CHECK(tc::json_keys(jr) == std::set<std::string>{"backend", "sources", "max", "mean", "vertices",
                                                     "reachable", "seconds", "radius"});
    CHECK(jr["radius"].get<double>() == 0.3);
    CHECK(jr["max"].get<double>() <= 0.3);
    // Within 0.3 of corner 0 on the 0.25-spaced grid: (0,0), (1,0), (0,1); (1,1) is at sqrt(2)/4.
    CHECK(jr["reachable"] == 3);
  }

  TEST_CASE("descry geodesic: bad input is one line, exit 1, naming the problem") {
    const auto file = tc::write_scratch_mesh("grid2.off", descry::test::grid(2, 2));  // 9 vertices
    const std::string f = shell_quoted(file);
    tc::check_cli_error(
        "geodesic " + shell_quoted(descry::test::scratch_dir() / "missing.off") + " --source 0",
        "file does not exist");
    tc::check_cli_error("geodesic " + f + " --source 9", "source vertex 9 outside [0, 9)");
    tc::check_cli_error("geodesic " + f + " --source -1", "--source: '-1' is out of range (must be >= 0)");
    tc::check_cli_error("geodesic " + f + " --source 0,", "--source: '0,' has an empty entry");
    tc::check_cli_error("geodesic " + f + " --source 1,x", "--source: 'x' is not a number");
    tc::check_cli_error("geodesic " + f + " --source 0 --backend astar",
                        "unknown geodesic backend 'astar' (valid: dijkstra, heat, fmm)");
    tc::check_cli_error("geodesic " + f + " --source 0 --radius -1",
                        "--radius: '-1' is out of range (must be >= 0)");
  }
}
