#!/usr/bin/env python3
"""Tests of the secure fleet (DDS Security through an SROS2-style keystore,
docs/deployment.md "A secure fleet"): real processes on udp_loopback, one
ROS_DOMAIN_ID per case. Exit 0 pass, 1 fail, 77 skip.

Cases:
  rendezvous   `keystore create`, then the secure fleet (with the recorder) reaches
               rendezvous as the plain one does.
  outsiders    with the secure simulator, bearing service and agents tb3_1..tb3_5
               running, outsiders without a certificate try to command the fleet: a
               plain Fast DDS agent for tb3_0, a plain `relocate` of tb3_2 and a Cyclone
               DDS peer (subscribing to everything and sending a relocation). tb3_0 never
               moves, tb3_2 is never relocated, Cyclone receives nothing. The same
               outsider agent does move tb3_0 of a plain fleet (the control).
  permissions  an agent with a valid certificate but another robot's permissions
               (ROS_SECURITY_ENCLAVE_OVERRIDE) cannot publish tb3_0's cmd_vel, and an
               enclave whose permissions were swapped for another's is refused.
  capture      a raw capture of the loopback traffic to the case's DDS domain (its UDP
               ports) of the secure fleet holds none of
               the initial pose values, and topic names only inside the permissions
               documents of the handshake; the plain fleet's capture holds both (the
               control).
"""
import argparse
import os
import shutil
import socket
import struct
import subprocess
import sys
import threading
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fleet_test as ft  # noqa: E402  (the fleet tests' helpers)

from fleet_test import Fail, check  # noqa: E402

SKIP = 77


def configs(args, keystore, mutate=None):
    """(secure config path, plain config path, cfg) for the same fleet on udp_loopback."""
    def secure(c):
        c["transport"] = {"kind": "udp_loopback"}
        c["security"] = {"keystore": keystore}
        if mutate:
            mutate(c)

    def plain(c):
        c["transport"] = {"kind": "udp_loopback"}
        c["log_dir"] = os.path.join(args.workdir, "plain_logs")
        c["agent"]["state_dir"] = os.path.join(args.workdir, "plain_state")
        if mutate:
            mutate(c)
    secure_path, cfg = ft.write_config(args, "secure.yaml", secure)
    plain_path, _ = ft.write_config(args, "plain.yaml", plain)
    return secure_path, plain_path, cfg


def create_keystore(args, keystore, config):
    r = subprocess.run([args.exe, "keystore", "create", keystore, "--config", config],
                       capture_output=True, text=True, timeout=60)
    check(r.returncode == 0, "keystore create exits 0: %s" % (r.stdout + r.stderr).strip())
    for f in ("public/identity_ca.cert.pem", "public/permissions_ca.cert.pem", "private/identity_ca.key.pem",
              "enclaves/governance.p7s", "enclaves/rendezvous/agent_tb3_0/cert.pem",
              "enclaves/rendezvous/agent_tb3_0/permissions.p7s", "enclaves/rendezvous/fleet_sim/key.pem"):
        check(os.path.isfile(os.path.join(keystore, f)), "the keystore holds %s" % f)
    mode = os.stat(os.path.join(keystore, "enclaves/rendezvous/agent_tb3_0/key.pem")).st_mode & 0o777
    check(mode == 0o600, "private keys are readable by their owner only (mode %o)" % mode)


def sim_rows(log_dir):
    import csv
    with open(os.path.join(log_dir, "simulator.csv")) as f:
        return list(csv.DictReader(f))


def commanded(log_dir):
    with open(os.path.join(log_dir, "simulator.events.log")) as f:
        return {ln.split("robot=")[1].split()[0] for ln in f if " robot_commanded " in ln}


