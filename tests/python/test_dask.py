"""rendezvous.sweep(..., executor=client) on a dask.distributed LocalCluster of two
worker processes (loopback, no dashboard): the shards of sweep-submit run on the
workers, a failed shard is named and resumed alone, and the merged sweep equals a
local `rendezvous sweep` of the same spec (runs.csv row for row apart from
wall_time_s, summary.csv byte for byte), as tests/slurm/slurm_sweep_test.py checks
for the Slurm path. Needs Debian's python3-distributed (scripts/setup.sh)."""
import os
import subprocess
import sys
import time

import numpy as np
import pytest

import rendezvous
from conftest import cli, read_csv, scenario_path

# The sweep of tests/slurm/slurm_sweep_test.py: 3 gains x 4 seeds = 12 runs.
SWEEP = ["simulation.duration=4", "sweep.seeds=4", "sweep.grid={controller.k_c: [2, 5, 8]}"]


@pytest.fixture(scope="module")
def client():
    import distributed
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       host="127.0.0.1", dashboard_address=None,
                                       silence_logs=40)
    c = distributed.Client(cluster)
    try:
        yield c
    finally:
        c.close()
        cluster.close()


def rows_without_wall_time(path):
    header, rows = read_csv(path)
    k = header.index("wall_time_s")
    return [header[:k] + header[k + 1:]] + [r[:k] + r[k + 1:] for r in rows]


def test_failed_shard_is_named_resumed_alone_and_the_merge_equals_a_local_sweep(client, tmp_path):
    exp1 = scenario_path("experiment1_ideal.yaml")
    out = tmp_path / "dask-sweep"
    (out / "shards").mkdir(parents=True)
    blocker = out / "shards" / "3"
    blocker.write_text("")  # shard 3's output directory is a plain file: it fails
    calls = []
    t0 = time.monotonic()
    with pytest.raises(rendezvous.ShardFailed) as err:
        rendezvous.sweep(exp1, SWEEP, out_dir=out, executor=client, shards=4, resume=True,
                         progress=lambda d, t: calls.append((d, t)))
    t_first = time.monotonic() - t0
    msg = str(err.value)
    assert len(msg.splitlines()) == 1, msg
    assert msg.startswith("sweep: shard 3 of 4 failed: SweepError: "), msg
    assert "cannot create the output directory" in msg and "resume=True" in msg, msg
    assert (err.value.shard, err.value.count) == (3, 4)
    # the three other shards finished (3 runs each) and were reported; nothing merged
    assert calls[0] == (0, 12) and calls[-1] == (9, 12) and len(calls) == 4, calls
    for k in "124":
        _, rows = read_csv(out / "shards" / k / "runs.csv")
        assert len(rows) == 3, (k, rows)
    assert not (out / "runs.csv").exists()
    stamps = {k: os.stat(out / "shards" / k / "journal.txt").st_mtime_ns for k in "124"}

    blocker.unlink()
    calls.clear()
    t0 = time.monotonic()
    table = rendezvous.sweep(exp1, SWEEP, out_dir=out, executor=client, shards=4, resume=True,
                             progress=lambda d, t: calls.append((d, t)))
    t_second = time.monotonic() - t0
    assert calls == [(9, 12), (12, 12)], calls
    assert (table.ran, table.shards, table.total, table.done, table.complete) == (3, 4, 12, 12, True)
    for k in "124":
        assert os.stat(out / "shards" / k / "journal.txt").st_mtime_ns == stamps[k], \
            "shard %s was run again by resume=True" % k

    local = tmp_path / "local-sweep"
    cli("sweep", exp1, *[a for o in SWEEP for a in ("--set", o)], "--out", local,
        "--threads", "1", "--no-plots", "-q")
    merged_rows = rows_without_wall_time(out / "runs.csv")
    assert len(merged_rows) == 13 and merged_rows == rows_without_wall_time(local / "runs.csv")
    assert (out / "summary.csv").read_bytes() == (local / "summary.csv").read_bytes()
    assert list(table["run_id"]) == list(range(12))
    assert table.summary_table == rendezvous.sweep(exp1, SWEEP, threads=1, progress=None).summary_table
    print("dask: 12 runs in 4 shards on 2 workers; first pass (shard 3 failing) %.1f s, "
          "resume (shard 3 + merge) %.1f s; runs.csv == local (wall_time_s aside), "
          "summary.csv identical" % (t_first, t_second))


def test_a_fresh_sweep_equals_the_local_one_and_refuses_a_used_out_dir(client, tmp_path):
    exp1 = scenario_path("experiment1_ideal.yaml")
    spec = ["simulation.duration=2", "sweep.seeds=3"]  # 3 runs
    t = rendezvous.sweep(exp1, spec, out_dir=tmp_path / "d", executor=client, progress=None)
    assert t.shards == 2 and t.ran == 3  # default: one shard per worker thread
    local = rendezvous.sweep(exp1, spec, threads=1, progress=None)
    for key in local.keys():
        if key != "wall_time":  # NaN (e.g. rendezvous_time of a run that never met) equals NaN
            np.testing.assert_array_equal(np.asarray(t[key]), np.asarray(local[key]), err_msg=key)
    with pytest.raises(rendezvous.SweepError, match="already holds a sweep; pass resume=True"):
        rendezvous.sweep(exp1, spec, out_dir=tmp_path / "d", executor=client, progress=None)
    with pytest.raises(rendezvous.SweepError, match=r"shards: expected 1 <= N <= 3 .*got 4"):
        rendezvous.sweep(exp1, spec, executor=client, shards=4, progress=None)
    # resuming with another shard count: the journals say so
    with pytest.raises(rendezvous.SweepError, match="belongs to another sweep or shard"):
        rendezvous.sweep(exp1, spec, out_dir=tmp_path / "d", executor=client, shards=3,
                         resume=True, progress=None)


def test_an_executor_that_is_not_a_client_or_dask_missing_is_one_clear_error(tmp_path):
    exp1 = scenario_path("experiment1_ideal.yaml")
    with pytest.raises(TypeError, match="executor must be a dask.distributed Client, got object"):
        rendezvous.sweep(exp1, ["sweep.seeds=2"], executor=object(), progress=None)
    # Without dask.distributed (an import that fails): one line naming the package.
    code = ("import sys; sys.modules['distributed'] = None\n"
            "import rendezvous\n"
            "try:\n"
            "    rendezvous.sweep(%r, ['sweep.seeds=2'], executor=object(), progress=None)\n"
            "except ImportError as e:\n"
            "    print(e)\n" % exp1)
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert p.stdout == ("sweep: executor= needs dask.distributed, which is not installed "
                        "(Debian: apt-get install python3-distributed)\n"), p.stdout + p.stderr
