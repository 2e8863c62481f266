"""Reading one run directory (docs/file-formats.md) into numpy arrays."""
import csv
import io
import os
import re

import numpy as np

from . import RunDirError
from .rundata_check import REQUIRED_FILES, check_run_dir, read_summary  # noqa: F401

TIMESERIES_REQUIRED = ("t", "total_distance_m", "rendezvous_flag")
ROBOTS_REQUIRED = ("t", "robot", "name", "model", "q_0", "speed_mps")


def _line_of_offset(data, offset):
    return data.count(b"\n", 0, offset) + 1


def _read_csv(path, text_columns=(), text_rows_wanted=0):
    """(header, numeric array, text rows) of one CSV file of docs/file-formats.md.

    The numeric array holds every column except `text_columns` (in header order),
    empty cells as NaN. `text_rows` holds the text cells of the first `text_rows_wanted`
    rows (enough to check the robots' names). Raises RunDirError naming the file and line
    for anything that is not such a file: binary data, a row of the wrong width, a
    truncated last row, a cell that is not a number."""
    with open(path, "rb") as f:
        data = f.read()
    if not data or data.isspace():
        raise RunDirError("%s is empty" % path)
    nul = data.find(b"\0")
    if nul >= 0:
        raise RunDirError("%s is not a CSV text file (binary data at line %d)"
                          % (path, _line_of_offset(data, nul)))
    if b"\r" in data:
        data = data.replace(b"\r\n", b"\n")
    end = data.find(b"\n")
    if end < 0:
        raise RunDirError("%s has a header and no samples" % path)
    try:
        header = data[:end].decode("utf-8").split(",")
    except UnicodeDecodeError:
        raise RunDirError("%s is not a CSV text file (its header is not UTF-8 text)" % path)
    body = data[end + 1:]
    lines = body.count(b"\n")
    if body and not body.endswith(b"\n"):
        raise RunDirError("%s: the last row (line %d) is truncated (no end of line)"
                          % (path, lines + 2))
    if b"\n\n" in body or body.startswith(b"\n"):
        k = body.find(b"\n\n") + 1 if not body.startswith(b"\n") else 0
        raise RunDirError("%s line %d is empty" % (path, _line_of_offset(body, k) + 1))
    # every row has as many cells as the header: count the separators of the file at once
    if body.count(b",") != lines * (len(header) - 1) or b'"' in body:
        _check_widths(path, body, len(header))
    if b",," in body or b",\n" in body:  # empty cell = not applicable (NaN)
        body = body.replace(b",,", b",nan,").replace(b",,", b",nan,").replace(b",\n", b",nan\n")
    numeric = [k for k, c in enumerate(header) if c not in text_columns]
    if lines == 0:
        return header, np.zeros((0, len(numeric))), []
    try:
        a = np.loadtxt(io.BytesIO(body), delimiter=",", usecols=numeric, dtype=float,
                       ndmin=2, quotechar='"', encoding="utf-8")
    except ValueError as e:
        try:
            body.decode("utf-8")
        except UnicodeDecodeError as u:
            raise RunDirError("%s is not a CSV text file (binary data at line %d)"
                              % (path, _line_of_offset(body, u.start) + 1))
        m = re.search(r"could not convert string (.*) to float64 at row (\d+), column (\d+)",
                      str(e))
        if m:
            col = header[int(m.group(3)) - 1] if int(m.group(3)) - 1 < len(header) else "?"
            raise RunDirError("%s line %d, column %s: %s is not a number"
                              % (path, int(m.group(2)) + 2, col, m.group(1)[:40]))
        raise RunDirError("%s is not a numeric CSV file (%s)" % (path, str(e)[:200]))
    text_rows = []
    if text_columns:
        tcols = [header.index(c) for c in text_columns if c in header]
        stop = 0
        for _ in range(text_rows_wanted):
            stop = body.find(b"\n", stop) + 1 or len(body)
        for row in csv.reader(io.StringIO(body[:stop].decode("utf-8"))):
            text_rows.append([row[k] for k in tcols])
    return header, a, text_rows


def _check_widths(path, body, width):
    """The slow path: the first row whose cell count differs from the header's."""
    for k, row in enumerate(csv.reader(io.StringIO(body.decode("utf-8", "replace")))):
        if len(row) != width:
            raise RunDirError("%s line %d has %d cells, the header has %d"
                              % (path, k + 2, len(row), width))


def _check_time(path, t, what="t"):
    """Time never runs backwards; line numbers count the header as line 1."""
    if len(t) > 1:
        back = np.nonzero(np.diff(t) < 0)[0]
        if back.size:
            k = int(back[0])
            raise RunDirError("%s line %d: time runs backwards (%s = %r after %r)"
                              % (path, k + 3, what, float(t[k + 1]), float(t[k])))
    bad = np.nonzero(~np.isfinite(t))[0]
    if bad.size:
        raise RunDirError("%s line %d: time %s is not a finite number" % (path, bad[0] + 2, what))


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


