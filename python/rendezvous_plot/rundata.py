"""Reading one run directory (docs/file-formats.md) into numpy arrays."""
import csv
import json
import math
import os

import numpy as np

from . import RunDirError
from .rundata_check import REQUIRED_FILES, check_run_dir  # noqa: F401

TIMESERIES_REQUIRED = ("t", "total_distance_m", "rendezvous_flag")
ROBOTS_REQUIRED = ("t", "robot", "name", "model", "q_0", "speed_mps")


def _read_csv(path):
    with open(path, newline="") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise RunDirError("%s is empty" % path)
        rows = [r for r in reader if r]
    for k, r in enumerate(rows):
        if len(r) != len(header):
            raise RunDirError("%s line %d has %d cells, header has %d"
                              % (path, k + 2, len(r), len(header)))
    return header, rows


def _numeric(rows, cols, path):
    """Columns `cols` (indices) of `rows` as a float array; empty cells become NaN."""
    if not rows:
        return np.zeros((0, len(cols)))
    a = np.array([[r[c] for c in cols] for r in rows], dtype=object)
    a[a == ""] = "nan"
    try:
        return a.astype(float)
    except ValueError as e:
        raise RunDirError("%s holds a non-numeric cell (%s)" % (path, e))


class RobotSeries:
    """All samples of one robot. Arrays are (n_samples, k); missing columns are absent (None)."""

    def __init__(self, index, name, model):
        self.index = index
        self.name = name
        self.model = model
        self.t = None
        self.q = None
        self.qd = None
        self.speed = None
        self.heading = None   # None when the model has no heading (all cells empty)
        self.v = None
        self.omega = None
        self.tau = None
        self.u = None
        self.theta_hat = None
        self.theta = None
        self.param_names = []
        self.theta_true = []

    @property
    def is_unicycle(self):
        return self.model == "unicycle"


class Event:
    def __init__(self, d, names):
        self.type = d.get("type", "event")
        self.time = d.get("time_s")
        self.robot = d.get("robot")
        self.lost = d.get("lost")
        self.regained_time = d.get("regained_time_s")
        if isinstance(self.robot, int) and 0 <= self.robot < len(names):
            self.robot_name = names[self.robot]
        else:
            self.robot_name = str(self.robot)
        self.label = "%s %s" % (self.type, self.robot_name)
        self.raw = d


class Run:
    def __init__(self, directory):
        self.dir = directory
        self.summary = {}
        self.ts = {}           # column name -> 1-D array
        self.ts_rows = 0
        self.robots = []       # RobotSeries, by index
        self.robots_rows = 0
        self.scenario_text = None
        self.events = []
        self.edges = []        # (i, j, weight)
        self.delta = None
        self.dofs = 0

    @property
    def names(self):
        return [r.name for r in self.robots]

    @property
    def t(self):
        return self.ts["t"]

    @property
    def incomplete(self):
        return self.summary.get("complete") is False

    @property
    def all_arms(self):
        return bool(self.robots) and all(r.model == "two_link_arm" for r in self.robots)

    @property
    def any_arm(self):
        return any(r.model == "two_link_arm" for r in self.robots)

    @property
    def title(self):
        s = str(self.summary.get("scenario", os.path.basename(os.path.abspath(self.dir))))
        status = self.summary.get("status", "?")
        if status != "ok":
            s += " [%s]" % status
        if self.incomplete:
            s += " [INCOMPLETE]"
        return s


def load_run(directory):
    check_run_dir(directory)
    run = Run(directory)
    spath = os.path.join(directory, "summary.json")
    try:
        with open(spath) as f:
            run.summary = json.load(f)
    except ValueError as e:
        raise RunDirError("%s is not valid JSON (%s)" % (spath, e))
    if not isinstance(run.summary, dict):
        raise RunDirError("%s is not a JSON object" % spath)

    tpath = os.path.join(directory, "timeseries.csv")
    header, rows = _read_csv(tpath)
    for c in TIMESERIES_REQUIRED:
        if c not in header:
            raise RunDirError("%s has no column %s" % (tpath, c))
    a = _numeric(rows, range(len(header)), tpath)
    run.ts = {c: a[:, k] for k, c in enumerate(header)}
    run.ts_rows = len(rows)
    if run.ts_rows == 0:
        raise RunDirError("%s has no samples" % tpath)

    rpath = os.path.join(directory, "robots.csv")
    header, rows = _read_csv(rpath)
    for c in ROBOTS_REQUIRED:
        if c not in header:
            raise RunDirError("%s has no column %s" % (rpath, c))
    run.robots_rows = len(rows)
    col = {c: k for k, c in enumerate(header)}
    numeric_cols = [k for k, c in enumerate(header) if c not in ("name", "model")]
    num = _numeric(rows, numeric_cols, rpath)
    ncol = {header[k]: j for j, k in enumerate(numeric_cols)}
    idx = num[:, ncol["robot"]].astype(int) if len(rows) else np.zeros(0, int)

    def group(prefix):
        ks = []
        while "%s_%d" % (prefix, len(ks)) in ncol:
            ks.append(ncol["%s_%d" % (prefix, len(ks))])
        return ks

    groups = {p: group(p) for p in ("q", "qd", "tau", "u", "theta_hat", "theta")}
    run.dofs = len(groups["q"])
    srob = run.summary.get("robots") or []
    n = int(idx.max()) + 1 if len(idx) else 0
    for i in range(n):
        sel = np.nonzero(idx == i)[0]
        if len(sel) == 0:
            raise RunDirError("%s has no rows for robot %d" % (rpath, i))
        first = rows[sel[0]]
        r = RobotSeries(i, first[col["name"]], first[col["model"]])
        m = num[sel]
        r.t = m[:, ncol["t"]]
        info = srob[i] if i < len(srob) and isinstance(srob[i], dict) else {}
        r.param_names = list(info.get("param_names") or [])
        r.theta_true = list(info.get("theta") or [])
        for p, ks in groups.items():
            arr = m[:, ks] if ks else np.zeros((len(sel), 0))
            # drop trailing all-empty components (not applicable for this robot's model)
            while arr.shape[1] and np.all(np.isnan(arr[:, -1])):
                arr = arr[:, :-1]
            setattr(r, "theta" if p == "theta" else p, arr)
        for c, attr in (("speed_mps", "speed"), ("heading_rad", "heading"),
                        ("v_mps", "v"), ("omega_radps", "omega")):
            if c in ncol:
                v = m[:, ncol[c]]
                setattr(r, attr, None if np.all(np.isnan(v)) else v)
        if not r.param_names:
            r.param_names = ["theta_%d" % k for k in range(r.theta_hat.shape[1])]
        if not r.theta_true and r.theta.shape[1]:
            r.theta_true = [float(x) for x in r.theta[0]]
        run.robots.append(r)

    names = run.names
    run.events = [Event(e, names) for e in (run.summary.get("events") or [])
                  if isinstance(e, dict) and isinstance(e.get("time_s"), (int, float))]
    g = run.summary.get("graph") or {}
    for e in g.get("edges") or []:
        if isinstance(e, (list, tuple)) and len(e) >= 2:
            w = float(e[2]) if len(e) > 2 and e[2] is not None else 1.0
            run.edges.append((int(e[0]), int(e[1]), w))
    d = run.summary.get("delta_m")
    run.delta = float(d) if isinstance(d, (int, float)) and math.isfinite(d) else None
    ypath = os.path.join(directory, "scenario.yaml")
    if os.path.isfile(ypath):
        with open(ypath, errors="replace") as f:
            run.scenario_text = f.read()
    return run
