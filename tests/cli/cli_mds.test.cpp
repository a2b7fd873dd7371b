// SPDX-License-Identifier: MPL-2.0
// `descry mds` (issue 6): JSON `points` (the canonical form), `stress`, `eigenvalues`; -o the
// canonical form as a mesh; exact on a regular tetrahedron; equal to the library; bad input.
#include <doctest/doctest.h>

#include <cmath>
#include <descry/io/read_mesh.hpp>
#include <descry/mds/canonical_form.hpp>
#include <numbers>
#include <string>

#include "cli/cli_files.hpp"
#include "support/meshes.hpp"

namespace {

using descry::test::shell_quoted;
namespace tc = descry::test::cli;

/// The `points` array of `descry mds --json` as an n by 3 matrix.
Eigen::MatrixXd json_points(const nlohmann::json& pts) {
  Eigen::MatrixXd P(static_cast<Eigen::Index>(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    REQUIRE(pts[i].size() == 3u);
    for (int c = 0; c < 3; ++c)
      P(static_cast<Eigen::Index>(i), c) = pts[i][static_cast<std::size_t>(c)].get<double>();
  }
  return P;
}

}  // namespace

TEST_SUITE("cli") {
  TEST_CASE("descry mds: a regular tetrahedron embeds exactly; -o writes the canonical mesh") {
    const descry::EigenMesh tet = descry::test::tetrahedron();  // edge 2 sqrt(2), centroid 0
    const auto file = tc::write_scratch_mesh("mds_tet.off", tet);
    for (const std::string name : {"dijkstra", "fmm"}) {  // both exact on edges; heat is not
      CAPTURE(name);
      const auto out = descry::test::scratch_dir() / (std::string("mds_tet_") + name + ".off");
      const auto j =
          tc::run_cli_json("mds " + shell_quoted(file) + " --backend " + name + " -o " + shell_quoted(out));
      const std::set<std::string> keys = tc::json_keys(j);
      for (const char* k : {"points", "stress", "eigenvalues"})
        CHECK_MESSAGE(keys.count(k) == 1, k);  // issue 6
      std::set<std::string> all{"backend",
                                "method",
                                "points",
                                "vertices",
                                "landmarks",
                                "eigenvalues",
                                "negative_eigenvalues",
                                "stress",
                                "strain",
                                "non_euclidean",
                                "seconds",
                                "output"};
      if (keys.count("negative_mass")) all.insert("negative_mass");  // only with the full spectrum
      CHECK(keys == all);
      CHECK(j["backend"] == name);
      CHECK(j["method"] == "full");
      CHECK(j["vertices"] == 4);
      CHECK(j["landmarks"] == 0);
      CHECK(j["output"] == out.string());
      // All distances 2 sqrt(2): B = X X^T of the centred vertices, eigenvalues 4, 4, 4.
      REQUIRE(j["eigenvalues"].size() == 3u);
      for (const auto& l : j["eigenvalues"]) CHECK(l.get<double>() == doctest::Approx(4.0).epsilon(1e-9));
      CHECK(j["negative_eigenvalues"].empty());
      CHECK(j["stress"].get<double>() < 1e-9);
      CHECK(j["strain"].get<double>() <
            1e-6);  // measured 2e-8: eigenvector accuracy of the 3-fold eigenvalue
      CHECK(j["non_euclidean"].get<double>() < 1e-9);
      REQUIRE(j["points"].size() == 4u);
      const Eigen::MatrixXd P = json_points(j["points"]);
      for (int a = 0; a < 4; ++a)
        for (int b = a + 1; b < 4; ++b)
          CHECK((P.row(a) - P.row(b)).norm() == doctest::Approx(2 * std::numbers::sqrt2));
      CHECK(P.colwise().mean().norm() < 1e-12);
      // The -o mesh: the input's faces on the embedded points (exact decimal round trips).
      const descry::EigenMesh m = descry::read_mesh(out);
      CHECK(m.F == tet.F);
      CHECK(m.V == P);
    }
  }

  TEST_CASE("descry mds: every backend equals the library's canonical form; full and landmark") {
    const descry::EigenMesh s = descry::test::icosphere(2);  // 162 vertices
    const auto file = tc::write_scratch_mesh("mds_sphere2.off", s);
    for (const std::string name : {"dijkstra", "heat", "fmm"}) {
      CAPTURE(name);
      const auto j = tc::run_cli_json("mds " + shell_quoted(file) + " --backend " + name);
      CHECK(j["backend"] == name);
      CHECK(j["method"] == "full");  // automatic: full up to 2000 vertices
      CHECK(j["vertices"] == 162);
      CHECK(j.count("output") == 0);
      descry::CanonicalFormOptions o;
      o.backend = descry::parse_geodesic_method(name);
      const descry::CanonicalForm cf = descry::canonical_form(s, o);
      REQUIRE(j["points"].size() == 162u);
      CHECK((json_points(j["points"]) - cf.points).cwiseAbs().maxCoeff() < 1e-9);
      for (int i = 0; i < 3; ++i)
        CHECK(j["eigenvalues"][static_cast<std::size_t>(i)].get<double>() ==
              doctest::Approx(cf.mds.eigenvalues[i]).epsilon(1e-10));
      CHECK(j["eigenvalues"][0].get<double>() >= j["eigenvalues"][1].get<double>());
      CHECK(j["eigenvalues"][1].get<double>() >= j["eigenvalues"][2].get<double>());
      CHECK(j["stress"].get<double>() == doctest::Approx(cf.mds.stress).epsilon(1e-9));
      CHECK(j["stress"].get<double>() > 0.01);  // a sphere's geodesics are not Euclidean in R^3
      CHECK(j["non_euclidean"].get<double>() > 0);
    }
    const auto jl = tc::run_cli_json("mds " + shell_quoted(file) + " --backend dijkstra --landmarks 12");
    CHECK(jl["method"] == "landmark");
    CHECK(jl["landmarks"] == 12);
    CHECK(jl["points"].size() == 162u);  // every vertex is embedded, not only the landmarks
    const auto jf = tc::run_cli_json("mds " + shell_quoted(file) + " --backend dijkstra --landmarks 0");
    CHECK(jf["method"] == "full");
    CHECK(jf["landmarks"] == 0);
  }

  TEST_CASE("descry mds: bad input is one line, exit 1, naming the problem") {
    const auto file = tc::write_scratch_mesh("mds_sphere1.off", descry::test::icosphere(1));  // 42 vertices
    const std::string f = shell_quoted(file);
    tc::check_cli_error("mds " + shell_quoted(descry::test::scratch_dir() / "missing.off"),
                        "file does not exist");
    tc::check_cli_error("mds " + f + " --backend geodesic",
                        "unknown geodesic backend 'geodesic' (valid: dijkstra, heat, fmm)");
    tc::check_cli_error("mds " + f + " --landmarks many", "--landmarks: 'many' is not a number");
    tc::check_cli_error("mds " + f + " --landmarks -3", "--landmarks: '-3' is out of range (must be >= 0)");
    tc::check_cli_error("mds " + f + " --landmarks 2", "landmarks 2 outside [4, 42]");
    tc::check_cli_error("mds " + f + " --landmarks 43", "landmarks 43 outside [4, 42]");
    const auto two = tc::write_scratch_mesh(
        "mds_two.off",
        descry::test::disjoint_union(descry::test::icosphere(1), descry::test::icosphere(1), {3, 0, 0}));
    tc::check_cli_error("mds " + shell_quoted(two) + " --backend dijkstra", "the mesh is not connected");
  }
}