def case_rendezvous(args):
    keystore = os.path.join(args.workdir, "keystore")
    secure, _, cfg = configs(args, keystore)
    create_keystore(args, keystore, secure)
    r = subprocess.run([args.exe, "keystore", "create", keystore, "--config", secure], capture_output=True,
                       text=True, timeout=60)
    check(r.returncode == 2 and "is not empty" in r.stderr and os.path.isfile(
        os.path.join(keystore, "enclaves/governance.p7s")),
        "a second keystore create into the same folder is refused and keeps it: %s" % r.stderr.strip())
    v = subprocess.run([args.exe, "validate", secure], capture_output=True, text=True, timeout=30)
    check(v.returncode == 0 and "security on" in v.stdout, "validate says security is on: %s" % v.stdout.strip())
    record = os.path.join(args.workdir, "secure.mcap")
    r = subprocess.run([args.exe, "up", secure, "--duration", "30", "--quiet", "--record", record],
                       env=ft.env_for(args), capture_output=True, text=True, timeout=120)
    check(r.returncode == 0, "the secure fleet (with the recorder) exits 0: %s" % r.stderr.strip()[-400:])
    rows, footer = ft.read_service_log(cfg["log_dir"])
    reached = [t for t, f in ft.flag_changes(rows) if f]
    check(bool(reached) and rows[-1]["rendezvous"] == "1",
          "the secure fleet reaches rendezvous (t = %s s) and holds it" % (reached[:1] or None))
    check(os.path.getsize(record) > 10000, "the recorder, an enclave of its own, recorded %d bytes"
          % os.path.getsize(record))


def case_outsiders(args):
    keystore = os.path.join(args.workdir, "keystore")
    secure, plain, cfg = configs(args, keystore)
    create_keystore(args, keystore, secure)
    robots = cfg["robots"]
    log_dir = cfg["log_dir"]
    procs = [ft.start(args, "sim", secure), ft.start(args, "bearing-service", secure)]
    procs += [ft.start(args, "agent", secure, ["--robot", r]) for r in robots[1:]]
    # The outsiders: no certificate, on the same domain and transport.
    procs.append(ft.start(args, "agent", plain, ["--robot", robots[0]]))
    # Cyclone listens to the secure robots' topics (the plain outsider agent for tb3_0
    # talks to it, as plain participants do).
    peer = ft.run_cyclone(args, "listen", ["--robots", ",".join(robots[1:]), "--relocate", robots[2], "3.5", "3.5", "0",
                                           "--relocate-at", "4"], 14)
    try:
        time.sleep(3)
        reloc = subprocess.run([args.exe, "relocate", "--config", plain, "--robot", robots[2], "--pose", "3.5", "3.5",
                                "0"], env=ft.env_for(args), capture_output=True, text=True, timeout=30)
        check(reloc.returncode == 1 and "no simulator listening" in reloc.stderr,
              "a plain relocate finds no simulator to talk to: %s" % reloc.stderr.strip())
        res = ft.cyclone_result(peer, 40)
        time.sleep(1)
    finally:
        ft.stop_all(procs)
    counts = {k: v["count"] for k, v in res.items() if isinstance(v, dict) and "count" in v}
    check(len(counts) >= 6 and sum(counts.values()) == 0,
          "Cyclone DDS without a certificate receives nothing of the secure fleet: %s" % counts)
    check(res["relocate"]["matched_readers"] == 0, "Cyclone's relocation matched no reader: %s" % res["relocate"])
    rows = sim_rows(log_dir)
    x0, y0 = float(rows[0][robots[0] + "_x"]), float(rows[0][robots[0] + "_y"])
    moved0 = max(abs(float(r[robots[0] + "_x"]) - x0) + abs(float(r[robots[0] + "_y"]) - y0) for r in rows)
    check(moved0 == 0.0, "%s, commanded only by the outsider, never moved (%g m)" % (robots[0], moved0))
    got = commanded(log_dir)
    check(robots[0] not in got and all(r in got for r in robots[1:]),
          "the simulator took commands from the five secure agents only: %s" % sorted(got))
    near = min(abs(float(r[robots[2] + "_x"]) - 3.5) + abs(float(r[robots[2] + "_y"]) - 3.5) for r in rows)
    check(near > 1.0, "%s was never relocated to (3.5, 3.5) (closest %.2f m)" % (robots[2], near))
    moved = max(abs(float(rows[-1][r + "_x"]) - float(rows[0][r + "_x"])) for r in robots[1:])
    check(moved > 0.1, "the secure robots did move (up to %.2f m in x)" % moved)

    # The control: the same outsider agent drives tb3_0 of a plain fleet.
    plain_logs = os.path.join(args.workdir, "plain_logs")
    procs = [ft.start(args, "sim", plain), ft.start(args, "bearing-service", plain),
             ft.start(args, "agent", plain, ["--robot", robots[0]])]
    try:
        time.sleep(6)
    finally:
        ft.stop_all(procs)
    check(robots[0] in commanded(plain_logs), "control: the same plain agent commands %s of a plain fleet"
          % robots[0])


