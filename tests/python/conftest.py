"""Shared fixtures of the rendezvous Python module's tests (tests/python/CMakeLists.txt
sets the environment: the CLI, the source tree and the module's build folder)."""
import csv
import os
import subprocess

import numpy as np
import pytest

SOURCE_DIR = os.environ.get("RENDEZVOUS_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(
                                os.path.abspath(__file__)))))
CLI = os.environ.get("RENDEZVOUS_CLI", "")
SCENARIOS = os.path.join(SOURCE_DIR, "scenarios")


def scenario_path(name):
    return os.path.join(SCENARIOS, name)


def cli(*args, check=True):
    """Runs the rendezvous command line; returns the CompletedProcess."""
    if not CLI:
        pytest.skip("RENDEZVOUS_CLI not set (the CLI target is not built)")
    p = subprocess.run([CLI] + [str(a) for a in args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError("rendezvous %s failed (%d): %s" % (args, p.returncode, p.stderr))
    return p


def cli_error_line(*args):
    """The CLI's one error line without its 'rendezvous: error: ' prefix."""
    p = cli(*args, check=False)
    assert p.returncode == 2, (p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1, p.stderr
    prefix = "rendezvous: error: "
    assert lines[0].startswith(prefix), lines[0]
    return lines[0][len(prefix):]


def read_csv(path):
    """header, rows (lists of strings) of a CSV file."""
    with open(path, newline="") as f:
        r = csv.reader(f)
        header = next(r)
        return header, [row for row in r if row]


def csv_column(header, rows, name):
    """A numeric column as float64; empty cells are NaN (docs/file-formats.md)."""
    k = header.index(name)
    return np.array([float(row[k]) if row[k] != "" else np.nan for row in rows])


# A small 3-robot planar point-mass scenario, fast on every engine.
SMALL = {
    "name": "small",
    "seed": 7,
    "team": {"count": 3, "name_prefix": "pm_",
             "model": {"type": "point_mass", "dim": 2, "mass": 1.5},
             "initial": {"random": {"min": [-2.0, -2.0], "max": [2.0, 2.0],
                                    "min_separation": 0.8}},
             "theta_hat": "zeros"},
    "graph": {"type": "ring"},
    "controller": {"k_c": 5, "gamma": 0.5},
    "sensing": {"delta": 0.3},
    "integrator": {"type": "rk4", "step": 0.002},
    "simulation": {"duration": 2.0, "output_rate_hz": 25},
}


@pytest.fixture
def small():
    import copy
    return copy.deepcopy(SMALL)