class Collision:
    """One pair of summary.json collision_pairs (docs/bodies.md): the robots' names, the
    time of its first contact onset and its number of onsets."""

    def __init__(self, d):
        robots = d.get("robots") or ["?", "?"]
        self.a, self.b = (str(robots[0]), str(robots[1])) if len(robots) == 2 else ("?", "?")
        self.time = d.get("first_time_s")
        self.count = d.get("collisions") or 0
        self.contact_time = d.get("contact_time_s")
        self.label = "collision %s-%s" % (self.a, self.b)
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
        self.collisions = []   # Collision, one per pair of summary.json collision_pairs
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
    def scenario_doc(self):
        """scenario.yaml parsed with PyYAML (a dict), or None: no file, no PyYAML, bad YAML,
        not a mapping. Parsed once."""
        if not hasattr(self, "_scenario_doc"):
            self._scenario_doc = _parse_yaml(self.scenario_text)
        return self._scenario_doc

    @property
    def title(self):
        s = str(self.summary.get("scenario", os.path.basename(os.path.abspath(self.dir))))
        status = self.summary.get("status", "?")
        if status != "ok":
            s += " [%s]" % status
        if self.incomplete:
            s += " [INCOMPLETE]"
        return s


def _parse_yaml(text):
    if text is None:
        return None
    try:
        import yaml
    except ImportError:
        return None
    try:
        doc = yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
    except Exception:  # noqa: BLE001  (any YAML error: the report shows the text verbatim)
        return None
    return doc if isinstance(doc, dict) else None


def load_run(directory):
    check_run_dir(directory)
    run = Run(directory)
    run.summary = read_summary(directory)
    srob = run.summary["robots"]

    tpath = os.path.join(directory, "timeseries.csv")
    header, a, _ = _read_csv(tpath)
    for c in TIMESERIES_REQUIRED:
        if c not in header:
            raise RunDirError("%s has no column %s" % (tpath, c))
    run.ts = {c: a[:, k] for k, c in enumerate(header)}
    run.ts_rows = len(a)
    if run.ts_rows == 0:
        raise RunDirError("%s has no samples" % tpath)
    _check_time(tpath, run.ts["t"])

    rpath = os.path.join(directory, "robots.csv")
    header, num, text = _read_csv(rpath, ("name", "model"), len(srob))
    for c in ROBOTS_REQUIRED:
        if c not in header:
            raise RunDirError("%s has no column %s" % (rpath, c))
    run.robots_rows = len(num)
    if run.robots_rows == 0:
        raise RunDirError("%s has no samples" % rpath)
    numeric_cols = [c for c in header if c not in ("name", "model")]
    ncol = {c: j for j, c in enumerate(numeric_cols)}
    ridx = num[:, ncol["robot"]]
    n = len(srob)
    if not np.all((ridx >= 0) & (ridx < n) & (ridx == np.floor(ridx))):
        k = int(np.nonzero(~((ridx >= 0) & (ridx < n) & (ridx == np.floor(ridx))))[0][0])
        raise RunDirError("%s line %d: robot %r is not an index 0..%d of summary.json robots"
                          % (rpath, k + 2, float(ridx[k]), n - 1))
    idx = ridx.astype(int)

    def group(prefix):
        ks = []
        while "%s_%d" % (prefix, len(ks)) in ncol:
            ks.append(ncol["%s_%d" % (prefix, len(ks))])
        return ks

    groups = {p: group(p) for p in ("q", "qd", "tau", "u", "theta_hat", "theta")}
    run.dofs = len(groups["q"])
    # Rows are ordered by time, then robot (docs/file-formats.md): robot i is then every
    # n-th row, a strided view; any other order is grouped by index.
    interleaved = len(idx) % n == 0 and np.array_equal(idx[:n], np.arange(n)) and \
        np.array_equal(idx.reshape(-1, n), np.broadcast_to(np.arange(n), (len(idx) // n, n)))
    for i in range(n):
        m = num[i::n] if interleaved else num[np.nonzero(idx == i)[0]]
        if len(m) == 0:
            raise RunDirError("%s has no rows for robot %d (%s)" % (rpath, i, srob[i]["name"]))
        r = RobotSeries(i, srob[i]["name"], srob[i]["model"])
        r.t = m[:, ncol["t"]]
        r.param_names = list(srob[i].get("param_names") or [])
        r.theta_true = list(srob[i].get("theta") or [])
        for p, ks in groups.items():
            arr = m[:, ks] if ks else np.zeros((len(m), 0))
            # drop trailing all-empty components (not applicable for this robot's model)
            while arr.shape[1] and np.all(np.isnan(arr[:, -1])):
                arr = arr[:, :-1]
            setattr(r, p, arr)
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
    _check_time(rpath, num[:, ncol["t"]])
    for k, (name, model) in enumerate(text):
        i = int(idx[k])
        if (name, model) != (srob[i]["name"], srob[i]["model"]):
            raise RunDirError("%s line %d: robot %d is %s (%s), summary.json robots[%d] says "
                              "%s (%s)" % (rpath, k + 2, i, name, model, i, srob[i]["name"],
                                           srob[i]["model"]))

    names = run.names
    run.events = [Event(e, names) for e in (run.summary.get("events") or [])]
    run.collisions = [Collision(c) for c in (run.summary.get("collision_pairs") or [])
                      if isinstance(c, dict) and isinstance(c.get("first_time_s"), (int, float))]
    for e in run.summary["graph"].get("edges") or []:
        run.edges.append((e[0], e[1], float(e[2]) if len(e) > 2 else 1.0))
    d = run.summary.get("delta_m")
    run.delta = float(d) if d is not None else None
    ypath = os.path.join(directory, "scenario.yaml")
    if os.path.isfile(ypath):
        with open(ypath, errors="replace") as f:
            run.scenario_text = f.read()
    return run
