#!/usr/bin/env python3
"""`rendezvous run --mcap`: the run as a ROS 2 bag (docs/file-formats.md, run.mcap);
with --live, `rendezvous run --foxglove 0`: the same messages served while the run runs.
Read back with Foxglove's readers (tests/node/check_mcap.mjs under node); its values
must equal robots.csv and timeseries.csv of the same run, and its bearings equal (22)
and its rate recomputed here from the CSV's q and qd. Exit 0 pass, 1 fail."""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rendezvous", required=True)
    ap.add_argument("--node", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--live", action="store_true", help="test the live view instead")
    a = ap.parse_args()
    shutil.rmtree(a.workdir, ignore_errors=True)
    os.makedirs(a.workdir)
    if a.live:
        return live(a)
    out = os.path.join(a.workdir, "run")
    r = subprocess.run([a.rendezvous, "run", os.path.join(a.source, "scenarios/experiment1_ideal.yaml"), "--set",
                        "simulation.duration=2", "--out", out, "--no-plots", "--quiet", "--mcap"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        print("FAIL: run --mcap exit %d: %s" % (r.returncode, r.stderr))
        return 1
    c = subprocess.run([a.node, os.path.join(a.source, "tests/node/check_mcap.mjs"), os.path.join(out, "run.mcap")],
                       capture_output=True, text=True)
    if c.returncode != 0:
        print("FAIL: Foxglove's readers refuse run.mcap: %s" % c.stderr)
        return 1
    d = json.loads(c.stdout)
    with open(os.path.join(out, "robots.csv")) as f:
        robots = list(csv.DictReader(f))
    with open(os.path.join(out, "timeseries.csv")) as f:
        series = list(csv.DictReader(f))
    names = sorted({x["name"] for x in robots}, key=lambda n: int(next(x["robot"] for x in robots if x["name"] == n)))
    errors = []

    def close(x, y, tol=1e-12):
        return abs(float(x) - float(y)) <= tol * max(1.0, abs(float(x)))

    # Status: one per sample, equal to timeseries.csv.
    status = d["messages"]["/rendezvous/status"]
    if len(status) != len(series):
        errors.append("%d statuses for %d samples" % (len(status), len(series)))
    for m, row in zip(status, series):
        v = m["value"]
        t = v["header"]["stamp"]["sec"] + 1e-9 * v["header"]["stamp"]["nanosec"]
        if not (abs(t - float(row["t"])) < 1e-9 and m["log_time"] == round(float(row["t"]) * 1e9)
                and close(v["total_distance"], row["total_distance_m"]) and v["rendezvous"] == (row["rendezvous_flag"] == "1")
                and v["active_edges"] == int(row["active_edges"]) and v["delta"] == 0.6):
            errors.append("status at t=%s differs from timeseries.csv" % row["t"])
    # Poses and odometry: equal to robots.csv.
    by = {}
    for x in robots:
        by.setdefault(x["name"], []).append(x)
    for n in names:
        poses, odom = d["messages"]["/vrpn_mocap/%s/pose" % n], d["messages"]["/%s/odom" % n]
        for p, o, x in zip(poses, odom, by[n]):
            pp, q = p["value"]["pose"]["position"], p["value"]["pose"]["orientation"]
            yaw = math.atan2(2 * q["w"] * q["z"], 1 - 2 * q["z"] ** 2)
            tw = o["value"]["twist"]["twist"]
            if not (close(pp["x"], x["q_0"]) and close(pp["y"], x["q_1"]) and pp["z"] == 0
                    and abs(math.remainder(yaw - float(x["heading_rad"]), 2 * math.pi)) < 1e-12
                    and close(tw["linear"]["x"], x["v_mps"]) and close(tw["angular"]["z"], x["omega_radps"])):
                errors.append("%s at t=%s: pose/odometry differ from robots.csv" % (n, x["t"]))
        if len(poses) != len(by[n]):
            errors.append("%s: %d poses for %d samples" % (n, len(poses), len(by[n])))
    # Bearings: (22) and its rate, recomputed from the CSV.
    checked = 0
    for n in names:
        for b, x in zip(d["messages"]["/%s/bearings" % n], by[n]):
            for nb in b["value"]["neighbours"]:
                y = next(r for r in by[nb["neighbour"]] if r["t"] == x["t"])
                dx, dy = float(y["q_0"]) - float(x["q_0"]), float(y["q_1"]) - float(x["q_1"])
                dist = math.hypot(dx, dy)
                active = dist > 0.6
                g = (dx / dist, dy / dist) if active else (0.0, 0.0)
                dvx, dvy = float(y["qd_0"]) - float(x["qd_0"]), float(y["qd_1"]) - float(x["qd_1"])
                proj = g[0] * dvx + g[1] * dvy  # (I - g g^T)(qd_j - qd_i) / |q_j - q_i|
                gd = ((dvx - g[0] * proj) / dist, (dvy - g[1] * proj) / dist) if active else (0.0, 0.0)
                ok = nb["active"] == active and all(abs(u - w) < 1e-9 for u, w in zip(nb["g"], g)) \
                    and all(abs(u - w) < 1e-9 * max(1.0, abs(w)) for u, w in zip(nb["g_dot"], gd))
                if not ok:
                    errors.append("%s->%s at t=%s: bearing %s/%s, expected %s/%s" % (n, nb["neighbour"], x["t"],
                                                                                   nb["g"], nb["g_dot"], g, gd))
                checked += 1
    if errors:
        print("FAIL:", len(errors), "differences; first:", errors[:5])
        return 1
    print("ok: run.mcap decodes; %d statuses, %d poses per robot and %d bearings equal the CSVs and (22)"
          % (len(status), len(by[names[0]]), checked))
    return 0


def live(a):
    """A 60 s Experiment 1 on the reference engine (several seconds of wall time) with
    --foxglove 0; Foxglove's ws-protocol client (tests/node/check_live.mjs) reads it
    for 2 s while it runs; every status it got equals timeseries.csv at its time."""
    import re
    out = os.path.join(a.workdir, "run")
    run = subprocess.Popen([a.rendezvous, "run", os.path.join(a.source, "scenarios/experiment1_ideal.yaml"), "--set",
                            "simulation.duration=60", "--engine", "reference", "--out", out, "--no-plots",
                            "--quiet", "--foxglove", "0"], stderr=subprocess.PIPE, text=True)
    line = run.stderr.readline()
    m = re.search(r"ws://127\.0\.0\.1:(\d+)", line)
    if not m:
        run.kill()
        print("FAIL: run --foxglove did not say where it serves: %r" % line)
        return 1
    c = subprocess.run([a.node, os.path.join(a.source, "tests/node/check_live.mjs"), "ws://127.0.0.1:" + m.group(1),
                        "2", "/rendezvous/status", "/tb3_0/bearings"], capture_output=True, text=True, timeout=60)
    err = run.stderr.read()
    run.wait(timeout=300)
    if run.returncode != 0 or c.returncode != 0:
        print("FAIL: run exit %d (%s), client exit %d (%s)" % (run.returncode, err.strip(), c.returncode, c.stderr.strip()))
        return 1
    d = json.loads(c.stdout)
    with open(os.path.join(out, "timeseries.csv")) as f:
        series = {round(float(r["t"]) * 1e9): r for r in csv.DictReader(f)}
    status = d["messages"]["/rendezvous/status"]
    bad = [m for m in status if m["timestamp"] not in series
           or float(series[m["timestamp"]]["total_distance_m"]) != m["value"]["total_distance"]
           or (series[m["timestamp"]]["rendezvous_flag"] == "1") != m["value"]["rendezvous"]]
    if d["refused_without_subprotocol"] != 400 or len(d["channels"]) != 19 or len(status) < 10 or bad:
        print("FAIL: refused %s, %d channels, %d statuses, %d differ from timeseries.csv (first %s)"
              % (d["refused_without_subprotocol"], len(d["channels"]), len(status), len(bad), bad[:1]))
        return 1
    ts = [m["timestamp"] for m in status]
    tb = [m["timestamp"] for m in d["messages"]["/tb3_0/bearings"]]
    nb = len(tb)
    # The two subscriptions take effect one after the other, and the client stops after
    # 2 s: at each end one channel may have samples the other has not (how many depends
    # on how fast the run goes). Between the later first sample and the earlier last
    # one, every sample has both messages.
    lo, hi = max(ts[0], tb[0]), min(ts[-1], tb[-1])
    both_s = [x for x in ts if lo <= x <= hi]
    both_b = [x for x in tb if lo <= x <= hi]
    if ts != sorted(ts) or tb != sorted(tb) or both_s != both_b or len(both_s) < 10:
        print("FAIL: live samples out of order, or the %d bearing messages and %d statuses do not "
              "cover the same samples between t = %.3f and %.3f s" % (nb, len(status), lo / 1e9, hi / 1e9))
        return 1
    print("ok: %d live statuses (t = %.2f..%.2f s) equal timeseries.csv; %d bearing messages"
          % (len(status), ts[0] / 1e9, ts[-1] / 1e9, len(d["messages"]["/tb3_0/bearings"])))
    return 0


if __name__ == "__main__":
    sys.exit(main())
