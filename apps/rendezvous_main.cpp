// `rendezvous`: run and check scenarios of bearing-only adaptive rendezvous
// (docs/cli.md). A thin shell: parse, build, run, map the outcome to an exit code.

#include <cstdio>
#include <exception>
#include <new>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "rendezvous/error.hpp"
#include "rendezvous/io/printable.hpp"
#include "rendezvous/io/run_output.hpp"
#include "rendezvous/io/scenario.hpp"

#ifndef RENDEZVOUS_VERSION
#define RENDEZVOUS_VERSION "unknown"
#endif

#ifdef RENDEZVOUS_WITH_JEMALLOC
// jemalloc's options, read at its first allocation (apps/CMakeLists.txt): its memory on
// transparent huge pages (madvise(MADV_HUGEPAGE)), so a large run takes a fault per 2 MiB
// instead of per 4 KiB. MALLOC_CONF in the environment still adds to or overrides it.
extern "C" {
const char* malloc_conf = "thp:always,metadata_thp:auto";
}
#endif

namespace rendezvous::cli {

void print_error(const std::string& message) {
  std::string line = message;
  for (char& c : line) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  std::fflush(stdout);
  // Escaped and capped: an echoed value may be megabytes or raw binary.
  std::cerr << "rendezvous: error: " << rendezvous::printable(line, 2000) << std::endl;
}

void print_warning(const std::string& message) {
  std::fflush(stdout);
  std::cerr << "rendezvous: warning: " << message << std::endl;
}

void add_engine_option(CLI::App& app, std::string& value) {
  value = "auto";
  app.add_option("--engine", value,
                 "auto (default): the optimised engine when it supports the scenario, else the "
                 "reference, said in one stderr line; optimised: fail when it does not; "
                 "reference: the plain reference Simulator")
      ->check(CLI::IsMember({"auto", "optimised", "reference"}))
      ->type_name("KIND");
}

namespace {

int run_main(int argc, char** argv) {
  CLI::App app{
      "Bearing-only adaptive rendezvous of networked Euler-Lagrange robots.\n"
      "Exit codes: 0 ok, 1 internal error, 2 invalid input, 3 diverged,\n"
      "4 coincidence stop, 5 output not writable, 6 plotting dependency missing,\n"
      "130 sweep interrupted (docs/cli.md).",
      "rendezvous"};
  app.set_version_flag("--version", std::string("rendezvous ") + RENDEZVOUS_VERSION);
  app.require_subcommand(1);
  app.fallthrough(false);

  // One entry per subcommand; a new one (plot, sweep) is one more function.
  const std::vector<Subcommand> commands = {
      add_run_command(app),          add_validate_command(app),    add_plot_command(app),
      add_sweep_command(app),        add_sweep_merge_command(app), add_sweep_submit_command(app),
      add_sweep_status_command(app),
  };

  // Arguments a subcommand does not know are collected, not rejected by CLI11, so
  // that the error can name the near miss ("did you mean --no-plots?").
  for (const Subcommand& c : commands) c.app->allow_extras();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
      return app.exit(e);  // --help, --version: printed on stdout
    }
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string known;
      for (const Subcommand& c : commands) {
        if (!known.empty()) known += ", ";
        known += c.app->get_name();
      }
      print_error(std::string("unknown subcommand '") + argv[1] + "' (expected one of: " + known +
                  "; see rendezvous --help)");
      return kExitInvalidInput;
    }
    print_error(std::string(e.what()) + " (see rendezvous --help)");
    return kExitInvalidInput;
  }
  for (const Subcommand& c : commands) {
    if (!c.app->parsed()) continue;
    if (const std::string unknown = unknown_arguments_message(*c.app); !unknown.empty()) {
      print_error(unknown);
      return kExitInvalidInput;
    }
    return c.run();
  }
  print_error("no subcommand given (see rendezvous --help)");
  return kExitInvalidInput;
}

}  // namespace
}  // namespace rendezvous::cli

int main(int argc, char** argv) {
  using namespace rendezvous::cli;
  try {
    return run_main(argc, argv);
  } catch (const rendezvous::OutputError& e) {
    print_error(e.what());
    return kExitOutput;
  } catch (const rendezvous::InvalidArgument& e) {  // includes ScenarioError
    print_error(e.what());
    return kExitInvalidInput;
  } catch (const std::bad_alloc&) {
    print_error(
        "out of memory (a scenario whose limits were raised may ask for more than this "
        "machine has; see limits in docs/scenario-format.md)");
    return kExitInternal;
  } catch (const std::exception& e) {
    print_error(std::string("internal error: ") + e.what());
    return kExitInternal;
  } catch (...) {
    print_error("internal error: unknown exception");
    return kExitInternal;
  }
}
