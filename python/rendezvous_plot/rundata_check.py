"""Stdlib-only checks of a run directory (no numpy needed): the files exist and
summary.json has the types docs/file-formats.md gives it.

Every failure is a RunDirError whose message is one line naming the file and,
for summary.json, the key path (`summary.json: robots[2].name must be a string,
got 3`)."""
import json
import math
import os

from . import RunDirError

REQUIRED_FILES = ("summary.json", "timeseries.csv", "robots.csv")

# Value kinds of summary.json (docs/file-formats.md).
NUMBER, INT, BOOL, STRING, LIST, OBJECT, NULL = ("number", "integer", "boolean", "string",
                                                 "list", "object", "null")

# key -> (required, accepted kinds). Keys not listed are ignored (the format may grow).
SUMMARY_KEYS = {
    "status": (True, (STRING,)),
    "robots": (True, (LIST,)),
    "graph": (True, (OBJECT,)),
    "format_version": (False, (INT,)),
    "scenario": (False, (STRING,)),
    "complete": (False, (BOOL,)),
    "message": (False, (STRING,)),
    "failed_robot": (False, (INT, NULL)),
    "failed_time_s": (False, (NUMBER, NULL)),
    "end_time_s": (False, (NUMBER, NULL)),
    "rendezvous_reached": (False, (BOOL,)),
    "rendezvous_time_s": (False, (NUMBER, NULL)),
    "rendezvous_at_end": (False, (BOOL,)),
    "events": (False, (LIST,)),
    "final_total_distance_m": (False, (NUMBER, NULL)),
    "final_spread_m": (False, (NUMBER, NULL)),
    "peak_speed_mps": (False, (LIST,)),
    # null in a fleet run's summary (docs/deployment.md: what the fleet does not measure)
    "max_theta_hat_norm": (False, (LIST, NULL)),
    "lyapunov_nonincreasing_without_switch": (False, (BOOL, NULL)),
    "lyapunov_max_increase": (False, (NUMBER, NULL)),
    "edge_switches": (False, (INT, NULL)),
    "steps": (False, (INT, NULL)),
    "rejected_steps": (False, (INT, NULL)),
    "wall_time_s": (False, (NUMBER, NULL)),
    "delta_m": (False, (NUMBER, NULL)),
    "control_effort_N2s": (False, (NUMBER, NULL)),
    "laws": (False, (LIST,)),
    "collisions": (False, (INT, NULL)),
    "first_collision_time_s": (False, (NUMBER, NULL)),
    "collision_pairs": (False, (LIST,)),
    "contact_time_s": (False, (NUMBER, NULL)),
    "min_clearance_m": (False, (NUMBER, NULL)),
}
ROBOT_KEYS = {
    "name": (True, (STRING,)),
    "model": (True, (STRING,)),
    "param_names": (False, (LIST,)),
    "theta": (False, (LIST,)),
    "state_names": (False, (LIST,)),
}
EVENT_KEYS = {
    "type": (True, (STRING,)),
    "time_s": (True, (NUMBER,)),
    "robot": (False, (INT, NULL)),
    "lost": (False, (BOOL, NULL)),
    "regained_time_s": (False, (NUMBER, NULL)),
}
# list key -> kind of every element
LIST_ITEMS = {"peak_speed_mps": (NUMBER, NULL), "laws": (STRING,), "max_theta_hat_norm": (NUMBER, NULL),
              "param_names": (STRING,), "theta": (NUMBER, NULL), "state_names": (STRING,)}


def check_run_dir(directory):
    """Raise RunDirError naming the first missing file."""
    if not os.path.isdir(directory):
        raise RunDirError("%s is not a rendezvous run output (not a directory)" % directory)
    for name in REQUIRED_FILES:
        if not os.path.isfile(os.path.join(directory, name)):
            raise RunDirError("%s is not a rendezvous run output (missing %s)"
                              % (directory, name))


_KINDS = ((type(None), NULL), (bool, BOOL), (int, INT), (float, NUMBER), (str, STRING),
          (list, LIST), (dict, OBJECT))  # bool before int: True is an int in Python


