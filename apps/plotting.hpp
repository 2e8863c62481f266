#pragma once

// Runs the project's plotting package (python/rendezvous_plot, docs/figures.md)
// as a child process: no shell, argv passed as is.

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

/// Runs the plotter on a run directory with extra arguments and returns its exit
/// status (or kPlotMissingDependency when no interpreter could be started).
/// The interpreter is $RENDEZVOUS_PYTHON, else /usr/bin/python3, else python3 on
/// PATH; the package is found next to the installed executable
/// (<prefix>/share/rendezvous/python) or, in a build tree, in the source tree.
int run_plotter(const std::string& dir, const std::vector<std::string>& extra_args);

}  // namespace rendezvous::cli
