#!/usr/bin/env python3
"""Fleet integration tests of the DDS deployment: real processes, one
ROS_DOMAIN_ID per case, shared-memory transport (the netem case uses UDP
inside network namespaces it creates itself). Exit 0 pass, 1 fail, 77 skip.

Cases: experiment2, sigkill_restart, impairment, bad_input, netem.
"""
import argparse
import csv
import os
import re
import shutil
import signal
import subprocess
import sys
import time

import yaml

SKIP = 77


class Fail(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Fail(msg)
    print("ok:", msg)


def write_config(args, name, mutate=None):
    with open(os.path.join(args.source, "deploy/config/experiment2.yaml")) as f:
        cfg = yaml.safe_load(f)
    cfg["log_dir"] = os.path.join(args.workdir, "logs")
    cfg["agent"]["state_dir"] = os.path.join(args.workdir, "state")
    cfg["events"] = []
    if mutate:
        mutate(cfg)
    path = os.path.join(args.workdir, name)
    with open(path, "w") as f:
        yaml.safe_dump(cfg, f)
    return path, cfg


def env_for(args):
    env = dict(os.environ)
    env["ROS_DOMAIN_ID"] = str(args.domain)
    return env


def start(args, sub, config, extra=(), prefix=()):
    out = open(os.path.join(args.workdir, "_".join([sub] + [e for e in extra if not e.startswith("-")]) + ".out"), "w")
    cmd = list(prefix) + [args.exe, sub, "--config", config] + list(extra)
    return subprocess.Popen(cmd, env=env_for(args), stdout=out, stderr=subprocess.STDOUT)


def read_service_log(log_dir):
    """The bearing service's CSV: returns (rows, footer). Raises Fail when torn."""
    path = os.path.join(log_dir, "bearing_service.csv")
    with open(path) as f:
        lines = f.read().split("\n")
    check(lines[-1] == "", "bearing_service.csv ends with a newline (no torn last line)")
    lines = lines[:-1]
    check(lines[0].startswith("# rendezvous bearing service log"), "log starts with its banner")
    header = lines[1].split(",")
    footer = lines[-1] if lines[-1].startswith("# end") else None
    body = lines[2:-1] if footer else lines[2:]
    rows = []
    for ln in body:
        cells = ln.split(",")
        if len(cells) != len(header):
            raise Fail("malformed log row: %r" % ln)
        rows.append(dict(zip(header, cells)))
    return rows, footer


def flag_changes(rows):
    """[(t, flag)] at every change of the rendezvous flag (23)."""
    out, prev = [], None
    for r in rows:
        f = r["rendezvous"] == "1"
        if f != prev:
            out.append((float(r["t"]), f))
            prev = f
    return out


def stop_all(procs):
    for p in procs:
        if p.poll() is None:
            p.send_signal(signal.SIGTERM)
    deadline = time.time() + 10
    for p in procs:
        try:
            p.wait(max(0.1, deadline - time.time()))
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def wait_flag(log_dir, want, timeout, after=0.0):
    """Polls the live log until the flag equals `want` at t > after."""
    end = time.time() + timeout
    while time.time() < end:
        try:
            rows, _ = read_service_log_quiet(log_dir)
            for r in rows:
                if float(r["t"]) > after and (r["rendezvous"] == "1") == want:
                    return float(r["t"])
        except (OSError, IndexError, KeyError, ValueError):
            pass
        time.sleep(0.5)
    return None


def read_service_log_quiet(log_dir):
    with open(os.path.join(log_dir, "bearing_service.csv")) as f:
        lines = [l for l in f.read().split("\n")[:-1] if l and not l.startswith("#")]
    header = lines[0].split(",")
    return [dict(zip(header, l.split(","))) for l in lines[1:] if len(l.split(",")) == len(header)], None


# --------------------------------------------------------------------------
def case_experiment2(args):
    """Distributed Experiment 2 through the launcher: rendezvous, relocation, rendezvous."""
    def mutate(c):
        c["events"] = [{"time": 20.0, "relocate": {"robot": "tb3_5", "pose": [1.8, 1.8, 0.0]}}]
    config, cfg = write_config(args, "fleet.yaml", mutate)
    t0 = time.time()
    r = subprocess.run([args.exe, "up", config, "--duration", "40"], env=env_for(args),
                       capture_output=True, text=True, timeout=90)
    print(r.stderr)
    check(r.returncode == 0, "fleet up exits 0 (all 8 processes clean)")
    rows, footer = read_service_log(cfg["log_dir"])
    check(footer is not None and "reason=signal=15" in footer, "bearing-service log closed by SIGTERM footer: %s" % footer)
    ch = flag_changes(rows)
    print("flag changes:", ch, "wall %.1f s" % (time.time() - t0))
    reached = [t for t, f in ch if f]
    lost = [t for t, f in ch if not f and t > 1.0]
    check(len(reached) >= 2, "rendezvous reached twice")
    check(reached[0] < 19.0, "first rendezvous before the relocation (t = %.2f s)" % reached[0])
    check(lost and lost[0] > reached[0], "relocation breaks the rendezvous (t = %.2f s)" % lost[0])
    check(reached[-1] > lost[0] and rows[-1]["rendezvous"] == "1",
          "rendezvous again after the relocation (t = %.2f s) and held to the end" % reached[-1])
    check(all(r["stale_robots"] == "0" for r in rows if float(r["t"]) > 2.0), "no stale poses after start-up")
    with open(os.path.join(cfg["log_dir"], "simulator.events.log")) as f:
        check("relocate robot=tb3_5" in f.read(), "simulator applied the relocation")


def case_sigkill_restart(args):
    """SIGKILL one agent: its robot stops within the timeout; restart; rendezvous; input timeouts."""
    config, cfg = write_config(args, "fleet.yaml")
    log_dir = cfg["log_dir"]
    sim = start(args, "sim", config)
    bs = start(args, "bearing-service", config)
    agents = {r: start(args, "agent", config, ["--robot", r]) for r in cfg["robots"]}
    procs = [sim, bs] + list(agents.values())
    try:
        time.sleep(6.0)
        victim = "tb3_2"
        agents[victim].send_signal(signal.SIGKILL)
        agents[victim].wait()
        t_kill = time.time()
        time.sleep(2.0)
        with open(os.path.join(log_dir, "simulator.events.log")) as f:
            ev = f.read()
        m = [ln for ln in ev.splitlines() if "robot_stopped robot=%s" % victim in ln]
        check(m, "simulator stopped %s after its agent died" % victim)
        t_stop = float(m[-1].split()[0])
        timeout = cfg["simulator"]["command_timeout"]
        check(0 < t_stop - t_kill <= timeout + 0.15,
              "robot stopped %.3f s after SIGKILL (command timeout %.2f s)" % (t_stop - t_kill, timeout))
        # Speed of the victim in the simulator's log after the stop + 5 lags: ~0.
        with open(os.path.join(log_dir, "simulator.csv")) as f:
            rows = list(csv.DictReader(f))
        late = [float(r[victim + "_v"]) for r in rows if float(r["wall_time"]) > t_stop + 5 * cfg["simulator"]["time_constant"]]
        check(late and max(abs(v) for v in late) < 0.002, "stopped robot's speed < 2 mm/s")
        agents[victim] = start(args, "agent", config, ["--robot", victim, "--duration", "0"])
        procs.append(agents[victim])
        rows_now, _ = read_service_log_quiet(log_dir)
        t_restart = float(rows_now[-1]["t"])  # bearing-service log time of the restart
        got = wait_flag(log_dir, True, 35.0, after=t_restart)
        check(got is not None, "fleet reaches rendezvous after the restart at log t = %.2f (t = %s)" % (t_restart, got))
        with open(os.path.join(log_dir, "agent_%s.log" % victim)) as f:
            alog = f.read()
        check("theta_hat_restored" in alog, "restarted agent restored theta_hat from its state file")
        # Inputs stop (bearing service frozen): every agent zeroes and flags, then recovers.
        bs.send_signal(signal.SIGSTOP)
        time.sleep(1.2)
        bs.send_signal(signal.SIGCONT)
        time.sleep(1.0)
        for r in cfg["robots"]:
            with open(os.path.join(log_dir, "agent_%s.log" % r)) as f:
                a = f.read()
            check("fault input_timeout" in a and "fault_cleared" in a.split("fault input_timeout")[-1],
                  "%s flagged the input timeout and recovered" % r)
    finally:
        stop_all(procs)
    rows, footer = read_service_log(log_dir)
    check(footer is not None and "signal=15" in footer, "bearing-service log complete after faults and SIGTERM")
    for r in cfg["robots"]:
        with open(os.path.join(log_dir, "agent_%s.log" % r)) as f:
            check("end reason=signal=15" in f.read(), "%s shut down on SIGTERM" % r)


def case_impairment(args):
    """20% loss + 50 ms delay on every robot link (user-space, both directions)."""
    def mutate(c):
        c["impairment"] = {"loss": 0.2, "delay": 0.05}
    config, cfg = write_config(args, "fleet.yaml", mutate)
    r = subprocess.run([args.exe, "up", config, "--duration", "35"], env=env_for(args),
                       capture_output=True, text=True, timeout=90)
    print(r.stderr)
    check(r.returncode == 0, "fleet up exits 0")
    rows, footer = read_service_log(cfg["log_dir"])
    ch = flag_changes(rows)
    print("flag changes:", ch)
    reached = [t for t, f in ch if f]
    check(reached and rows[-1]["rendezvous"] == "1",
          "rendezvous reached under 20%% loss + 50 ms (t = %.2f s) and held" % (reached[0] if reached else -1))


def case_bad_input(args):
    """Clear errors (exit 2, one line naming the problem) for bad configuration and names."""
    bad = os.path.join(args.workdir, "malformed.yaml")
    with open(bad, "w") as f:
        f.write("robots: [a, b\ngraph: {")
    r = subprocess.run([args.exe, "validate", bad], capture_output=True, text=True)
    check(r.returncode == 2 and "malformed YAML" in r.stderr, "malformed config: " + r.stderr.strip())
    missing = os.path.join(args.workdir, "missing.yaml")
    with open(missing, "w") as f:
        f.write("robots: [a, b]\ngraph: {edges: [[a, b], [b, ghost]]}\n")
    r = subprocess.run([args.exe, "validate", missing], capture_output=True, text=True)
    check(r.returncode == 2 and "unknown robot 'ghost'" in r.stderr, "graph naming a missing robot: " + r.stderr.strip())
    config, cfg = write_config(args, "fleet.yaml")
    r = subprocess.run([args.exe, "agent", "--config", config, "--robot", "tb3_9", "--duration", "1"],
                       capture_output=True, text=True, env=env_for(args), timeout=30)
    check(r.returncode == 2 and "unknown robot 'tb3_9'" in r.stderr, "unknown robot name: " + r.stderr.strip())
    env = env_for(args)
    env["ROS_DOMAIN_ID"] = "abc"
    r = subprocess.run([args.exe, "sim", "--config", config, "--duration", "1"], capture_output=True, text=True, env=env)
    check(r.returncode == 2 and "ROS_DOMAIN_ID" in r.stderr, "bad ROS_DOMAIN_ID: " + r.stderr.strip())
    for sub in ["up", "bearing-service", "agent", "sim", "relocate", "validate", "bench-latency"]:
        r = subprocess.run([args.exe, sub, "--help"], capture_output=True, text=True)
        check(r.returncode == 0 and "Usage" in r.stdout, "%s --help" % sub)
    # A relocation naming a robot the simulator does not have: logged rejection.
    sim = start(args, "sim", config)
    try:
        cfg2 = dict(cfg)
        r = subprocess.run([args.exe, "relocate", "--config", config, "--robot", "tb3_9", "--pose", "0", "0", "0"],
                           capture_output=True, text=True, env=env_for(args), timeout=30)
        check(r.returncode == 2 and "unknown robot" in r.stderr, "relocate CLI refuses an unknown robot")
    finally:
        stop_all([sim])


def have(cmd):
    return subprocess.run(cmd, capture_output=True, text=True)


def netfilter_impairment_available(args):
    """Whether iptables (statistic match, NFQUEUE) and rendezvous-netdelay work here."""
    if not args.netdelay or not os.access(args.netdelay, os.X_OK) or not shutil.which("iptables"):
        return "iptables or rendezvous-netdelay not found"
    n = "rdvprobe%d" % args.domain
    if have(["ip", "netns", "add", n]).returncode != 0:
        return "ip netns add failed"
    try:
        for c in (["iptables", "-A", "INPUT", "-i", "lo", "-m", "statistic", "--mode", "random",
                   "--probability", "0.2", "-j", "DROP"],
                  ["iptables", "-A", "INPUT", "-i", "lo", "-j", "NFQUEUE", "--queue-num", "7"]):
            r = have(["ip", "netns", "exec", n] + c)
            if r.returncode != 0:
                return "%s: %s" % (" ".join(c), r.stderr.strip())
        return None
    finally:
        have(["ip", "netns", "del", n])


def case_netem(args):
    """20% loss + 50 ms delay on every robot link, one network namespace per robot.

    With tc netem on the veth pairs when the kernel has sch_netem; otherwise with
    netfilter in the kernel: iptables' statistic match drops 20% of the packets
    arriving on each end of each veth, and an NFQUEUE rule hands the rest to
    rendezvous-netdelay, which holds each packet 50 ms. The agents run inside the
    namespaces, the simulator and the bearing service outside, all over UDP.
    """
    ns = "rdvt%d" % args.domain
    probe = have(["ip", "netns", "add", ns + "p"])
    if probe.returncode != 0:
        print("SKIP: cannot create network namespaces (ip netns add: %s)" % probe.stderr.strip())
        return SKIP
    have(["ip", "netns", "del", ns + "p"])
    have(["ip", "link", "add", ns + "a", "type", "veth", "peer", "name", ns + "b"])
    q = have(["tc", "qdisc", "add", "dev", ns + "a", "root", "netem", "loss", "20%", "delay", "50ms"])
    have(["ip", "link", "del", ns + "a"])
    mode = "netem"
    if q.returncode != 0:
        why = netfilter_impairment_available(args)
        if why is not None:
            print("SKIP: tc netem unavailable on this kernel (tc: %s) and the netfilter stand-in "
                  "too (%s)" % (q.stderr.strip(), why))
            return SKIP
        mode = "netfilter"
        print("tc netem unavailable (tc: %s): netfilter loss + rendezvous-netdelay instead" % q.stderr.strip())
    config, cfg = write_config(args, "fleet.yaml")
    robots = cfg["robots"]
    created = []
    procs = []
    delays = []
    rules = []  # root-namespace rules to remove
    try:
        for k, r in enumerate(robots):
            n = "%s_%d" % (ns, k)
            host, peer = "10.213.%d.1" % k, "10.213.%d.2" % k
            hdev, rdev = "%sh%d" % (ns, k), "%sr%d" % (ns, k)
            cmds = [["ip", "netns", "add", n],
                    ["ip", "link", "add", hdev, "type", "veth", "peer", "name", rdev, "netns", n],
                    ["ip", "addr", "add", host + "/24", "dev", hdev],
                    ["ip", "link", "set", hdev, "up"],
                    ["ip", "-n", n, "addr", "add", peer + "/24", "dev", rdev],
                    ["ip", "-n", n, "link", "set", rdev, "up"],
                    ["ip", "-n", n, "link", "set", "lo", "up"]]
            if mode == "netem":
                cmds += [["tc", "qdisc", "add", "dev", hdev, "root", "netem", "loss", "20%", "delay", "50ms"],
                         ["ip", "netns", "exec", n, "tc", "qdisc", "add", "dev", rdev, "root", "netem",
                          "loss", "20%", "delay", "50ms"]]
            else:
                # Host -> robot: in the robot's namespace. Robot -> host: in this
                # namespace, on the test's own veth only.
                loss = ["-m", "statistic", "--mode", "random", "--probability", "0.2", "-j", "DROP"]
                for prefix, dev, queue in ((["ip", "netns", "exec", n], rdev, 10 + k), ([], hdev, 100)):
                    for rule in (["INPUT", "-i", dev] + loss,
                                 ["INPUT", "-i", dev, "-j", "NFQUEUE", "--queue-num", str(queue)]):
                        cmds.append(prefix + ["iptables", "-A"] + rule)
                        if not prefix:
                            rules.append(rule)
            created.append(n)  # deleted in finally even when a command below fails
            for c in cmds:
                rr = have(c)
                if rr.returncode != 0:
                    raise Fail("netns setup failed: %s: %s" % (" ".join(c), rr.stderr))
            if mode == "netfilter":
                out = open(os.path.join(args.workdir, "netdelay_%d.out" % k), "w")
                delays.append(subprocess.Popen(["ip", "netns", "exec", n, args.netdelay, "--queue", str(10 + k),
                                                "--delay", "0.05"], stdout=out, stderr=subprocess.STDOUT))
        if mode == "netfilter":
            out = open(os.path.join(args.workdir, "netdelay_host.out"), "w")
            delays.append(subprocess.Popen([args.netdelay, "--queue", "100", "--delay", "0.05"],
                                           stdout=out, stderr=subprocess.STDOUT))
            time.sleep(0.3)
            check(all(d.poll() is None for d in delays), "rendezvous-netdelay running on every link")
        hosts = ["10.213.%d.1" % k for k in range(len(robots))]
        peers = ["10.213.%d.2" % k for k in range(len(robots))]
        # The simulator and the service find each other through their own addresses,
        # the agents through theirs (unicast discovery only).
        root_cfg = dict(cfg, transport={"kind": "udp", "interfaces": hosts, "initial_peers": hosts + peers})
        rp = os.path.join(args.workdir, "root.yaml")
        with open(rp, "w") as f:
            yaml.safe_dump(root_cfg, f)
        procs.append(start(args, "sim", rp))
        procs.append(start(args, "bearing-service", rp))
        for k, r in enumerate(robots):
            c = dict(cfg, transport={"kind": "udp", "interfaces": [peers[k]], "initial_peers": [hosts[k]]})
            p = os.path.join(args.workdir, "agent_%s.yaml" % r)
            with open(p, "w") as f:
                yaml.safe_dump(c, f)
            procs.append(start(args, "agent", p, ["--robot", r], prefix=["ip", "netns", "exec", created[k]]))
        got = wait_flag(cfg["log_dir"], True, 60.0)
        check(got is not None, "rendezvous under %s 20%% loss + 50 ms on every robot link (t = %s)" % (mode, got))
        if mode == "netfilter":
            dropped = []
            for k in range(len(robots)):
                r = have(["ip", "netns", "exec", created[k], "iptables", "-L", "INPUT", "-v", "-n", "-x"])
                m = re.search(r"^\s*(\d+)\s+\d+\s+DROP", r.stdout, re.M)
                dropped.append(int(m.group(1)) if m else 0)
            check(all(d > 0 for d in dropped), "packets dropped on every robot link: %s" % dropped)
    finally:
        stop_all(procs)
        for d in delays:
            d.terminate()
            try:
                d.wait(5)
            except subprocess.TimeoutExpired:
                d.kill()
        for rule in rules:
            have(["iptables", "-D"] + rule)
        for n in created:
            have(["ip", "netns", "del", n])
        for k in range(len(robots)):
            have(["ip", "link", "del", "%sh%d" % (ns, k)])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--exe", required=True)
    ap.add_argument("--netdelay", default="", help="rendezvous-netdelay (netem case without sch_netem)")
    ap.add_argument("--source", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--domain", type=int, required=True)
    args = ap.parse_args()
    shutil.rmtree(args.workdir, ignore_errors=True)
    os.makedirs(args.workdir)
    try:
        rc = globals()["case_" + args.case](args)
    except Fail as e:
        print("FAIL:", e)
        return 1
    return rc or 0


if __name__ == "__main__":
    sys.exit(main())
