// SPDX-License-Identifier: MPL-2.0
// descry::cli::run: the command line to every capability of the library, over a descriptor
// registry. Subcommands live in cmd_*.cpp; main.cpp runs it with descry's own descriptors.
#include "run.hpp"

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.inc"
#include "common.hpp"

namespace {
// One line, so scripts can show it as is.
int report_error(std::string msg) {
  for (char& c : msg)
    if (c == '\n' || c == '\r') c = ' ';
  std::cerr << "descry: error: " << msg << "\n";
  return 1;
}

/// The subcommand names of `app`, comma separated.
std::string subcommand_names(const CLI::App& app) {
  std::string list;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
    list += (list.empty() ? "" : ", ") + s->get_name();
  return list;
}

/// "A subcommand is required" from CLI11, said in the user's terms: the word typed where a
/// subcommand was expected (if any) and the valid names, for `descry` or a nested group (synth).
std::string missing_subcommand_message(CLI::App& app) {
  CLI::App* cur = &app;
  std::string path = "descry";
  for (;;) {
    const std::vector<CLI::App*> used = cur->get_subcommands();
    if (used.empty()) break;
    cur = used.front();
    path += " " + cur->get_name();
  }
  // The word typed in place of the subcommand: left over by `cur`, or passed up to `descry`
  // (global options fall through to it).
  std::string typed;
  for (const CLI::App* a : {static_cast<const CLI::App*>(cur), static_cast<const CLI::App*>(&app)})
    for (const std::string& r : a->remaining())
      if (typed.empty() && !r.empty() && r[0] != '-') typed = r;
  const std::string valid = " (valid: " + subcommand_names(*cur) + "; see " + path + " --help)";
  if (!typed.empty()) return path + ": unknown subcommand '" + typed + "'" + valid;
  return path + ": a subcommand is required" + valid;
}
}  // namespace

namespace descry::cli {
// The registry of this run (see sequence_common.hpp, active_registry()).
const DescriptorRegistry*& registry_slot();
}  // namespace descry::cli

int descry::cli::run(int argc, char** argv, const DescriptorRegistry& registry) {
  registry_slot() = &registry;
  CLI::App app{"descry: 3D shape descriptors for time-varying meshes"};
  app.require_subcommand(1);
  app.set_version_flag("--version", descry::version_string);
  // Global options are accepted after the subcommand too (`descry info m.off --max-memory 1G`).
  app.fallthrough();
  app.add_option("--max-memory", descry::cli::budget_state().flag,
                 "memory one request may take, e.g. 512M or 4G (default: DESCRY_MAX_MEMORY, else 2G); sizes "
                 "derived from arguments are checked against it before anything is allocated")
      ->type_name("SIZE");
  // The budget is resolved (and a malformed --max-memory or DESCRY_MAX_MEMORY refused) before
  // any subcommand runs.
  app.parse_complete_callback([] { (void)descry::cli::budget(); });
  register_all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --version
    return app.exit(e);
  } catch (const CLI::RequiredError& e) {
    if (std::string(e.what()).rfind("A subcommand", 0) == 0)
      return report_error(missing_subcommand_message(app));
    return report_error(std::string(e.what()) + " (see descry --help)");
  } catch (const CLI::ValidationError& e) {
    // Ours: "--cell: '0' is out of range (must be > 0)", already in the user's terms.
    return report_error(e.what());
  } catch (const CLI::ParseError& e) {
    // A bad flag or value is bad input like any other: the same one line and exit code 1
    // (CLI11's own codes, 105 and up, would differ per kind of mistake).
    return report_error(std::string(e.what()) + " (see descry --help)");
  } catch (const std::bad_alloc&) {
    // Last resort: every size derived from arguments is checked against the budget first, so
    // this is an allocation the machine could not satisfy below the budget.
    return report_error(
        "out of memory: an allocation failed although the request was within the memory budget "
        "of " +
        descry::ResourceBudget::human(descry::cli::budget_state().resolved
                                          ? descry::cli::budget_state().resolved->bytes
                                          : descry::ResourceBudget::default_bytes) +
        " (the machine has less free; lower the sizes or --max-memory)");
  } catch (const std::length_error& e) {
    return report_error(std::string("request too large: ") + e.what());
  } catch (const std::exception& e) {
    return report_error(e.what());
  }
  return 0;
}
