#!/usr/bin/env python3
"""A sweep through a real single-node Slurm cluster (docs/sweep.md, "Slurm").

Starts the cluster of slurm_cluster.py, then:
  1. bad input: no sbatch on PATH, a bad shard count, a partition the cluster
     lacks: one error line each, exit status 2, nothing queued;
  2. --dry-run writes the three batch scripts and submits nothing;
  3. submits 12 runs as 4 array tasks with shard 3 made to fail (its output
     directory is a plain file), waits: shards 1, 2, 4 done, 3 failed with its error
     in the report, the merge job cancelled (afterok), nothing merged;
  4. --resume resubmits shard 3 alone; the merge job then writes DIR/runs.csv;
  5. DIR/runs.csv equals a local `rendezvous sweep` of the same sweep row for row
     apart from wall_time_s, and summary.csv byte for byte;
  6. a cancelled task: with the partition down the jobs wait, shard 2 is cancelled
     (scancel), the partition comes back: sweep-status names shard 2 as failed,
     the merge job is cancelled (afterok) and nothing merged, --resume reruns shard 2 alone and merges.
DIR and the job names hold blanks, '#' and '%' (quoted in the #SBATCH lines).
The cluster and every process it started are stopped, whatever happens.
Exit 77 (ctest: skipped) only when this machine cannot start slurmd.
"""

import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from slurm_cluster import CannotStart, SlurmCluster  # noqa: E402

SKIP = 77


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True, help="the rendezvous executable")
    ap.add_argument("--source", required=True, help="the source tree (scenarios/)")
    ap.add_argument("--workdir", required=True, help="scratch directory (the sweep's --out)")
    a = ap.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    t0 = time.monotonic()
    try:
        cluster = SlurmCluster(cpus=2).__enter__()
    except CannotStart as e:
        print(f"SKIPPED: this machine cannot start a Slurm cluster: {e}")
        return SKIP
    try:
        print(f"cluster up in {time.monotonic() - t0:.1f} s ({cluster.root})")
        check_sweep(cluster, a)
    finally:
        cluster.stop()
    print(f"PASS in {time.monotonic() - t0:.1f} s")
    return 0


def run(cluster, args, expect=0, env=None):
    r = subprocess.run(args, env=env or cluster.env, capture_output=True, text=True, timeout=120)
    print("$ " + " ".join(args) + f"  -> {r.returncode}\n" + r.stdout + r.stderr, end="", flush=True)
    if r.returncode != expect:
        raise AssertionError(f"exit {r.returncode}, expected {expect}: {' '.join(args)}")
    return r


def one_error_line(r, *needles):
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rendezvous: error: "), r.stderr
    for n in needles:
        assert n in lines[0], f"{n!r} not in {lines[0]!r}"


