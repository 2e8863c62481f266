"""Generator of a small SYNTHETIC run directory laid out exactly as
docs/file-formats.md specifies (timeseries.csv, robots.csv, summary.json,
scenario.yaml).

The numbers come from a crude kinematic stand-in (first-order practical-bearing
flow with a speed cap), NOT from the simulator: they exist only so that the
plotting code can be tested without the C++ CLI.  Every directory written here
says so in summary.json ("scenario": "synthetic_fixture", "message").

    /usr/bin/python3 tests/plots/synthetic_run.py OUTDIR [--duration 60] [--rate 50]
        [--model unicycle|point_mass|point_mass3|two_link_arm] [--no-event]
"""
import argparse
import json
import math
import os
import random

PARAMS = {
    "unicycle": (["m", "I/l^2"], 2, ["x", "y", "phi", "v", "omega"]),
    "point_mass": (["m"], 2, ["q0", "q1", "qd0", "qd1"]),
    "point_mass3": (["m"], 3, ["q0", "q1", "q2", "qd0", "qd1", "qd2"]),
    "two_link_arm": (["m1 lc1^2 + m2 l1^2 + I1", "m2 lc2^2 + I2", "m2 l1 lc2",
                      "m1 lc1 + m2 l1", "m2 lc2"], 2, ["q1", "q2", "qd1", "qd2"]),
}

EDGES = [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5), (5, 0), (0, 3)]


def fmt(x):
    if x is None:
        return ""
    if isinstance(x, bool):
        return "1" if x else "0"
    if isinstance(x, int):
        return str(x)
    return repr(float(x))


