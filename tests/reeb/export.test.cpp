// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/morse/height.hpp>
#include <descry/reeb/build_reeb_graph.hpp>
#include <descry/reeb/export.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/meshes.hpp"

using namespace descry;

TEST_SUITE("reeb") {
  TEST_CASE("JSON export parses and carries the graph") {
    const auto m = test::torus(24, 12);
    ReebGraphOptions o;
    o.resolution = 3;
    o.contours = true;
    const ReebGraph g = build_reeb_graph(m, Normalized<HeightFunction>{{Vector3(1, 0.13, 0.07)}}, o);
    ReebJsonOptions jo;
    jo.vertices = true;
    jo.attributes = [](const ReebNode& n) {
      return std::vector<std::pair<std::string, double>>{{"my \"area\"", 2 * n.area}};
    };
    const auto j = nlohmann::json::parse(to_json(g, jo));
    REQUIRE(j["resolutions"].size() == 4);
    const auto& fine = j["resolutions"][3];
    CHECK(fine["nodes"].size() == g.finest().nodes.size());
    CHECK(fine["edges"].size() == g.finest().edges.size());
    CHECK(fine["loops"] == 1);
    CHECK(fine["nodes"][0]["parent"] == g.finest().nodes[0].parent);
    CHECK(fine["nodes"][0]["my \"area\""].get<double>() == doctest::Approx(2 * g.finest().nodes[0].area));
    CHECK(fine["nodes"][0]["vertices"].size() == g.finest().nodes[0].vertices.size());
    CHECK(j["resolutions"][0]["nodes"][0]["children"].size() == g.coarsest().nodes[0].children.size());
    CHECK(j["contours"]["nodes"].size() == g.contours.nodes.size());
    CHECK(j["contours"]["loops"] == 1);
    jo.resolution = 2;
    CHECK(nlohmann::json::parse(to_json(g, jo))["resolutions"].size() == 1);
  }

  TEST_CASE("polyline files: OBJ and PLY") {
    const auto m = test::icosphere(2);
    const ReebGraph g = build_reeb_graph(m, Normalized<HeightFunction>{}, ReebGraphOptions{.resolution = 2});
    const auto dir = std::filesystem::temp_directory_path();
    const auto obj = dir / "descry_reeb_test.obj", ply = dir / "descry_reeb_test.ply";
    write_polyline(obj, to_polyline(g.finest()));
    write_polyline(ply, to_polyline(g.finest()));
    std::ifstream in(obj);
    int v = 0, l = 0;
    for (std::string line; std::getline(in, line);) {
      v += line.rfind("v ", 0) == 0;
      l += line.rfind("l ", 0) == 0;
    }
    CHECK(v == 4);
    CHECK(l == 3);
    std::ifstream pin(ply);
    std::string first;
    std::getline(pin, first);
    CHECK(first == "ply");
    std::filesystem::remove(obj);
    std::filesystem::remove(ply);
    CHECK_THROWS_AS(write_polyline(dir / "x.txt", to_polyline(g.finest())), IoError);
  }
}
