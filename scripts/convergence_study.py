#!/usr/bin/python3
"""Convergence study of the integrators on a shipped scenario (docs/simulator.md).

Runs `rendezvous run` with RK4 at several steps and Dormand-Prince 5(4) at several
tolerances, and prints the largest head-point deviation from a reference
(Dormand-Prince at rtol 1e-12) over the first T seconds.

    scripts/convergence_study.py [--cli build/apps/rendezvous] [--scenario scenarios/experiment1_ideal.yaml] [--duration 5]
"""
import argparse
import csv
import math
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run(cli, scenario, out, duration, settings):
    args = [cli, "run", scenario, "--out", str(out), "--quiet", "--no-timing",
            "--set", f"simulation.duration={duration}", "--set", "simulation.output_rate_hz=100"]
    for s in settings:
        args += ["--set", s]
    start = time.perf_counter()
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def head_points(out):
    with open(Path(out) / "robots.csv", newline="") as f:
        return {(r["t"], r["robot"]): (float(r["q_0"]), float(r["q_1"])) for r in csv.DictReader(f)}


def main():
    root = Path(__file__).resolve().parent.parent
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cli", default=str(root / "build/apps/rendezvous"))
    p.add_argument("--scenario", default=str(root / "scenarios/experiment1_ideal.yaml"))
    p.add_argument("--duration", type=float, default=5.0)
    a = p.parse_args()
    cases = [("dopri5 rtol 1e-12 (reference)", ["integrator.type=dopri5", "integrator.rtol=1e-12", "integrator.atol=1e-15"])]
    for h in ("1e-3", "5e-4", "2.5e-4", "1e-4"):
        cases.append((f"rk4 h = {h}", ["integrator.type=rk4", f"integrator.step={h}"]))
    for tol in ("1e-6", "1e-8", "1e-10"):
        cases.append((f"dopri5 rtol {tol}", ["integrator.type=dopri5", f"integrator.rtol={tol}",
                                             f"integrator.atol={float(tol) * 1e-3:g}"]))
    with tempfile.TemporaryDirectory() as tmp:
        ref = None
        print(f"{'integrator':34s} {'wall [s]':>9s} {'max |dp| [m]':>13s}")
        for k, (label, settings) in enumerate(cases):
            out = Path(tmp) / str(k)
            wall = run(a.cli, a.scenario, out, a.duration, settings)
            pts = head_points(out)
            if ref is None:
                ref = pts
                print(f"{label:34s} {wall:9.3f} {'-':>13s}")
                continue
            worst = max(math.hypot(v[0] - ref[key][0], v[1] - ref[key][1]) for key, v in pts.items() if key in ref)
            print(f"{label:34s} {wall:9.3f} {worst:13.3e}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
