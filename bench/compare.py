#!/usr/bin/python3
"""Whole-program comparison: the project against the tools a researcher would otherwise
use, on identical scenarios, with the trajectories checked before any ratio is printed.

    /usr/bin/python3 bench/compare.py --build build-perf [--seed 1] [--duration 60]

Scenario: Experiment 1 (bench/experiment1.hpp): 6 TurtleBot3 Burgers, k_c = 5,
gamma = 0.5, a_ij = 1, delta = 0.6 m, 60 s, RK4 at 1 kHz, steps clipped to a 50 Hz grid.
The initial state is printed by the project's driver and handed to the peers.

Rows:
  fast RK4           rendezvous::fast::FastSimulator (best of --repeat runs)
  reference RK4      rendezvous::Simulator (the core library's reference path)
  numpy RK4          bench/peers.py numpy_rk4: same loop, frozen modes per step
  scipy RK45 max_step=h  solve_ivp on the same right-hand side
  adaptive (window)  before the first edge switches off the ODE is smooth, so accuracy
                     is well defined: project Dormand-Prince 5(4) (reference Simulator)
                     vs solve_ivp RK45, both rtol 1e-6 / atol 1e-9, errors against an
                     RK4 solution at h = 1e-5
  adaptive (60 s)    the same integrators over the whole run (switching included), the
                     project once with the scenario's 50 Hz output grid (which clips its
                     steps) and once with a 1 Hz grid (solve_ivp's t_eval here is 5 times)
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peers  # noqa: E402

EDGES = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 0), (0, 3), (1, 4)]


def project(build, *args):
    exe = os.path.join(build, "bench", "rendezvous_fast_run")
    out = subprocess.run([exe, *map(str, args)], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def maxdiff(a, b):
    return float(np.max(np.abs(np.asarray(a, float).reshape(-1) - np.asarray(b, float).reshape(-1))))


def pos_diff(a, b):
    """Largest head-point distance between two team states (N x 7 flattened)."""
    A = np.asarray(a, float).reshape(-1, 7)
    B = np.asarray(b, float).reshape(-1, 7)
    qa = A[:, :2] + 0.1 * np.stack([np.cos(A[:, 2]), np.sin(A[:, 2])], 1)
    qb = B[:, :2] + 0.1 * np.stack([np.cos(B[:, 2]), np.sin(B[:, 2])], 1)
    return float(np.max(np.linalg.norm(qa - qb, axis=1)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build-perf")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--repeat", type=int, default=20)
    ap.add_argument("--skip-scipy-fixed", action="store_true")
    a = ap.parse_args()
    T = a.duration
    times = [t for t in (1.0, 5.0, 10.0, 30.0, 60.0) if t <= T]
    rows, checks = [], []
    print(f"load average before: {os.getloadavg()}")

    fast = project(a.build, "--engine", "fast", "--seed", a.seed, "--duration", T,
                   "--repeat", a.repeat, "--times", ",".join(map(str, times)))
    ref = project(a.build, "--engine", "reference", "--seed", a.seed, "--duration", T,
                  "--repeat", 3, "--times", ",".join(map(str, times)))
    team = peers.Team(fast["initial"], EDGES, 0.6)
    rows.append(("fast RK4 (project)", fast["wall_s"], fast["steps"], fast["rendezvous_time"]))
    rows.append(("reference RK4 (project)", ref["wall_s"], ref["steps"], ref["rendezvous_time"]))
    d = max(maxdiff(f["state"], r["state"]) for f, r in zip(fast["samples"], ref["samples"]))
    checks.append(("fast vs reference, max |state diff| at t in %s" % times, d, 1e-9))

    t0 = time.perf_counter()
    y_np, s_np, rdv_np, steps_np = peers.numpy_rk4(team, T, 1e-3, 50.0, times)
    t_np = time.perf_counter() - t0
    rows.append(("numpy RK4 (peer)", t_np, steps_np, rdv_np))
    d = max(maxdiff(f["state"], s_np[f["t"]]) for f in fast["samples"])
    checks.append(("numpy RK4 vs fast, max |state diff|", d, 1e-9))
    checks.append(("numpy RK4 vs fast, |rendezvous time diff|",
                   abs(rdv_np - fast["rendezvous_time"]), 1e-9))

    if not a.skip_scipy_fixed:
        t0 = time.perf_counter()
        y_sp, s_sp, sol = peers.scipy_ivp(team, T, times, max_step=1e-3, rtol=1e-6, atol=1e-9)
        t_sp = time.perf_counter() - t0
        rows.append(("scipy RK45 max_step=1e-3 (peer)", t_sp, f"{sol.nfev} rhs", None))
        d = max(pos_diff(f["state"], s_sp[f["t"]]) for f in fast["samples"])
        # solve_ivp switches an edge off inside a step (the RHS sees the mode), the
        # project at the end of the step: the switching instants differ by up to h, so the
        # head points differ by about h x speed (2-3 m/s) per switch: checked at 1 cm.
        checks.append(("scipy RK45 max_step=h vs fast, max head-point distance [m]", d, 1e-2))

    # Adaptive, smooth window: before the first edge switches off (the ODE is smooth
    # there, so "same accuracy" is well defined). Seed 1 switches an edge off at once, so
    # the window uses the seed among 1..100 whose first switch comes last.
    best_seed, best_t = a.seed, -1.0
    for sd in range(1, 101):
        r = project(a.build, "--engine", "fast", "--seed", sd, "--duration", 2.0, "--repeat", 0)
        if r["first_switch_off"] > best_t:
            best_seed, best_t = sd, r["first_switch_off"]
    tw = np.floor(best_t * 50.0) / 50.0
    # no switch of either kind (an edge that starts within delta may switch on earlier)
    while tw > 0.02 and project(a.build, "--engine", "fast", "--seed", best_seed, "--duration",
                                tw, "--repeat", 0)["switches"] > 0:
        tw = round(tw - 0.02, 10)
    wseed = project(a.build, "--engine", "fast", "--seed", best_seed, "--duration", 1.0,
                    "--repeat", 0)
    wteam = peers.Team(wseed["initial"], EDGES, 0.6)
    fine = project(a.build, "--engine", "fast", "--seed", best_seed, "--duration", tw,
                   "--step", 1e-5, "--repeat", 1)
    dp = project(a.build, "--engine", "reference-dp54", "--seed", best_seed, "--duration", tw,
                 "--rtol", 1e-6, "--repeat", 20)
    t0 = time.perf_counter()
    nrep = 5
    for _ in range(nrep):
        y_iw, _, sol_w = peers.scipy_ivp(wteam, tw, (), rtol=1e-6, atol=1e-9)
    t_iw = (time.perf_counter() - t0) / nrep
    err_dp = maxdiff(dp["final"], fine["final"])
    err_iw = maxdiff(y_iw, fine["final"])
    rows.append((f"project DP5(4) rtol 1e-6, seed {best_seed}, [0, {tw:g}] s", dp["wall_s"],
                 f'{dp["steps"]} steps', None))
    rows.append((f"scipy RK45 rtol 1e-6, seed {best_seed}, [0, {tw:g}] s", t_iw,
                 f"{sol_w.nfev} rhs", None))
    checks.append((f"adaptive window: project DP5(4) error vs RK4 h=1e-5", err_dp, 1e-4))
    checks.append((f"adaptive window: scipy RK45 error vs RK4 h=1e-5", err_iw, 1e-4))

    # Adaptive over the whole run (switching included).
    dp60 = project(a.build, "--engine", "reference-dp54", "--seed", a.seed, "--duration", T,
                   "--rtol", 1e-6, "--repeat", 10, "--times", ",".join(map(str, times)))
    t0 = time.perf_counter()
    y_i60, s_i60, sol60 = peers.scipy_ivp(team, T, times, rtol=1e-6, atol=1e-9)
    t_i60 = time.perf_counter() - t0
    rows.append((f"project DP5(4) rtol 1e-6, {T:g} s", dp60["wall_s"], dp60["steps"],
                 dp60["rendezvous_time"]))
    rows.append((f"scipy RK45 rtol 1e-6, {T:g} s", t_i60, f"{sol60.nfev} rhs", None))
    d = max(pos_diff(f["state"], s_i60[f["t"]]) for f in dp60["samples"])
    checks.append(("adaptive 60 s: scipy vs project DP5(4), max head-point distance [m]", d, 5e-2))
    # The same with the output grid at 1 Hz: the Simulator clips its steps to the
    # output grid, and 50 Hz (3000 samples) is more output than solve_ivp produces here
    # (t_eval = the 5 sample times, all on the 1 Hz grid). Same ODE, same tolerances.
    dp60s = project(a.build, "--engine", "reference-dp54", "--seed", a.seed, "--duration", T,
                    "--rtol", 1e-6, "--repeat", 10, "--output-rate", 1.0,
                    "--times", ",".join(map(str, times)))
    rows.append((f"project DP5(4) rtol 1e-6, {T:g} s, 1 Hz output grid", dp60s["wall_s"],
                 dp60s["steps"], dp60s["rendezvous_time"]))
    d1 = max(pos_diff(f["state"], s_i60[f["t"]]) for f in dp60s["samples"])
    checks.append(("adaptive 60 s, 1 Hz grid: scipy vs project DP5(4), max head-point distance [m]",
                   d1, 5e-2))

    print(f"load average after: {os.getloadavg()}")
    print("\nAgreement checks (must pass before any ratio is printed):")
    ok = True
    for name, val, tol in checks:
        good = val <= tol
        ok &= good
        print(f"  {'PASS' if good else 'FAIL'}  {name}: {val:.3g} (tolerance {tol:g})")
    print("\n| run | wall time [s] | steps or RHS evaluations | rendezvous time [s] |")
    print("|---|---|---|---|")
    for name, wall, steps, rdv in rows:
        r = "" if rdv is None else f"{rdv:.3f}"
        print(f"| {name} | {wall:.4g} | {steps} | {r} |")
    if not ok:
        print("\nTrajectories disagree: no ratios printed.")
        return 1
    w = {n: t for n, t, _, _ in rows}
    f = w["fast RK4 (project)"]
    print("\nRatios (peer wall time / project wall time, same run):")
    print(f"  numpy RK4 / fast RK4:               {w['numpy RK4 (peer)'] / f:8.1f}x")
    if not a.skip_scipy_fixed:
        print(f"  scipy RK45 max_step=h / fast RK4:   {w['scipy RK45 max_step=1e-3 (peer)'] / f:8.1f}x")
    print(f"  reference RK4 / fast RK4:           {w['reference RK4 (project)'] / f:8.1f}x")
    print(f"  scipy RK45 / project DP5(4), window: {t_iw / dp['wall_s']:8.1f}x "
          f"(errors {err_iw:.2g} vs {err_dp:.2g})")
    print(f"  scipy RK45 / project DP5(4), {T:g} s:   {t_i60 / dp60['wall_s']:8.1f}x (50 Hz output grid)")
    print(f"  scipy RK45 / project DP5(4), {T:g} s:   {t_i60 / dp60s['wall_s']:8.1f}x (1 Hz output grid)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