def generate(out, duration=60.0, rate=50.0, model="unicycle", event=True, n=6,
             delta=0.6, seed=1, incomplete=False):
    rng = random.Random(seed)
    names_p, D, state_names = PARAMS[model]
    model_name = "point_mass" if model.startswith("point_mass") else model
    P = len(names_p)
    os.makedirs(out, exist_ok=True)
    h = 0.01
    sub = max(1, int(round(1.0 / (rate * h))))
    steps = int(round(duration / h))
    q = [[rng.uniform(-3, 3) for _ in range(D)] for _ in range(n)]
    phi = [rng.uniform(-math.pi, math.pi) for _ in range(n)]
    theta = [[rng.uniform(0.5, 1.5) for _ in range(P)] for _ in range(n)]
    th = [[1.0] * P for _ in range(n)]
    ev_time, ev_robot = 28.0, n - 1
    events = []
    ts_rows, rb_rows = [], []
    flag_prev, rv_time, regained = 0, None, None
    peak = [0.0] * n
    max_th = [0.0] * n
    k = 0
    while k <= steps:
        t = k * h
        if event and abs(t - ev_time) < h / 2:
            q[ev_robot] = [c + s for c, s in zip(q[ev_robot], [2.5, 1.5, 0.5][:D])]
        qd = [[0.0] * D for _ in range(n)]
        for i, j in EDGES:
            d = [b - a for a, b in zip(q[i], q[j])]
            r = math.sqrt(sum(c * c for c in d))
            if r > delta:
                for c in range(D):
                    qd[i][c] += d[c] / r
                    qd[j][c] -= d[c] / r
        for i in range(n):
            sp = math.sqrt(sum(c * c for c in qd[i]))
            if sp > 1.5:
                qd[i] = [c * 1.5 / sp for c in qd[i]]
        dist = [math.dist(q[i], q[j]) for i, j in EDGES]
        total = sum(dist)
        active = sum(1 for d in dist if d > delta)
        flag = 1 if active == 0 else 0
        if flag and rv_time is None:
            rv_time = t
        if event and t >= ev_time and flag and regained is None:
            regained = t
        if k % sub == 0:
            spread = max(math.dist(a, b) for a in q for b in q)
            vk = sum(0.5 * sum(c * c for c in qd[i]) * 0.01 for i in range(n))
            ve = sum(0.5 / 0.5 * sum((a - b) ** 2 for a, b in zip(th[i], theta[i]))
                     for i in range(n))
            vdot = -sum(5 * 0.0 + sum(c * c for c in qd[i]) for i in range(n))
            ts_rows.append([t, total, flag, active, spread, total + vk + ve, total, vk, ve, vdot])
            for i in range(n):
                sp = math.sqrt(sum(c * c for c in qd[i]))
                peak[i] = max(peak[i], sp)
                max_th[i] = max(max_th[i], math.sqrt(sum(c * c for c in th[i])))
                if model == "unicycle":
                    if sp > 1e-9:
                        phi[i] = math.atan2(qd[i][1], qd[i][0])
                    heading, v, om = phi[i], sp, 0.0
                    u = [sp * 0.3, 0.01 * math.sin(t)]
                    x = [q[i][0] - 0.05 * math.cos(phi[i]), q[i][1] - 0.05 * math.sin(phi[i]),
                         phi[i], sp, 0.0]
                else:
                    heading = v = om = None
                    u = [c * 0.3 for c in qd[i]]
                    x = q[i] + qd[i]
                tau = [c * 0.3 for c in qd[i]]
                rb_rows.append([t, i, "tb3_%d" % i, model_name] + q[i] + qd[i] + [sp, heading, v, om]
                               + tau + u + th[i] + theta[i] + x)
        # integrate
        for i in range(n):
            q[i] = [a + h * b for a, b in zip(q[i], qd[i])]
            sp = math.sqrt(sum(c * c for c in qd[i]))
            th[i] = [a + h * 0.3 * sp * math.sin(0.5 * t + i + p) for p, a in enumerate(th[i])]
        if event and abs(t - ev_time) < h / 2 and flag_prev == 1:
            pass
        flag_prev = flag
        k += 1
    if event:
        lost = True
        events.append({"type": "relocate", "time_s": ev_time, "robot": ev_robot, "lost": lost,
                       "regained_time_s": regained})
    U = len(u)
    S = len(state_names)
    header = (["t", "robot", "name", "model"] + ["q_%d" % c for c in range(D)]
              + ["qd_%d" % c for c in range(D)] + ["speed_mps", "heading_rad", "v_mps", "omega_radps"]
              + ["tau_%d" % c for c in range(D)] + ["u_%d" % c for c in range(U)]
              + ["theta_hat_%d" % c for c in range(P)] + ["theta_%d" % c for c in range(P)]
              + ["x_%d" % c for c in range(S)])
    with open(os.path.join(out, "robots.csv"), "w") as f:
        f.write(",".join(header) + "\n")
        for r in rb_rows:
            f.write(",".join(x if isinstance(x, str) else fmt(x) for x in r) + "\n")
    with open(os.path.join(out, "timeseries.csv"), "w") as f:
        f.write("t,total_distance_m,rendezvous_flag,active_edges,spread_m,V,V_distance,"
                "V_kinetic,V_estimation,V_dot\n")
        for r in ts_rows:
            f.write(",".join(fmt(x) for x in r) + "\n")
    last = ts_rows[-1]
    summary = {
        "format_version": 1, "scenario": "synthetic_fixture", "status": "ok",
        "complete": not incomplete,
        "message": "synthetic test fixture (not a simulator result)",
        "failed_robot": None, "failed_time_s": None,
        "end_time_s": ts_rows[-1][0], "rendezvous_reached": rv_time is not None,
        "rendezvous_time_s": rv_time, "rendezvous_at_end": bool(last[2]),
        "events": events, "final_total_distance_m": last[1], "final_spread_m": last[4],
        "peak_speed_mps": peak, "max_theta_hat_norm": max_th,
        "lyapunov_nonincreasing_without_switch": True, "lyapunov_max_increase": 0.0,
        "edge_switches": 3, "steps": steps, "rejected_steps": 0, "wall_time_s": 0.01,
        "delta_m": delta,
        "robots": [{"name": "tb3_%d" % i, "model": model_name, "param_names": names_p,
                    "theta": theta[i], "state_names": state_names} for i in range(n)],
        "graph": {"num_nodes": n, "edges": [[i, j, 1.0] for i, j in EDGES]},
    }
    with open(os.path.join(out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=2)
    with open(os.path.join(out, "scenario.yaml"), "w") as f:
        f.write("# synthetic test fixture, not a real scenario\nname: synthetic_fixture\n"
                "duration: %g\nsensing:\n  delta: %g\ncontroller:\n  k_c: 5.0\n  gamma: 0.5\n"
                % (duration, delta))
        # the resolved form of the robots, as `rendezvous run` writes it; a unicycle
        # model states the TurtleBot3 Burger's limits
        f.write("robots:\n")
        for i in range(n):
            limits = ", max_linear_speed: 0.22, max_angular_speed: 2.84" \
                if model == "unicycle" else ""
            f.write("  - {name: tb3_%d, model: {type: %s%s}}\n" % (i, model_name, limits))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--rate", type=float, default=50.0)
    ap.add_argument("--model", default="unicycle", choices=sorted(PARAMS))
    ap.add_argument("--no-event", action="store_true")
    a = ap.parse_args()
    generate(a.out, a.duration, a.rate, a.model, not a.no_event)


if __name__ == "__main__":
    main()
