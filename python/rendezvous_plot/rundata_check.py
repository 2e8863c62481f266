"""Stdlib-only check that a directory is a run output (no numpy needed)."""
import os

from . import RunDirError

REQUIRED_FILES = ("summary.json", "timeseries.csv", "robots.csv")


def check_run_dir(directory):
    """Raise RunDirError naming the first missing file."""
    if not os.path.isdir(directory):
        raise RunDirError("%s is not a rendezvous run output (not a directory)" % directory)
    for name in REQUIRED_FILES:
        if not os.path.isfile(os.path.join(directory, name)):
            raise RunDirError("%s is not a rendezvous run output (missing %s)"
                              % (directory, name))
