"""Figures, animation and an offline HTML report for one `rendezvous run` output.

Command line (see docs/figures.md)::

    PYTHONPATH=<prefix>/share/rendezvous/python /usr/bin/python3 -m rendezvous_plot DIR

Python API::

    from rendezvous_plot import load_run
    from rendezvous_plot.figures import build_figures
    run = load_run("out/")            # stdlib + numpy, raises RunDirError
    figs = build_figures(run)         # {"trajectories": matplotlib.figure.Figure, ...}

Importing this package does not import matplotlib; only ``figures``,
``animation`` and ``report`` do.
"""

__version__ = "0.1.0"

EXIT_OK = 0
EXIT_FAILURE = 1          # unexpected error while plotting (a bug, or unreadable numbers)
EXIT_USAGE = 2            # bad arguments, or DIR is not a (readable) run output
EXIT_MISSING_DEPENDENCY = 3  # matplotlib or numpy cannot be imported: nothing written


class RunDirError(Exception):
    """DIR is not a usable rendezvous run output. The message is one line."""


def load_run(directory):
    from .rundata import load_run as _load
    return _load(directory)


__all__ = ["load_run", "RunDirError", "__version__", "EXIT_OK", "EXIT_FAILURE",
           "EXIT_USAGE", "EXIT_MISSING_DEPENDENCY"]
