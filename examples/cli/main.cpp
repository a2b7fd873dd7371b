// SPDX-License-Identifier: MPL-2.0
// descry: the command line to every capability of the library. Subcommands live in cmd_*.hpp.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "common.hpp"
#include "commands.inc"

int main(int argc, char** argv) {
  CLI::App app{"descry: 3D shape descriptors for time-varying meshes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", descry::version_string);
  register_all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    // One line, so scripts can show it as is.
    std::string msg = e.what();
    for (char& c : msg)
      if (c == '\n') c = ' ';
    std::cerr << "descry: error: " << msg << "\n";
    return 1;
  }
  return 0;
}
