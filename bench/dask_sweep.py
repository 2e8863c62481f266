#!/usr/bin/env python3
"""A sweep through rendezvous.sweep(..., executor=client) on a dask LocalCluster,
timed, then the same sweep with the local `rendezvous sweep`, and the equality
check of tests/python/test_dask.py: runs.csv row for row apart from wall_time_s,
summary.csv byte for byte (docs/sweep.md, "From Python on a dask cluster").

    python3 bench/dask_sweep.py --exe build/apps/rendezvous --out /tmp/dask-bench

Needs the module importable (scripts/setup.sh, or PYTHONPATH=build/python:python)
and python3-distributed. Not run by the test suite.
"""
import argparse
import csv
import os
import shutil
import subprocess
import time

import distributed

import rendezvous


def rows_without_wall_time(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    k = rows[0].index("wall_time_s")
    return [r[:k] + r[k + 1:] for r in rows]


def main():
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--exe", required=True, help="the rendezvous executable (the local sweep)")
    ap.add_argument("--out", required=True, help="scratch folder (replaced)")
    ap.add_argument("--scenario", default=os.path.join(here, "scenarios", "experiment1_ideal.yaml"))
    ap.add_argument("--set", action="append", dest="overrides",
                    default=None, help="override (repeatable; default: 200 seeds of 60 s, k_c = 5)")
    ap.add_argument("--workers", type=int, default=2, help="LocalCluster worker processes")
    ap.add_argument("--shards", type=int, default=8)
    a = ap.parse_args()
    spec = a.overrides or ["simulation.duration=60", "sweep.seeds=200",
                           "sweep.grid={controller.k_c: [5]}"]
    shutil.rmtree(a.out, ignore_errors=True)
    os.makedirs(a.out)
    with distributed.LocalCluster(n_workers=a.workers, threads_per_worker=1, host="127.0.0.1",
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        t0 = time.monotonic()
        t = rendezvous.sweep(a.scenario, spec, out_dir=os.path.join(a.out, "dask"), executor=client,
                             shards=a.shards, progress=lambda d, n: print(
                                 "  %d/%d runs at %.1f s" % (d, n, time.monotonic() - t0), flush=True))
        print("dask: %d runs in %d shards on %d workers: %.1f s" % (t.total, t.shards, a.workers,
                                                                   t.wall_time_s))
    t0 = time.monotonic()
    subprocess.run([a.exe, "sweep", a.scenario] + [w for o in spec for w in ("--set", o)] +
                   ["--out", os.path.join(a.out, "local"), "--threads", str(a.workers),
                    "--no-plots", "-q"], check=True)
    print("local: rendezvous sweep --threads %d: %.1f s" % (a.workers, time.monotonic() - t0))
    d, l = (os.path.join(a.out, x) for x in ("dask", "local"))
    same_rows = rows_without_wall_time(os.path.join(d, "runs.csv")) == \
        rows_without_wall_time(os.path.join(l, "runs.csv"))
    with open(os.path.join(d, "summary.csv"), "rb") as f1, open(os.path.join(l, "summary.csv"), "rb") as f2:
        same_summary = f1.read() == f2.read()
    print("runs.csv equal apart from wall_time_s: %s; summary.csv identical: %s" % (same_rows, same_summary))
    return 0 if same_rows and same_summary else 1


if __name__ == "__main__":
    raise SystemExit(main())
