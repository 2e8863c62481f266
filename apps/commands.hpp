#pragma once

// Shared pieces of the `rendezvous` command. Each subcommand is one function
// that registers its options on the parent CLI::App and returns how to run it;
// adding a subcommand (plot, sweep, ...) is one more such function listed in
// rendezvous_main.cpp.

#include <functional>
#include <string>

#include <CLI/CLI.hpp>

namespace rendezvous::cli {

/// Process exit codes (docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,      ///< unexpected internal error
  kExitInvalidInput = 2,  ///< bad YAML, scenario, --set value or command-line usage
  kExitDiverged = 3,      ///< the run diverged (non-finite or above the divergence bound)
  kExitCoincidence = 4,   ///< delta = 0 with coincidence: stop, and two robots met
  kExitOutput = 5,        ///< the output directory is not writable
  kExitPlotDependency = 6,  ///< `plot`: numpy/matplotlib (or Python) missing
  kExitInterrupted = 130,   ///< `sweep`: stopped by Ctrl-C / SIGTERM; finished runs saved (docs/sweep.md)
};

struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;  ///< called after parsing when this subcommand was given
};

/// Prints "rendezvous: error: <message>" as one line on stderr.
void print_error(const std::string& message);

/// Adds `--engine auto|optimised|reference` (docs/cli.md) to `app`, stored in `value`
/// (default auto). A value outside the three is a parse error (exit 2).
void add_engine_option(CLI::App& app, std::string& value);

Subcommand add_run_command(CLI::App& parent);
Subcommand add_validate_command(CLI::App& parent);
Subcommand add_plot_command(CLI::App& parent);
Subcommand add_sweep_command(CLI::App& parent);
Subcommand add_sweep_merge_command(CLI::App& parent);

}  // namespace rendezvous::cli
