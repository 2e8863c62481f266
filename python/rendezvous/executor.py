"""A sweep's shards on a dask.distributed Client (docs/python.md, "On a cluster").

The layout and the two steps are those of ``rendezvous sweep-submit`` (docs/sweep.md,
"Slurm"), bound from C++ rather than rewritten: shard K of N runs on a worker as
``rendezvous sweep --shard K/N --out OUT/shards/K --resume`` does (run_sweep), and
once every shard is done the client merges ``OUT/shards/1 .. N`` into OUT as
``rendezvous sweep-merge`` does (merge_sweeps). OUT must therefore be a folder every
worker and the client see (a shared filesystem; any folder for a LocalCluster).
"""
import os
import time
import uuid

import _rendezvous as _core

from .scenario import SweepError


class ShardFailed(RuntimeError):
    """A shard of a sweep run on an executor failed. ``shard`` and ``count`` name it
    (K of N); the worker's exception is the ``__cause__``. The other shards' finished
    runs stay in out_dir, and ``resume=True`` reruns only the unfinished shards."""

    def __init__(self, message, shard, count):
        super().__init__(message)
        self.shard = shard
        self.count = count


def run_shard(origin, text, overrides, out_dir, index, count, threads, reference_only):
    """Runs on a worker: shard ``index`` of ``count`` into out_dir/shards/index,
    continuing its journal if an earlier attempt left one. Returns its counts."""
    return _core.sweep_shard(origin, text, list(overrides), out_dir, index, count, threads,
                             reference_only)


def _distributed():
    try:
        import distributed
    except ImportError:
        raise ImportError("sweep: executor= needs dask.distributed, which is not installed "
                          "(Debian: apt-get install python3-distributed)") from None
    return distributed


def _first_line(exc):
    lines = [l for l in str(exc).splitlines() if l.strip()]
    return "%s: %s" % (type(exc).__name__, lines[0]) if lines else type(exc).__name__


def sweep_on(client, path, text, overrides, out_dir, shards, threads, resume, reference_only,
             report, keeps_runs):
    """Runs the sweep's shards on ``client`` and merges them into out_dir; returns
    what ``_core.sweep`` returns. ``report(done, total)`` (or None) is called once
    at the start and after each finished shard. ``keeps_runs``: out_dir outlives the
    call (the message of a failure then says how to resume)."""
    distributed = _distributed()
    if not isinstance(client, distributed.Client):
        raise TypeError("sweep: executor must be a dask.distributed Client, got %s"
                        % type(client).__name__)
    t0 = time.monotonic()
    spec = _core.sweep_spec(path, text, overrides)
    runs = spec["runs"]
    if shards is None:
        shards = max(1, min(runs, sum(client.nthreads().values())))
    if not isinstance(shards, int) or isinstance(shards, bool) or not 1 <= shards <= runs:
        raise SweepError("shards: expected 1 <= N <= %d (the sweep's runs), got %r" % (runs, shards))
    shard_root = os.path.join(out_dir, "shards")
    if not resume and (os.path.exists(os.path.join(out_dir, "journal.txt"))
                       or (os.path.isdir(shard_root) and os.listdir(shard_root))):
        raise SweepError("%s already holds a sweep; pass resume=True to continue it, or choose "
                         "another out_dir" % out_dir)
    # The journals as sweep-submit --resume reads them: a shard of another sweep or
    # shard count is an error, a complete shard is not run again.
    states = _core.sweep_shard_states(out_dir, spec["fingerprint"], shards, runs)
    done = {k: d for k, _, d in states}
    unfinished = [k for k, n, d in states if d < n]
    if report:
        report(sum(done.values()), runs)
    token = uuid.uuid4().hex[:8]
    futures = {}
    for k in unfinished:
        f = client.submit(run_shard, path, spec["base_text"], list(overrides), out_dir, k, shards,
                          threads, reference_only, pure=False,
                          key="rendezvous-shard-%d-of-%d-%s" % (k, shards, token))
        futures[f] = k
    failed, ran = [], 0
    try:
        for f in distributed.as_completed(list(futures)):
            k = futures[f]
            if f.status != "finished":
                exc = f.exception() if f.status == "error" else None
                failed.append((k, exc if exc is not None else RuntimeError("task " + f.status)))
                continue
            r = f.result()
            journal = os.path.join(out_dir, "shards", str(k), "journal.txt")
            if not os.path.exists(journal):
                failed.append((k, SweepError(
                    "finished on a worker, but %s is not visible here: out_dir must be on a "
                    "filesystem the workers and this process share" % journal)))
                continue
            ran += r["ran"]
            done[k] = r["done"]
            if report:
                report(sum(done.values()), runs)
    except BaseException:
        client.cancel(list(futures))
        raise
    if failed:
        failed.sort(key=lambda kv: kv[0])
        k, exc = failed[0]
        others = [str(j) for j, _ in failed[1:]]
        msg = "sweep: shard %d of %d failed: %s" % (k, shards, _first_line(exc))
        if others:
            msg += " (shards %s failed too)" % ", ".join(others)
        if keeps_runs:
            msg += "; the other shards' runs are kept in %s, resume=True reruns the unfinished" % out_dir
        raise ShardFailed(msg, k, shards) from exc
    out = _core.sweep_merge(out_dir, shards)
    out["ran"] = ran
    out["shards"] = shards
    out["wall_time_s"] = time.monotonic() - t0
    return out
