"""Many runs: batches of scenarios and Monte Carlo sweeps, with the GIL released."""
import os
import tempfile

import numpy as np

import _rendezvous as _core

from .scenario import Scenario, as_scenario


class Table:
    """Per-run summaries as columns: ``table["rendezvous_time"]`` is a numpy array
    with one entry per run (NaN where a run has no value, e.g. never reached).
    ``to_pandas()`` gives a DataFrame (2-D columns become one column per robot)."""

    def __init__(self, columns, **info):
        self.columns = {k: (v if isinstance(v, np.ndarray) else np.array(v, dtype=object))
                        for k, v in columns.items()}
        for k, v in info.items():
            setattr(self, k, v)

    def __getitem__(self, key):
        return self.columns[key]

    def __contains__(self, key):
        return key in self.columns

    def keys(self):
        return self.columns.keys()

    def __len__(self):
        return len(next(iter(self.columns.values()))) if self.columns else 0

    def to_pandas(self):
        """A pandas DataFrame, one row per run (needs pandas)."""
        import pandas as pd
        flat = {}
        for k, v in self.columns.items():
            if v.ndim == 2:
                for i in range(v.shape[1]):
                    flat["%s_%d" % (k, i)] = v[:, i]
            else:
                flat[k] = v
        return pd.DataFrame(flat)

    def __repr__(self):
        return "<rendezvous.Table %d runs: %s>" % (len(self), ", ".join(self.columns))


def progress_callback(progress, desc, unit):
    """(callback, close) for a progress= argument: None/False -> no reports; a
    callable -> called as callable(done, total); True -> a tqdm bar when tqdm is
    installed (Debian: python3-tqdm), else no reports."""
    if progress is None or progress is False:
        return None, lambda: None
    if callable(progress):
        return progress, lambda: None
    if progress is not True:
        raise TypeError("progress: expected None, a bool or a callable(done, total), got %s"
                        % type(progress).__name__)
    try:
        from tqdm import tqdm
    except ImportError:
        return None, lambda: None
    bar = tqdm(desc=desc, unit=unit)

    def update(done, total):
        if bar.total != total:
            bar.total = total
        bar.n = done
        bar.refresh()
    return update, bar.close


def _threads(threads):
    return (os.cpu_count() or 1) if threads is None else int(threads)


def run_batch(scenarios, engine="auto", threads=None, progress=True, chunk=32):
    """Runs every scenario (summary only, no time series) and returns a :class:`Table`.

    Binds ``rendezvous::run_simulations``: the runs are split into chunks of
    ``chunk`` scenarios, ``threads`` worker threads (default: all cores) take one
    chunk at a time, and ``progress`` is told (done, total) after each chunk. The
    GIL is released meanwhile, so other Python threads keep running. Results are
    in the order of ``scenarios`` and do not depend on ``threads`` or ``chunk``.

    Columns: status, message, rendezvous_reached, rendezvous_at_end,
    rendezvous_time (NaN if never), end_time, final_total_distance, final_spread,
    steps, wall_time, control_effort (NaN for the kinematic law,
    docs/file-formats.md), and (runs, robots) arrays peak_speed,
    max_theta_hat_norm.
    """
    items = [as_scenario(s)._impl for s in scenarios]
    cb, close = progress_callback(progress, "runs", "run")
    try:
        cols = _core.run_batch(items, engine, _threads(threads), int(chunk), cb)
    finally:
        close()
    return Table(cols)


def sweep(source, overrides=(), out_dir=None, threads=None, progress=True, resume=False,
          max_runs=-1, reference_only=False, executor=None, shards=None):
    """Runs a Monte Carlo sweep (docs/sweep.md) as ``rendezvous sweep`` does and
    returns its runs.csv as a :class:`Table`, in run_id order.

    ``source`` is a scenario file with a ``sweep:`` block, or a dict of the same
    keys. ``out_dir`` keeps runs.csv, journal.txt and summary.csv (default: a
    temporary folder, removed afterwards); ``resume=True`` continues an interrupted
    sweep there. The GIL is released while the runs go on ``threads`` workers
    (default: all cores); ``progress`` gets (done, total). Ctrl-C (or an exception
    in the callback) stops taking new runs; finished ones stay in out_dir.

    ``executor``: a ``dask.distributed`` Client (docs/python.md, "On a cluster").
    The sweep is then cut into ``shards`` shards (default: the client's worker
    threads, at most the runs), each run on a worker as ``rendezvous sweep --shard
    K/N --out OUT/shards/K`` with ``threads`` threads (default 1), and merged into
    out_dir as ``rendezvous sweep-merge`` does: the same rows as a local sweep.
    out_dir must be on a filesystem the workers share (the default temporary
    folder serves a LocalCluster only). ``progress`` is told after each shard; a
    failed shard raises :class:`ShardFailed` naming it, once the other shards have
    ended (``resume=True`` then reruns only the unfinished shards).

    The table's columns: run_id, point, replicate, seed, one column per grid key
    (the values as written), status, success, rendezvous_reached, rendezvous_time,
    final_spread, final_total_distance, peak_head_speed, peak_linear_speed,
    peak_angular_speed, max_theta_hat_norm, control_effort (NaN where runs.csv's
    control_effort_N2s is empty), sensing_disconnected, collisions,
    first_collision_time and min_clearance (NaN where empty), contact_time,
    safety_interventions, safety_infeasible, end_time, wall_time, overrides; its attributes grid_keys, total, done, complete,
    wall_time_s and summary_table (the per-point table the CLI prints), and with
    an executor ran and shards.
    """
    overrides = [str(o) for o in overrides]
    if isinstance(source, dict):
        import json
        path, text = "<dict>", json.dumps(source)
    elif isinstance(source, Scenario):
        raise TypeError("sweep: give the scenario file (or dict) with its sweep: block; a "
                        "resolved Scenario has none (use run_batch for a list of scenarios)")
    else:
        path, text = os.fspath(source), ""
    if executor is None and shards is not None:
        raise TypeError("sweep: shards= needs executor= (a dask.distributed Client); the "
                        "command line runs one shard with rendezvous sweep --shard K/N")
    if executor is not None and max_runs != -1:
        raise TypeError("sweep: max_runs= is not supported with executor=")
    cb, close = progress_callback(progress, "sweep", "run")
    tmp = None
    if out_dir is None:
        tmp = tempfile.TemporaryDirectory(prefix="rendezvous_sweep_")
        out_dir = tmp.name
    try:
        if executor is None:
            out = _core.sweep(path, text, overrides, os.fspath(out_dir), _threads(threads),
                              bool(resume), int(max_runs), bool(reference_only), cb)
        else:
            from .executor import sweep_on
            out = sweep_on(executor, path, text, overrides, os.path.abspath(os.fspath(out_dir)),
                           shards, 1 if threads is None else int(threads), bool(resume),
                           bool(reference_only), cb, tmp is None)
    finally:
        close()
        if tmp is not None:
            tmp.cleanup()
    info = {k: v for k, v in out.items() if k != "columns"}
    if tmp is None:
        info["out_dir"] = os.fspath(out_dir)
    return Table(out["columns"], **info)
