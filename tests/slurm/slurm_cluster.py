#!/usr/bin/env python3
"""A single-node Slurm cluster in a temporary directory, for tests (docs/sweep.md).

Debian's packages (munge, slurmctld, slurmd, slurm-client) with a config of its
own: a munge key made here, munged on its own socket, slurmctld and slurmd on free
ports of 127.0.0.1, state/spool/log directories under the temporary directory,
ProctrackType=proctrack/linuxproc and TaskPlugin=task/none (no cgroups needed).
Every process it starts carries SLURM_CONF=<its slurm.conf> in its environment,
and stop() ends every process that does (daemons, slurmstepd, job steps), so
nothing is left behind. A watchdog process detached from the test does the same
if the test itself is killed (SIGKILL by a ctest timeout included).

    with SlurmCluster() as c:          # or: python3 slurm_cluster.py (starts, waits)
        subprocess.run(["sbatch", ...], env=c.env)

CannotStart is raised, with the reason, when this machine cannot run slurmd
(packages missing, not root, slurmd does not register); the test then skips.
"""

import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

DAEMONS = ("munged", "slurmctld", "slurmd", "sbatch", "squeue", "scancel", "sinfo")


class CannotStart(Exception):
    """This machine cannot start a Slurm cluster; the message says why."""


def free_ports(n):
    socks = []
    for _ in range(n):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        socks.append(s)
    ports = [s.getsockname()[1] for s in socks]
    for s in socks:
        s.close()
    return ports


def processes_with(marker):
    """PIDs (other than ours) whose environment holds `marker` (bytes)."""
    pids = []
    for name in os.listdir("/proc"):
        if not name.isdigit() or int(name) == os.getpid():
            continue
        try:
            with open(f"/proc/{name}/environ", "rb") as f:
                if marker in f.read().split(b"\0"):
                    pids.append(int(name))
        except OSError:
            pass
    return pids


def kill_marked(marker, grace_s=3.0):
    """SIGTERM, then SIGKILL after grace_s, to every process carrying the marker."""
    for sig, wait in ((signal.SIGTERM, grace_s), (signal.SIGKILL, 2.0)):
        pids = processes_with(marker)
        if not pids:
            return
        for pid in pids:
            try:
                os.kill(pid, sig)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + wait
        while time.monotonic() < deadline and processes_with(marker):
            time.sleep(0.1)


def start_watchdog(marker, root):
    """A grandchild in its own session that, when our end of a pipe closes (we
    exited, however), ends every marked process and removes `root`."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(w)
        os.setsid()
        if os.fork() != 0:
            os._exit(0)
        try:
            devnull = os.open(os.devnull, os.O_RDWR)
            for fd in (0, 1, 2):
                os.dup2(devnull, fd)
            while os.read(r, 1):
                pass
            kill_marked(marker)
            shutil.rmtree(root, ignore_errors=True)
        finally:
            os._exit(0)
    os.close(r)
    os.waitpid(pid, 0)
    return w


class SlurmCluster:
    def __init__(self, cpus=2, keep=False):
        self.cpus = cpus
        self.keep = keep
        self.root = None
        self.env = None
        self.procs = []
        self._watchdog = None

    # -- setup ---------------------------------------------------------------
    def __enter__(self):
        missing = [d for d in DAEMONS if shutil.which(d) is None]
        if missing:
            raise CannotStart("not installed: " + ", ".join(missing) +
                              " (Debian: apt-get install munge slurmctld slurmd slurm-client; scripts/setup.sh)")
        if os.geteuid() != 0:
            raise CannotStart("slurmd must run as root to start job steps; this test runs as uid %d" % os.geteuid())
        self.root = tempfile.mkdtemp(prefix="rv-slurm-")
        os.chmod(self.root, 0o755)
        self.conf = os.path.join(self.root, "slurm.conf")
        self.marker = ("SLURM_CONF=" + self.conf).encode()
        self._watchdog = start_watchdog(self.marker, None if self.keep else self.root)
        try:
            self._start()
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc):
        self.stop()
        return False

    def _path(self, *parts):
        return os.path.join(self.root, *parts)

    def _spawn(self, name, argv):
        log = open(self._path("log", name + ".out"), "wb")
        p = subprocess.Popen(argv, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                             stdin=subprocess.DEVNULL, start_new_session=True)
        self.procs.append((name, p))
        return p

    def log_tail(self, name, lines=5):
        try:
            with open(self._path("log", name), errors="replace") as f:
                return " | ".join(l.strip() for l in f.read().splitlines()[-lines:])
        except OSError:
            return "(no log)"

    def _start(self):
        for d in ("munge/etc", "munge/run", "munge/log", "munge/lib", "state", "spool", "log"):
            os.makedirs(self._path(d), exist_ok=True)
        for d in ("munge/etc", "munge/log", "munge/lib"):
            os.chmod(self._path(d), 0o700)
        for d in ("munge", "munge/run"):
            os.chmod(self._path(d), 0o755)
        key = self._path("munge/etc/munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))  # a key made for this test only
        os.chmod(key, 0o400)
        sock = self._path("munge/run/munge.sock")
        ctld_port, slurmd_port = free_ports(2)
        host = socket.gethostname().split(".")[0]
        with open("/proc/meminfo") as f:
            mem_mb = int(f.readline().split()[1]) // 1024
        self.partition = "rvtest"
        conf = f"""# single-node test cluster (tests/slurm/slurm_cluster.py)
