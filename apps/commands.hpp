#pragma once

// Shared pieces of the `rendezvous` command. Each subcommand is one function
// that registers its options on the parent CLI::App and returns how to run it;
// adding a subcommand (plot, sweep, ...) is one more such function listed in
// rendezvous_main.cpp.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace rendezvous::cli {

/// Process exit codes (docs/cli.md).
enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,        ///< unexpected internal error
  kExitInvalidInput = 2,    ///< bad YAML, scenario, --set value or command-line usage
  kExitDiverged = 3,        ///< the run diverged (non-finite or above the divergence bound)
  kExitCoincidence = 4,     ///< delta = 0 with coincidence: stop, and two robots met
  kExitOutput = 5,          ///< the output directory is not writable
  kExitPlotDependency = 6,  ///< `plot`: numpy/matplotlib (or Python) missing
  kExitInterrupted = 130,  ///< `sweep`: stopped by Ctrl-C / SIGTERM; finished runs saved (docs/sweep.md)
};

struct Subcommand {
  CLI::App* app = nullptr;
  std::function<int()> run;  ///< called after parsing when this subcommand was given
};

/// Prints "rendezvous: error: <message>" as one line on stderr.
void print_error(const std::string& message);
/// Prints "rendezvous: warning: <message>" as one line on stderr.
void print_warning(const std::string& message);

// The options that mean the same thing in every command are added by these, so
// they are spelt and described the same everywhere (docs/cli.md).

/// The SCENARIO positional (required).
CLI::Option* add_scenario_argument(CLI::App& app, std::string& path, const std::string& what);
/// --set KEY=VALUE (repeatable); `extra` is appended to the description.
CLI::Option* add_set_option(CLI::App& app, std::vector<std::string>& sets,
                            const std::string& extra = "");
/// --out DIR.
CLI::Option* add_out_option(CLI::App& app, std::string& dir, const std::string& default_text);
/// --quiet, -q.
CLI::Option* add_quiet_flag(CLI::App& app, bool& quiet, const std::string& what);
/// --no-plots. With `old_no_plot`, the former spelling --no-plot of sweep and
/// sweep-merge still works, hidden from --help, and says once that it is deprecated.
void add_no_plots_flag(CLI::App& app, bool& no_plots, const std::string& what, bool old_no_plot);

/// Throws InvalidArgument when `path` is a directory ("scenarios: is a directory,
/// expected a scenario file ..."); everything else is load_scenario's to report.
void check_scenario_file(const std::string& path);

/// The parsed subcommand's arguments CLI11 did not recognise, as one error
/// message with a "did you mean" for an option's near miss; empty when none.
std::string unknown_arguments_message(const CLI::App& subcommand);

/// Adds `--engine auto|optimised|reference` (docs/cli.md) to `app`, stored in `value`
/// (default auto). A value outside the three is a parse error (exit 2).
void add_engine_option(CLI::App& app, std::string& value);

Subcommand add_run_command(CLI::App& parent);
/// `rendezvous run`'s threads without --threads: 2 for a team of at least
/// kThreadedRunRobots robots when `cores` (std::thread::hardware_concurrency) is 2 or
/// more, else 1. The optimised engine's stages and the per-step V check are then split
/// over the two; the outputs have the same bytes for every count (docs/cli.md). The
/// threshold is where two threads began to win for planar point masses on an idle
/// 2-core machine: equal walls at 2.5 x 10^4 robots, 13 % less at 3 x 10^4, 28 % less at
/// 4 x 10^4, more time at 10^4 and 2 x 10^4 (bench/README.md, session 17).
inline constexpr std::size_t kThreadedRunRobots = 30000;
inline int run_threads(std::size_t robots, unsigned cores) {
  return robots >= kThreadedRunRobots && cores >= 2 ? 2 : 1;
}
Subcommand add_validate_command(CLI::App& parent);
Subcommand add_plot_command(CLI::App& parent);
Subcommand add_sweep_command(CLI::App& parent);
Subcommand add_sweep_merge_command(CLI::App& parent);
Subcommand add_sweep_submit_command(CLI::App& parent);  // Slurm (sweep_submit_command.cpp)
Subcommand add_sweep_status_command(CLI::App& parent);

}  // namespace rendezvous::cli
