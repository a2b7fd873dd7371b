// SPDX-License-Identifier: MPL-2.0
#pragma once
// Running the built `descry` executable from a test: its path comes from env DESCRY_CLI (set by
// ctest for every module), output is captured through popen.

#include <doctest/doctest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace descry::test {

/// Exit status (-1 if the process did not exit normally) and captured standard output.
struct CliRun {
  int status = -1;
  std::string out;
};

/// Runs a shell command and captures its standard output; redirect stderr in `cmd` ("2>&1") to
/// capture it too.
inline CliRun run_command(const std::string& cmd) {
  CliRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

/// A path in single quotes for the shell. Built with += because GCC 12 warns falsely
/// (-Wrestrict) on short chained operator+.
inline std::string shell_quoted(const std::filesystem::path& p) {
  std::string s(1, '\'');
  s += p.string();
  s += '\'';
  return s;
}

/// The quoted path of the built `descry` executable; fails the test (never skips) when it is not
/// configured or not built.
inline std::string cli_executable() {
  const char* e = std::getenv("DESCRY_CLI");
  if (!e) FAIL("DESCRY_CLI is not set (run through ctest, or export the path of the built descry)");
  if (!std::filesystem::exists(e)) FAIL("DESCRY_CLI=" << e << " does not exist (build target descry_cli)");
  return shell_quoted(e);
}

}  // namespace descry::test