def case_permissions(args):
    keystore = os.path.join(args.workdir, "keystore")
    secure, _, cfg = configs(args, keystore)
    create_keystore(args, keystore, secure)
    robots = cfg["robots"]
    env = ft.env_for(args)
    env["ROS_SECURITY_ENCLAVE_OVERRIDE"] = "/rendezvous/agent_" + robots[1]
    r = subprocess.run([args.exe, "agent", "--config", secure, "--robot", robots[0], "--duration", "3"], env=env,
                       capture_output=True, text=True, timeout=30)
    want = "cannot create a writer on /%s/cmd_vel" % robots[0]
    check(r.returncode != 0 and want in r.stderr,
          "an agent with %s's certificate and permissions cannot publish %s's cmd_vel: %s"
          % (robots[1], robots[0], r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""))
    # Its own robot works with the same certificate.
    r = subprocess.run([args.exe, "agent", "--config", secure, "--robot", robots[1], "--duration", "2"], env=env,
                       capture_output=True, text=True, timeout=30)
    check(r.returncode == 0, "the same enclave runs its own robot's agent: %s" % r.stderr.strip()[-200:])
    # A forged enclave: tb3_1's certificate and key with tb3_0's (validly signed) permissions.
    forged = os.path.join(keystore, "enclaves/rendezvous/forged")
    shutil.copytree(os.path.join(keystore, "enclaves/rendezvous/agent_" + robots[1]), forged)
    shutil.copy(os.path.join(keystore, "enclaves/rendezvous/agent_" + robots[0], "permissions.p7s"), forged)
    env["ROS_SECURITY_ENCLAVE_OVERRIDE"] = "/rendezvous/forged"
    r = subprocess.run([args.exe, "agent", "--config", secure, "--robot", robots[0], "--duration", "2"], env=env,
                       capture_output=True, text=True, timeout=30)
    check(r.returncode != 0 and "cannot create a DDS participant" in r.stderr,
          "a certificate presented with another enclave's permissions is refused: %s"
          % (r.stderr.strip().splitlines()[-1] if r.stderr.strip() else ""))