ClusterName=rvtest
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket={sock}
StateSaveLocation={self._path('state')}
SlurmdSpoolDir={self._path('spool')}
SlurmctldPidFile={self._path('state', 'slurmctld.pid')}
SlurmdPidFile={self._path('spool', 'slurmd.pid')}
SlurmctldLogFile={self._path('log', 'slurmctld.log')}
SlurmdLogFile={self._path('log', 'slurmd.log')}
SlurmctldDebug=info
SlurmdDebug=info
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/builtin
SchedulerParameters=sched_interval=2
ReturnToService=2
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
KillWait=2
MessageTimeout=10
NodeName=rvnode NodeHostname={host} NodeAddr=127.0.0.1 CPUs={self.cpus} RealMemory={mem_mb} State=UNKNOWN
PartitionName={self.partition} Nodes=rvnode Default=YES MaxTime=INFINITE State=UP
"""
        with open(self.conf, "w") as f:
            f.write(conf)
        self.env = dict(os.environ, SLURM_CONF=self.conf)
        for k in list(self.env):
            if k.startswith(("SLURM_", "SBATCH_", "SQUEUE_", "SACCT_")) and k != "SLURM_CONF":
                del self.env[k]  # e.g. when the test itself runs inside a Slurm job
        self._spawn("munged", ["munged", "-F", "--key-file=" + key, "--socket=" + sock,
                               "--pid-file=" + self._path("munge/run/munged.pid"),
                               "--log-file=" + self._path("munge/log/munged.log"),
                               "--seed-file=" + self._path("munge/lib/seed")])
        self._wait(lambda: os.path.exists(sock), 10, "munged did not create its socket: " +
                   self.log_tail("munged.out"))
        self._spawn("slurmctld", ["slurmctld", "-D", "-i"])
        self._wait(self._controller_up, 20, "slurmctld did not answer: " + self.log_tail("slurmctld.out"))
        self._spawn("slurmd", ["slurmd", "-D", "-N", "rvnode"])
        try:
            self._wait(self._node_idle, 30, "slurmd did not register")
        except RuntimeError as e:
            raise CannotStart(f"{e}: slurmd: {self.log_tail('slurmd.out')}")

    def _wait(self, ok, timeout_s, message):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            for name, p in self.procs:
                if p.poll() is not None:
                    raise RuntimeError(f"{name} exited ({p.returncode}): " + self.log_tail(name + ".out"))
            if ok():
                return
            time.sleep(0.2)
        raise RuntimeError(message)

    def _run(self, *argv):
        return subprocess.run(argv, env=self.env, capture_output=True, text=True, timeout=20)

    def _controller_up(self):
        return self._run("scontrol", "ping").stdout.find("UP") >= 0

    def _node_idle(self):
        r = self._run("sinfo", "-h", "-N", "-o", "%T")
        return r.returncode == 0 and r.stdout.strip().startswith("idle")

    # -- teardown ------------------------------------------------------------
    def stop(self):
        if self.env is not None and self.procs:
            try:
                self._run("scancel", "--full", "-u", "root")
            except Exception:
                pass
        for _, p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
        for _, p in self.procs:
            try:
                p.wait(timeout=5)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        self.procs = []
        if self.root is not None:
            kill_marked(self.marker)  # slurmstepd and job steps of this cluster
            if not self.keep:
                shutil.rmtree(self.root, ignore_errors=True)
        if self._watchdog is not None:
            os.close(self._watchdog)
            self._watchdog = None


if __name__ == "__main__":
    with SlurmCluster(keep=True) as c:
        print(f"export SLURM_CONF={c.conf}   # Ctrl-C stops the cluster", flush=True)
        try:
            signal.pause()
        except KeyboardInterrupt:
            pass
