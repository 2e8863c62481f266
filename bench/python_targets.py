#!/usr/bin/python3
"""The Python module's targets of issue 16 (benchmarks, never run by the test suite).

    /usr/bin/python3 bench/python_targets.py --build build [--samples 3] [--batch 10000]
                                             [--law-duration 60] [--only a,b,c]

(a) rendezvous.run(Experiment 1) from Python, wall time around the call (arrays
    included: the Result's q, qd, theta_hat, tau, u are touched), against the same
    run's engine time in C++: `rendezvous run scenarios/experiment1_ideal.yaml --no-plots`
    and its summary.json wall_time_s. Target: within 1.5x.
(b) a Python law on Experiment 1 (6 robots, --law-duration s at 1 kHz): the adaptive
    law (4) as a Python callable through rendezvous.run(law=...) against a plain
    numpy RK4 of the same closed loop and law (bench/peers.py numpy_rk4, vectorised
    over the team). Target: not slower.
(c) rendezvous.run_batch of N Experiment-1 runs (60 s, summaries only, 2 threads)
    against `rendezvous sweep` of the same N seeds (2 threads, --no-plots), wall time
    of the whole command. Target: within 1.2x.

The samples of each pair are interleaved (A, B, A, B, ...) and every one is printed,
with the load average before and after: on a shared machine the spread is the
message, not the best sample. Needs the module and the CLI built in --build.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(HERE)
EXPERIMENT1 = os.path.join(SOURCE, "scenarios", "experiment1_ideal.yaml")
K_C, GAMMA = 5.0, 0.5


def adaptive_py(obs):
    """Law (4) from the observation alone (tests/python/test_law.py's)."""
    Y = obs.regressor(obs.qdd_r, obs.qd_r)
    return -K_C * obs.s + obs.qd_r + Y @ obs.theta_hat, -GAMMA * Y.T @ obs.s


def target_a(rv, cli, samples):
    sc = rv.Scenario.from_yaml(EXPERIMENT1, ["simulation.duration=60"])
    out = tempfile.mkdtemp(prefix="pytargets_a_")
    py, cpp = [], []
    for k in range(samples):
        t0 = time.perf_counter()
        r = rv.run(sc)
        arrays = (r.q, r.qd, r.theta_hat, r.tau, r.u)
        wall = time.perf_counter() - t0
        assert r.engine == "optimised" and all(a.shape[0] > 0 for a in arrays)
        py.append((wall, r.summary["wall_time_s"]))
        d = os.path.join(out, "run%d" % k)
        subprocess.run([cli, "run", EXPERIMENT1, "--set", "simulation.duration=60", "--out", d,
                        "--no-plots", "--quiet"], check=True)
        with open(os.path.join(d, "summary.json")) as f:
            cpp.append(json.load(f)["wall_time_s"])
    shutil.rmtree(out)
    print("(a) rendezvous.run(Experiment 1, 60 s) from Python vs the C++ run's engine time")
    for k in range(samples):
        print("    sample %d: Python run() %.4f s (its engine time %.4f s) | C++ engine %.4f s"
              " | ratio %.2f" % (k, py[k][0], py[k][1], cpp[k], py[k][0] / cpp[k]))


def target_b(rv, peers, samples, duration):
    import numpy as np
    sc = rv.Scenario.from_yaml(EXPERIMENT1, ["simulation.duration=%g" % duration])
    first = rv.run(sc.with_overrides("simulation.duration=0.02"), engine="reference")
    x0 = np.concatenate([first.x[0], first.theta_hat[0]], axis=1)  # (N, 7)
    theta = np.array([rb["theta"] for rb in first.summary["robots"]])
    m, i_over_l2 = theta[0]
    team = peers.Team(x0, [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 0), (0, 3), (1, 4)],
                      0.6, l=0.1, m=m, inertia=i_over_l2 * 0.1 ** 2)
    pl, npy = [], []
    for _ in range(samples):
        t0 = time.perf_counter()
        r = rv.run(sc, law=adaptive_py, record=False)
        pl.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        y, _, rdv, steps = peers.numpy_rk4(team, duration, 1e-3, 50.0)
        npy.append(time.perf_counter() - t0)
    print("(b) Python law (4) on Experiment 1, %g s at 1 kHz: rendezvous.run(law=...) vs "
          "numpy RK4 (bench/peers.py)" % duration)
    print("    rendezvous time: Python law %s s, numpy %s s; numpy steps %d"
          % (r.summary["rendezvous_time_s"], rdv, steps))
    for k in range(samples):
        print("    sample %d: Python law %.2f s | numpy RK4 %.2f s | ratio %.2f"
              % (k, pl[k], npy[k], pl[k] / npy[k]))


def target_c(rv, cli, samples, n):
    sc = rv.Scenario.from_yaml(EXPERIMENT1, ["simulation.duration=60"])
    out = tempfile.mkdtemp(prefix="pytargets_c_")
    batch, sweep = [], []
    for k in range(samples):
        t0 = time.perf_counter()
        scs = [sc.with_seed(s) for s in range(n)]
        tab = rv.run_batch(scs, threads=2)
        batch.append(time.perf_counter() - t0)
        assert len(tab) == n
        d = os.path.join(out, "sweep%d" % k)
        t0 = time.perf_counter()
        subprocess.run([cli, "sweep", EXPERIMENT1, "--set", "simulation.duration=60",
                        "--set", "sweep.seeds=%d" % n, "--set", "sweep.grid={controller.k_c: [5]}",
                        "--threads", "2", "--out", d, "--no-plots", "--quiet"], check=True)
        sweep.append(time.perf_counter() - t0)
        shutil.rmtree(d)
    shutil.rmtree(out)
    print("(c) %d runs of Experiment 1 (60 s): run_batch(threads=2) vs rendezvous sweep "
          "--threads 2" % n)
    print("    (run_batch seeds 0..N-1 through with_seed; sweep seeds derive_seed(1, r): the "
          "same work, other initial poses)")
    for k in range(samples):
        print("    sample %d: run_batch %.2f s | sweep %.2f s | ratio %.2f"
              % (k, batch[k], sweep[k], batch[k] / sweep[k]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--build", default=os.path.join(SOURCE, "build"))
    ap.add_argument("--samples", type=int, default=3)
    ap.add_argument("--batch", type=int, default=10000, help="N of target (c)")
    ap.add_argument("--law-duration", type=float, default=60.0, help="seconds of target (b)")
    ap.add_argument("--only", default="a,b,c")
    a = ap.parse_args()
    sys.path[:0] = [os.path.join(a.build, "python"), os.path.join(SOURCE, "python"), HERE]
    import rendezvous as rv
    import peers
    cli = os.path.join(a.build, "apps", "rendezvous")
    if not os.path.exists(cli):
        cli = shutil.which("rendezvous") or cli
    print("load average before: %.2f %.2f %.2f" % os.getloadavg())
    which = a.only.split(",")
    if "a" in which:
        target_a(rv, cli, a.samples)
    if "b" in which:
        target_b(rv, peers, a.samples, a.law_duration)
    if "c" in which:
        target_c(rv, cli, a.samples, a.batch)
    print("load average after: %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    main()
