"""Shared helpers of the plot tests.

Environment (set by tests/plots/CMakeLists.txt; every variable is optional so a
module also runs by hand with `/usr/bin/python3 -m unittest` from this folder):

  RENDEZVOUS_PLOT_PYTHONPATH  folder that holds the rendezvous_plot package
  RENDEZVOUS_PLOT_RUN_DIR     a run output directory to test against; when unset a
                              SYNTHETIC run (tests/plots/synthetic_run.py) is generated
  RENDEZVOUS_PLOT_RUN_KIND    "real" (made by the rendezvous CLI) or "synthetic"
  RENDEZVOUS_PLOT_OUT         where tests write artefacts (screenshots)
"""
import atexit
import json
import os
import shutil
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
PYTHONPATH = os.environ.get("RENDEZVOUS_PLOT_PYTHONPATH",
                            os.path.normpath(os.path.join(HERE, "..", "..", "python")))
if PYTHONPATH not in sys.path:
    sys.path.insert(0, PYTHONPATH)
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import synthetic_run  # noqa: E402

_cache = {}
_made = []


@atexit.register
def _cleanup():
    for d in _made:
        shutil.rmtree(d, ignore_errors=True)


def temp_dir(prefix="rv-plot-test-"):
    """A temporary directory removed when the test process exits."""
    d = tempfile.mkdtemp(prefix=prefix)
    _made.append(d)
    return d


def out_dir():
    d = os.environ.get("RENDEZVOUS_PLOT_OUT") or os.path.join(tempfile.gettempdir(),
                                                              "rendezvous-plot-tests")
    os.makedirs(d, exist_ok=True)
    return d


def run_dir():
    """(directory, kind) of the run the content tests use."""
    d = os.environ.get("RENDEZVOUS_PLOT_RUN_DIR")
    if d:
        return d, os.environ.get("RENDEZVOUS_PLOT_RUN_KIND", "real")
    if "synthetic" not in _cache:
        d = temp_dir("rv-synthetic-run-")
        synthetic_run.generate(d)
        _cache["synthetic"] = d
    return _cache["synthetic"], "synthetic"


def synthetic_dir(**kw):
    key = json.dumps(kw, sort_keys=True)
    if key not in _cache:
        d = temp_dir("rv-synthetic-")
        synthetic_run.generate(d, **kw)
        _cache[key] = d
    return _cache[key]


def plot_cli(args, env_extra=None, pythonpath_prefix=None):
    """Run `python -m rendezvous_plot ARGS`; returns CompletedProcess (text)."""
    env = dict(os.environ)
    pp = [PYTHONPATH]
    if pythonpath_prefix:
        pp.insert(0, pythonpath_prefix)
    env["PYTHONPATH"] = os.pathsep.join(pp)
    env.update(env_extra or {})
    return subprocess.run([sys.executable, "-m", "rendezvous_plot"] + list(args),
                          capture_output=True, text=True, env=env, timeout=600)


def load_summary(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def csv_rows(path):
    with open(path) as f:
        return sum(1 for line in f if line.strip()) - 1