class Capture:
    """Every UDP payload on the loopback interface (AF_PACKET) sent to a port of DDS
    domain `domain` (RTPS 9.6.1.1: 7400 + 250 * domain + offsets below 250), while it
    runs: the other tests of the suite use loopback too, on other domains."""

    def __init__(self, domain):
        self.ports = range(7400 + 250 * domain, 7400 + 250 * (domain + 1))
        self.sock = socket.socket(socket.AF_PACKET, socket.SOCK_RAW, socket.ntohs(0x0003))
        # Room for a burst: the kernel drops frames when the buffer is full (counted below).
        self.sock.setsockopt(socket.SOL_SOCKET, 33, 256 << 20)  # SO_RCVBUFFORCE (root)
        self.sock.bind(("lo", 0))
        self.sock.settimeout(0.2)
        self.frames = []
        self.stop = False
        self.thread = threading.Thread(target=self.run)
        self.thread.start()

    def run(self):
        while not self.stop:
            try:
                self.frames.append(self.sock.recv(65535))
            except socket.timeout:
                pass

    def finish(self):
        self.stop = True
        self.thread.join()
        # struct tpacket_stats {tp_packets, tp_drops} (SOL_PACKET 263, PACKET_STATISTICS 6).
        packets, drops = struct.unpack("II", self.sock.getsockopt(263, 6, 8))
        self.sock.close()
        check(drops <= 0.01 * max(packets, 1), "the capture kept its frames (%d received, %d dropped)"
              % (packets, drops))
        return b"".join(p for p in (self.payload(f) for f in self.frames) if p)

    def payload(self, frame):
        """The UDP payload of an Ethernet/IPv4 frame to one of the domain's ports, else None."""
        if len(frame) < 34 or frame[12:14] != b"\x08\x00" or frame[23] != 17:
            return None
        udp = 14 + (frame[14] & 0x0F) * 4
        if len(frame) < udp + 8 or struct.unpack("!H", frame[udp + 2:udp + 4])[0] not in self.ports:
            return None
        return frame[udp + 8:]


def capture_fleet(args, config, seconds):
    cap = Capture(args.domain)
    try:
        r = subprocess.run([args.exe, "up", config, "--duration", str(seconds), "--quiet"], env=ft.env_for(args),
                           capture_output=True, text=True, timeout=90)
    finally:
        data = cap.finish()
    check(r.returncode == 0, "fleet up exits 0: %s" % r.stderr.strip()[-300:])
    return data


def case_capture(args):
    if os.geteuid() != 0:
        print("skip: a raw capture of the loopback interface needs root")
        return SKIP
    keystore = os.path.join(args.workdir, "keystore")
    secure, plain, cfg = configs(args, keystore)
    create_keystore(args, keystore, secure)
    # The simulator publishes each robot's pose at rest before it moves: its initial
    # position as little-endian doubles, as CDR carries them.
    needles = {}
    for r, (x, y, _) in cfg["simulator"]["initial"].items():
        needles["%s pose x,y" % r] = struct.pack("<dd", float(x), float(y))
    needles["topic name rt/%s/cmd_vel" % cfg["robots"][0]] = ("rt/%s/cmd_vel" % cfg["robots"][0]).encode()
    plain_data = capture_fleet(args, plain, 6)
    found = [k for k, v in needles.items() if v in plain_data]
    check(len(found) == len(needles), "control: the plain fleet's capture (%d bytes) holds %s"
          % (len(plain_data), found))
    secure_data = capture_fleet(args, secure, 6)
    check(len(secure_data) > 100000, "the secure fleet's capture holds %d bytes" % len(secure_data))
    # The permissions documents travel in the clear in the authentication handshake
    # (DDS Security 1.1, 9.3.2.3: PermissionsCredentialToken), so topic names do appear
    # there, as <topic> elements; never anywhere else (discovery is encrypted).
    topic = ("rt/%s/cmd_vel" % cfg["robots"][0]).encode()
    outside = secure_data.count(topic) - secure_data.count(b"<topic>" + topic + b"</topic>")
    check(outside == 0, "the topic name appears only inside the signed permissions documents (%d times), "
          "never in discovery (%d)" % (secure_data.count(topic), outside))
    leaked = [k for k, v in needles.items() if v in secure_data and not k.startswith("topic name")]
    check(not leaked, "the secure fleet's capture holds none of the pose values (leaked: %s)" % leaked)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--exe", required=True)
    ap.add_argument("--cyclone-peer", default="")
    ap.add_argument("--source", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--domain", type=int, required=True)
    args = ap.parse_args()
    args.transport = ""
    return ft.run_case(globals(), args)


if __name__ == "__main__":
    sys.exit(main())