def kind_of(v):
    for t, kind in _KINDS:
        if isinstance(v, t):
            return kind
    return type(v).__name__


def _accepts(kinds, v):
    k = kind_of(v)
    if k == INT and NUMBER in kinds:
        return True
    if k == NUMBER and not math.isfinite(v):
        return False  # json accepts NaN/Infinity; the format never writes them
    return k in kinds


def _describe(v):
    text = json.dumps(v)
    return text if len(text) <= 40 else text[:37] + "..."


def _check_value(where, v, kinds):
    if not _accepts(kinds, v):
        raise RunDirError("%s must be %s, got %s" % (where, " or ".join(
            ("a finite number" if k == NUMBER else "an " + k if k[0] in "aeiou" else "a " + k)
            if k != NULL else "null" for k in kinds), _describe(v)))


def _path(where, key):
    return "%s.%s" % (where, key) if (":" in where) else "%s: %s" % (where, key)


def check_summary(path, summary):
    """Types of summary.json as docs/file-formats.md gives them; RunDirError otherwise."""
    if not isinstance(summary, dict):
        raise RunDirError("%s is not a JSON object (got %s)" % (path, kind_of(summary)))
    for key, (required, kinds) in SUMMARY_KEYS.items():
        if key not in summary:
            if required:
                raise RunDirError("%s has no key %s" % (path, key))
            continue
        _check_value(_path(path, key), summary[key], kinds)
        for k, item in enumerate(summary[key] if key in LIST_ITEMS and summary[key] is not None else ()):
            _check_value("%s[%d]" % (_path(path, key), k), item, LIST_ITEMS[key])
    robots = summary["robots"]
    if not robots:
        raise RunDirError("%s: robots is empty" % path)
    for i, r in enumerate(robots):
        where = "%s[%d]" % (_path(path, "robots"), i)
        _check_value(where, r, (OBJECT,))
        _check_fields(where, r, ROBOT_KEYS)
    for i, e in enumerate(summary.get("events") or []):
        where = "%s[%d]" % (_path(path, "events"), i)
        _check_value(where, e, (OBJECT,))
        _check_fields(where, e, EVENT_KEYS)
        r = e.get("robot")
        if isinstance(r, int) and not 0 <= r < len(robots):
            raise RunDirError("%s.robot is %d, but the run has robots 0..%d"
                              % (where, r, len(robots) - 1))
    graph = summary["graph"]
    where = _path(path, "graph")
    edges = graph.get("edges", [])
    _check_value(where + ".edges", edges, (LIST,))
    for k, e in enumerate(edges):
        ew = "%s.edges[%d]" % (where, k)
        if not (isinstance(e, list) and len(e) in (2, 3)
                and all(kind_of(x) == INT and 0 <= x < len(robots) for x in e[:2])
                and (len(e) == 2 or _accepts((NUMBER,), e[2]))):
            raise RunDirError("%s must be [i, j] or [i, j, weight] with robot indices "
                              "0..%d, got %s" % (ew, len(robots) - 1, _describe(e)))


def _check_fields(where, obj, keys):
    for key, (required, kinds) in keys.items():
        if key not in obj:
            if required:
                raise RunDirError("%s has no key %s" % (where, key))
            continue
        _check_value("%s.%s" % (where, key), obj[key], kinds)
        for k, item in enumerate(obj[key] if key in LIST_ITEMS else ()):
            _check_value("%s.%s[%d]" % (where, key, k), item, LIST_ITEMS[key])


def read_summary(directory):
    """summary.json of a run directory, parsed and type-checked."""
    path = os.path.join(directory, "summary.json")
    try:
        with open(path, "rb") as f:
            data = f.read()
        summary = json.loads(data.decode("utf-8"))
    except UnicodeDecodeError as e:
        raise RunDirError("%s is not UTF-8 text (byte %d)" % (path, e.start))
    except ValueError as e:
        raise RunDirError("%s is not valid JSON (%s)" % (path, e))
    check_summary(path, summary)
    return summary