def rows_without_wall_time(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    k = rows[0].index("wall_time_s")
    return [r[:k] + r[k + 1:] for r in rows]


def queue(cluster):
    return subprocess.run(["squeue", "-h", "-o", "%i %T"], env=cluster.env, capture_output=True,
                          text=True).stdout.strip()


def check_sweep(cluster, a):
    exe = a.exe
    scenario = os.path.join(a.source, "scenarios", "experiment1_ideal.yaml")
    sweep = ["--set", "simulation.duration=4", "--set", "sweep.seeds=4",
             "--set", "sweep.grid={controller.k_c: [2, 5, 8]}"]  # 12 runs
    out = os.path.join(a.workdir, "slurm sweep #1 (50%)")
    base = [exe, "sweep-submit", scenario, *sweep]
    submit = base + ["--out", out, "--shards", "4", "--no-plots", "--job-name", "rv test"]

    # 1. bad input: one line, exit 2, nothing queued
    no_sbatch = dict(cluster.env, PATH=tempfile.mkdtemp(dir=a.workdir))
    r = run(cluster, [os.path.abspath(exe)] + submit[1:], expect=2, env=no_sbatch)
    one_error_line(r, "sbatch not found on PATH")
    one_error_line(run(cluster, base + ["--out", out, "--shards", "13"], expect=2),
                   "--shards", "got 13")
    one_error_line(run(cluster, base + ["--out", out, "--shards", "0", "--probe-runs", "0"],
                       expect=2), "--probe-runs 0")
    r = run(cluster, submit + ["--partition", "nosuchpartition"], expect=2)
    one_error_line(r, "sbatch rejected the job array", "nosuchpartition")
    assert queue(cluster) == "", queue(cluster)
    shutil.rmtree(out)

    # 2. dry run: scripts, no jobs, no submission record
    r = run(cluster, submit + ["--dry-run"])
    for s in ("shards.sbatch", "merge.sbatch", "report.sbatch", "scenario.yaml"):
        assert os.path.isfile(os.path.join(out, "slurm", s)), s
    script = open(os.path.join(out, "slurm", "shards.sbatch")).read()
    assert "#SBATCH --array=1-4\n" in script and '--shard "${SLURM_ARRAY_TASK_ID}/4"' in script, script
    assert '#SBATCH --job-name="rv test"\n' in script, script
    assert '#SBATCH --output="%s/slurm/logs/shard-%%a-%%A.out"\n' % out.replace("%", "%%") in script, script
    assert not os.path.exists(os.path.join(out, "slurm", "submission.txt"))
    assert queue(cluster) == ""

    # 3. submit with shard 3 made to fail: its --out is a plain file
    os.makedirs(os.path.join(out, "shards"), exist_ok=True)
    blocker = os.path.join(out, "shards", "3")
    open(blocker, "w").close()
    t_submit = time.monotonic()
    run(cluster, submit)
    r = run(cluster, [exe, "sweep-status", out, "--wait", "--poll", "0.5"])
    t_first = time.monotonic() - t_submit
    status = r.stdout
    lines = {l.split()[0]: l for l in status.splitlines() if l[:5].strip().isdigit()}
    for k in ("1", "2", "4"):
        assert " done " in lines[k], lines[k]
    assert " failed " in lines["3"] and "cannot create the output directory" in lines["3"], lines["3"]
    assert "3 done, 0 running, 0 pending, 1 failed" in status, status
    assert "merged: no" in status and not os.path.exists(os.path.join(out, "runs.csv"))
    report = open(os.path.join(out, "slurm", "report.txt")).read()
    assert " failed " in report and "cannot create the output directory" in report, report
    journals = {k: os.stat(os.path.join(out, "shards", k, "journal.txt")).st_mtime_ns for k in "124"}

    # 4. resume: shard 3 alone, then the merge
    os.remove(blocker)
    t_resume = time.monotonic()
    run(cluster, base + ["--out", out, "--resume", "--no-plots"])
    record = open(os.path.join(out, "slurm", "submission.txt")).read().splitlines()
    assert record[0].endswith(" shards 4 runs 12"), record
    arrays = [l for l in record if l.startswith("array ")]
    assert len(arrays) == 2 and arrays[0].endswith(" 1-4") and arrays[1].endswith(" 3"), record
    status = run(cluster, [exe, "sweep-status", out, "--wait", "--poll", "0.5"]).stdout
    t_second = time.monotonic() - t_resume
    assert "4 done, 0 running, 0 pending, 0 failed" in status, status
    assert "merged: 12 of 12 runs" in status, status
    for k in "124":
        assert os.stat(os.path.join(out, "shards", k, "journal.txt")).st_mtime_ns == journals[k], \
            f"shard {k} was rerun by --resume"
    r = run(cluster, base + ["--out", out, "--resume"])
    assert "nothing to submit" in r.stdout

    # 5. the same rows as one machine
    local = os.path.join(a.workdir, "local-sweep")
    run(cluster, [exe, "sweep", scenario, *sweep, "--out", local, "--threads", "1", "--no-plots", "-q"])
    merged_rows = rows_without_wall_time(os.path.join(out, "runs.csv"))
    local_rows = rows_without_wall_time(os.path.join(local, "runs.csv"))
    assert len(merged_rows) == 13 and merged_rows == local_rows, "merged runs.csv differs from the local sweep"
    assert open(os.path.join(out, "summary.csv")).read() == open(os.path.join(local, "summary.csv")).read()
    print(f"equal: 12 rows of {out}/runs.csv == {local}/runs.csv (wall_time_s aside), summary.csv identical; "
          f"first submission (4 tasks, 1 failing) {t_first:.1f} s, resume (1 task + merge) {t_second:.1f} s")

    # 6. a cancelled task (scancel while the partition is down, so that it has not run)
    cancelled = os.path.join(a.workdir, "cancelled sweep")
    csubmit = base + ["--out", cancelled, "--shards", "4", "--no-plots", "--job-name", "rv cancel"]
    partition = f"PartitionName={cluster.partition}"
    run(cluster, ["scontrol", "update", partition, "State=DOWN"])
    try:
        array = run(cluster, csubmit + ["-q"]).stdout.strip()
        assert array.isdigit(), array
        run(cluster, ["scancel", f"{array}_2"])
    finally:
        run(cluster, ["scontrol", "update", partition, "State=UP"])
    t_cancel = time.monotonic()
    status = run(cluster, [exe, "sweep-status", cancelled, "--wait", "--poll", "0.5"]).stdout
    lines = {l.split()[0]: l for l in status.splitlines() if l[:5].strip().isdigit()}
    # The journal decides: shard 2 was submitted, holds none of its runs and is no
    # longer queued. Its Slurm state is not asserted: this cluster keeps no
    # accounting, and its controller did not list the task cancelled while pending
    # (nor the failed task of step 3) in `squeue -t all` (seen with Debian's Slurm 22.05).
    assert " failed " in lines["2"] and f"{array}_2" in lines["2"], lines["2"]
    for k in ("1", "3", "4"):
        assert " done " in lines[k], lines[k]
    assert "3 done, 0 running, 0 pending, 1 failed" in status and " CANCELLED; merged: no" in status, status
    assert "resubmit the unfinished shards" in status, status
    run(cluster, base + ["--out", cancelled, "--resume", "--no-plots"])
    status = run(cluster, [exe, "sweep-status", cancelled, "--wait", "--poll", "0.5"]).stdout
    t_cancel = time.monotonic() - t_cancel
    assert "4 done, 0 running, 0 pending, 0 failed" in status and "merged: 12 of 12 runs" in status, status
    arrays = [l for l in open(os.path.join(cancelled, "slurm", "submission.txt")) if l.startswith("array ")]
    assert len(arrays) == 2 and arrays[1].split()[2] == "2", arrays
    assert rows_without_wall_time(os.path.join(cancelled, "runs.csv")) == local_rows
    print(f"cancelled: shard 2 ({array}_2) cancelled, reported failed, resumed alone and merged in "
          f"{t_cancel:.1f} s; its runs.csv equals the local sweep's")


if __name__ == "__main__":
    sys.exit(main())
