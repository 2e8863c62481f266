#pragma once

// Runs the project's plotting package (python/rendezvous_plot, docs/figures.md)
// as a child process: no shell, argv passed as is.

#include <csignal>
#include <string>
#include <vector>

namespace rendezvous::cli {

/// Exit codes of `python3 -m rendezvous_plot` (docs/figures.md).
enum PlotExit : int {
  kPlotOk = 0,
  kPlotFailed = 1,
  kPlotBadInput = 2,
  kPlotMissingDependency = 3,
};

/// Runs `python3 -m <module> DIR <extra_args>` for a module of the plotting package
/// and returns its exit status (or kPlotMissingDependency when no interpreter could
/// be started). The interpreter is $RENDEZVOUS_PYTHON, else /usr/bin/python3, else
/// python3 on PATH; the package is found in $RENDEZVOUS_PLOT_PYTHONPATH (or the
/// older name $RENDEZVOUS_PYTHONPATH), else next to the installed executable
/// (<prefix>/${RENDEZVOUS_PYTHON_INSTALL_DIR}, share/rendezvous/python by default),
/// else, for a build-tree binary, in the source tree. When `stop` becomes non-zero
/// while it waits (a signal handler sets it), the child is sent SIGTERM.
int run_plot_module(const std::string& module, const std::string& dir,
                    const std::vector<std::string>& extra_args,
                    const volatile std::sig_atomic_t* stop = nullptr);

/// run_plot_module("rendezvous_plot", ...): a run directory's figures and report.
int run_plotter(const std::string& dir, const std::vector<std::string>& extra_args,
                const volatile std::sig_atomic_t* stop = nullptr);

}  // namespace rendezvous::cli
