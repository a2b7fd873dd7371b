// SPDX-License-Identifier: MPL-2.0
#pragma once
// Files for the CLI tests: generated meshes written to the per-process scratch folder of
// support/temp_dir.hpp (removed at exit), output files read back, and the checks every failing
// command shares.

#include <doctest/doctest.h>

#include <algorithm>
#include <descry/core/types.hpp>
#include <descry/io/write_mesh.hpp>
#include <descry/mesh/eigen_mesh.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/cli.hpp"
#include "support/meshes.hpp"
#include "support/temp_dir.hpp"

namespace descry::test::cli {

/// Writes `mesh` to scratch_dir()/name (format by extension; coordinates round-trip exactly).
inline std::filesystem::path write_scratch_mesh(const std::string& name, const EigenMesh& mesh) {
  const auto p = scratch_dir() / name;
  write_mesh(p.string(), mesh);
  return p;
}

/// The lines of a text file, each split into whitespace-separated tokens.
inline std::vector<std::vector<std::string>> read_token_lines(const std::filesystem::path& p) {
  std::ifstream in(p);
  REQUIRE_MESSAGE(in.good(), "cannot read " << p);
  std::vector<std::vector<std::string>> lines;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<std::string> toks;
    std::string t;
    while (ls >> t) toks.push_back(t);
    lines.push_back(std::move(toks));
  }
  return lines;
}

/// The keys of a JSON object, sorted.
inline std::set<std::string> json_keys(const nlohmann::json& j) {
  std::set<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

/// Runs `args` (stderr captured too) and checks the contract for bad input: exit status 1 and
/// exactly one line, `descry: error: ...`, that contains `needle`.
inline void check_cli_error(const std::string& args, const std::string& needle) {
  CAPTURE(args);
  const CliRun r = run_command(cli_executable() + " " + args + " 2>&1");
  CAPTURE(r.out);
  CHECK(r.status == 1);
  CHECK(r.out.rfind("descry: error: ", 0) == 0);
  CHECK(r.out.find(needle) != std::string::npos);
  CHECK(std::count(r.out.begin(), r.out.end(), '\n') == 1);
}

/// Runs `args` with --json and returns the parsed object; requires exit status 0.
inline nlohmann::json run_cli_json(const std::string& args) {
  CAPTURE(args);
  const CliRun r = run_command(cli_executable() + " " + args + " --json");
  CAPTURE(r.out);
  REQUIRE(r.status == 0);
  nlohmann::json j = nlohmann::json::parse(r.out, nullptr, false);
  REQUIRE_FALSE(j.is_discarded());
  REQUIRE(j.is_object());
  return j;
}

}  // namespace descry::test::cli
