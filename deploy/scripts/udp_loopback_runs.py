#!/usr/bin/env python3
"""Consecutive runs of the shipped Experiment 2 fleet on `transport.kind: udp_loopback`
(docs/deployment.md, "Discovery on UDP"): per run, each process's participant ID (from
the metatraffic unicast port it bound), every agent's `accepted` count (its end line),
and the outcome from the run's summary.json. A fresh theta_hat state per run.

  python3 deploy/scripts/udp_loopback_runs.py --exe build/deploy/rendezvous-fleet \\
      --runs 10 --duration 60 --domain 150 --workdir /tmp/udp_loopback_runs
"""
import argparse
import json
import os
import re
import subprocess
import sys
import time

import yaml


def socket_ports(pid):
    """UDP ports bound by process `pid` (its socket inodes matched in /proc/net/udp)."""
    inodes = set()
    try:
        for fd in os.listdir("/proc/%d/fd" % pid):
            try:
                link = os.readlink("/proc/%d/fd/%s" % (pid, fd))
            except OSError:
                continue
            m = re.match(r"socket:\[(\d+)\]", link)
            if m:
                inodes.add(m.group(1))
    except OSError:
        return set()
    ports = set()
    with open("/proc/net/udp") as f:
        for ln in f.readlines()[1:]:
            c = ln.split()
            if c[9] in inodes:
                ports.add(int(c[1].split(":")[1], 16))
    return ports


def children_of(pid):
    kids = {}
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open("/proc/%s/cmdline" % d, "rb") as f:
                    cmd = f.read().split(b"\0")
                with open("/proc/%s/stat" % d) as f:
                    ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            except OSError:
                continue
            if ppid == pid:
                args = [a.decode() for a in cmd if a]
                name = args[1] if len(args) > 1 else "?"
                if name == "agent" and "--robot" in args:
                    name = args[args.index("--robot") + 1]
                kids[int(d)] = name
    return kids


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True)
    ap.add_argument("--config", default=os.path.join(os.path.dirname(__file__), "../config/experiment2.yaml"))
    ap.add_argument("--runs", type=int, default=10)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--domain", type=int, default=150)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--per-host", type=int, default=0,
                    help="transport.participants_per_host (4 = Fast DDS's default range, the old behaviour)")
    a = ap.parse_args()
    with open(a.config) as f:
        base = yaml.safe_load(f)
    first_port = 7400 + 250 * a.domain + 10
    print("| run | participant IDs | " + " | ".join("%s accepted" % r for r in base["robots"]) +
          " | rendezvous at | held at end | final distance |")
    print("|" + "---|" * (5 + len(base["robots"])))
    for run in range(1, a.runs + 1):
        d = os.path.join(a.workdir, "run%02d" % run)
        cfg = dict(base)
        cfg["transport"] = {"kind": "udp_loopback"}
        if a.per_host:
            cfg["transport"]["participants_per_host"] = a.per_host
        cfg["log_dir"] = d
        cfg["agent"] = dict(base["agent"], state_dir=os.path.join(d, "state"))
        os.makedirs(d, exist_ok=True)
        path = os.path.join(d, "fleet.yaml")
        with open(path, "w") as f:
            yaml.safe_dump(cfg, f)
        env = dict(os.environ, ROS_DOMAIN_ID=str(a.domain))
        up = subprocess.Popen([a.exe, "up", path, "--duration", str(a.duration), "--quiet"], env=env,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        ids = {}
        t_end = time.time() + 8
        while time.time() < t_end:
            time.sleep(1.0)
            for pid, name in children_of(up.pid).items():
                ports = [p for p in socket_ports(pid) if first_port <= p < first_port + 300 and (p - first_port) % 2 == 0]
                if ports:
                    ids[name] = (min(ports) - first_port) // 2
            ports = [p for p in socket_ports(up.pid) if first_port <= p < first_port + 300 and (p - first_port) % 2 == 0]
            if ports:
                ids["up"] = (min(ports) - first_port) // 2
        out = up.communicate()[0]
        accepted = []
        for r in base["robots"]:
            with open(os.path.join(d, "agent_%s.log" % r)) as f:
                m = re.findall(r"end reason=\S+ accepted=(\d+)", f.read())
            accepted.append(m[-1] if m else "?")
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        order = sorted(ids.items(), key=lambda kv: kv[1])
        print("| %d | %s | %s | %s | %s | %.2f m |" % (
            run, ", ".join("%s %d" % (n.replace("bearing-service", "service"), i) for n, i in order),
            " | ".join(accepted), "%.2f s" % s["rendezvous_time_s"] if s["rendezvous_reached"] else "never",
            "yes" if s["rendezvous_at_end"] else "no", s["final_total_distance_m"]))
        sys.stdout.flush()
        if up.returncode != 0:
            print("run %d: fleet up exit %d\n%s" % (run, up.returncode, out), file=sys.stderr)


if __name__ == "__main__":
    main()
