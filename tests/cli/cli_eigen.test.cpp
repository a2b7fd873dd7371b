// SPDX-License-Identifier: MPL-2.0
// `descry eigen` (issue 3): JSON `eigenvalues` ascending, k of them; -o the eigenvectors one
// vertex per line; the sphere's l(l+1)/r^2 spectrum; bad input.
#include <doctest/doctest.h>

#include <cmath>
#include <descry/spectral/laplace_beltrami_eigs.hpp>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "cli/cli_files.hpp"
#include "support/meshes.hpp"

namespace {

using descry::test::shell_quoted;
namespace tc = descry::test::cli;

/// The eigenvector file: one line per vertex, k numbers per line.
Eigen::MatrixXd read_eigenvector_file(const std::filesystem::path& p, int k) {
  const auto lines = tc::read_token_lines(p);
  Eigen::MatrixXd Phi(static_cast<Eigen::Index>(lines.size()), k);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    REQUIRE(lines[i].size() == static_cast<std::size_t>(k));
    for (int c = 0; c < k; ++c)
      Phi(static_cast<Eigen::Index>(i), c) = std::stod(lines[i][static_cast<std::size_t>(c)]);
  }
  return Phi;
}

}  // namespace

TEST_SUITE("cli") {
  TEST_CASE("descry eigen: the sphere's spectrum l(l+1)/r^2, ascending, equal to the library's") {
    const double r = 2.0;  // eigenvalues scale as 1/r^2
    // 162 vertices takes the dense path, 642 the shift-invert Lanczos path.
    for (int sub : {2, 3}) {
      CAPTURE(sub);
      const descry::EigenMesh s = descry::test::icosphere(sub, r);
      const auto file = tc::write_scratch_mesh("eig_sphere" + std::to_string(sub) + ".off", s);
      const auto out = descry::test::scratch_dir() / ("eig_sphere" + std::to_string(sub) + ".txt");
      const int k = 9;
      const auto j = tc::run_cli_json("eigen " + shell_quoted(file) + " --k 9 -o " + shell_quoted(out));
      CHECK(tc::json_keys(j) == std::set<std::string>{"mesh", "vertices", "k", "mass", "eigenvalues",
                                                      "converged", "zero_multiplicity", "components",
                                                      "output"});
      CHECK(j["mesh"] == file.string());
      CHECK(j["vertices"] == num_vertices(s));
      CHECK(j["k"] == k);
      CHECK(j["mass"] == "voronoi");
      CHECK(j["converged"] == k);
      CHECK(j["zero_multiplicity"] == 1);
      CHECK(j["components"] == 1);
      CHECK(j["output"] == out.string());
      REQUIRE(j["eigenvalues"].size() == static_cast<std::size_t>(k));
      std::vector<double> lam;
      for (const auto& v : j["eigenvalues"]) lam.push_back(v.get<double>());
      for (int i = 1; i < k; ++i)
        CHECK(lam[static_cast<std::size_t>(i)] >= lam[static_cast<std::size_t>(i - 1)]);
      // 0, then l = 1 (x3) at 2/r^2, then l = 2 (x5) at 6/r^2; measured errors for l = 2: 2.3%
      // at 162 vertices, 0.6% at 642 (l = 1 is below 1e-4 on both).
      const double tol = sub == 2 ? 0.03 : 0.01;
      CHECK(std::abs(lam[0]) * 4 * std::numbers::pi * r * r < 1e-8);
      for (int i = 1; i <= 3; ++i)
        CHECK(lam[static_cast<std::size_t>(i)] == doctest::Approx(2 / (r * r)).epsilon(tol));
      for (int i = 4; i <= 8; ++i)
        CHECK(lam[static_cast<std::size_t>(i)] == doctest::Approx(6 / (r * r)).epsilon(tol));

      const descry::LaplaceBeltramiResult lib = descry::laplace_beltrami_eigs(s, {.k = k});
      for (int i = 0; i < k; ++i)
        CHECK(lam[static_cast<std::size_t>(i)] ==
              doctest::Approx(lib.eigenvalues[i]).epsilon(1e-12).scale(1e-12));
      const Eigen::MatrixXd Phi = read_eigenvector_file(out, k);
      REQUIRE(Phi.rows() == num_vertices(s));
      // Same deterministic sign convention; within an eigenspace (l = 1, 2) the basis is only
      // defined up to rotation, so compare the projectors there, the vector itself for l = 0.
      CHECK((Phi.col(0) - lib.eigenvectors.col(0)).cwiseAbs().maxCoeff() < 1e-9);
      CHECK(Phi.col(0).minCoeff() == doctest::Approx(Phi.col(0).maxCoeff()));  // constant, 1/sqrt(area)
      CHECK(Phi.col(0).minCoeff() > 0);
      for (auto [c0, n] : {std::pair{1, 3}, std::pair{4, 5}}) {
        const Eigen::MatrixXd P = Phi.middleCols(c0, n), L = lib.eigenvectors.middleCols(c0, n);
        CHECK((P * P.transpose() - L * L.transpose()).cwiseAbs().maxCoeff() < 1e-8);
      }
    }
  }

  TEST_CASE("descry eigen: barycentric mass, two components") {
    const descry::EigenMesh s = descry::test::icosphere(2);
    const auto file = tc::write_scratch_mesh("eig_unit2.off", s);
    const auto jb = tc::run_cli_json("eigen " + shell_quoted(file) + " --k 4 --mass barycentric");
    CHECK(jb["mass"] == "barycentric");
    CHECK(jb["k"] == 4);
    CHECK(jb["output"].is_null());
    REQUIRE(jb["eigenvalues"].size() == 4u);
    const auto lib = descry::laplace_beltrami_eigs(s, {.k = 4, .mass = descry::MassType::barycentric});
    for (int i = 0; i < 4; ++i)
      CHECK(jb["eigenvalues"][static_cast<std::size_t>(i)].get<double>() ==
            doctest::Approx(lib.eigenvalues[i]).epsilon(1e-12).scale(1e-12));
    CHECK(jb["eigenvalues"][1].get<double>() == doctest::Approx(2.0).epsilon(0.05));
    // The default mass is a different operator: the values differ.
    const auto jv = tc::run_cli_json("eigen " + shell_quoted(file) + " --k 4 --mass Voronoi");
    CHECK(jv["mass"] == "voronoi");
    CHECK(jv["eigenvalues"][1].get<double>() != jb["eigenvalues"][1].get<double>());

    const auto two = tc::write_scratch_mesh(
        "eig_two.off",
        descry::test::disjoint_union(descry::test::icosphere(1), descry::test::icosphere(1), {3, 0, 0}));
    const auto jt = tc::run_cli_json("eigen " + shell_quoted(two) + " --k 3");
    CHECK(jt["components"] == 2);
    CHECK(jt["zero_multiplicity"] == 2);
    CHECK(std::abs(jt["eigenvalues"][1].get<double>()) < 1e-8);
    CHECK(jt["eigenvalues"][2].get<double>() > 1.0);
  }

  TEST_CASE("descry eigen: bad input is one line, exit 1, naming the problem") {
    const auto file = tc::write_scratch_mesh("eig_tet.off", descry::test::tetrahedron());  // 4 vertices
    const std::string f = shell_quoted(file);
    tc::check_cli_error("eigen " + shell_quoted(descry::test::scratch_dir() / "missing.off"),
                        "file does not exist");
    tc::check_cli_error("eigen " + f + " --k 0", "--k: '0' is out of range (must be >= 1)");
    tc::check_cli_error("eigen " + f + " --k -2", "--k: '-2' is out of range (must be >= 1)");
    tc::check_cli_error("eigen " + f + " --k three", "--k: 'three' is not a number");
    tc::check_cli_error("eigen " + f + " --k 5", "k = 5 outside [1, #V = 4]");
    tc::check_cli_error("eigen " + f + " --mass cubic",
                        "--mass: unknown mass 'cubic' (valid: voronoi, barycentric)");
  }
}
