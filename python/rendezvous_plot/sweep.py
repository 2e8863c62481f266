"""Figures of a `rendezvous sweep` output directory (docs/sweep.md).

    PYTHONPATH=/work/main/python /usr/bin/python3 -m rendezvous_plot.sweep DIR [-q]

Reads DIR/summary.csv and writes, for every swept key K, DIR/figures/sweep_K.png:
success rate (top) and median / 90th-percentile rendezvous time (bottom) against K,
one line per value of the other swept keys. Exit status: 0 written, 2 DIR is not
a finished sweep (no summary.csv), 3 matplotlib cannot be imported.
"""

import argparse
import csv
import os
import re
import sys

FIXED = ["runs", "successes", "success_rate", "median_rendezvous_time_s",
         "p90_rendezvous_time_s", "median_final_spread_m", "diverged",
         "sensing_disconnected", "max_peak_linear_speed_mps", "max_peak_angular_speed_radps",
         "median_final_total_distance_m", "median_peak_head_speed_mps", "median_control_effort_N2s"]


def read_summary(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
        f.seek(0)
        header = next(csv.reader(f))
    if not header or header[0] != "point" or header[-len(FIXED):] != FIXED:
        raise ValueError(f"{path} is not a sweep summary.csv")
    keys = header[1:len(header) - len(FIXED)]
    return keys, rows


def number(text):
    try:
        return float(text)
    except ValueError:
        return float("nan")


def slug(key):
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", key)


def plot_key(key, keys, rows, out_dir, Figure, FigureCanvasAgg):
    others = [k for k in keys if k != key]
    groups = {}
    for r in rows:
        label = ", ".join(f"{k.split('.')[-1]} = {r[k]}" for k in others) or "all runs"
        groups.setdefault(label, []).append(r)
    # A key with words (controller.law: adaptive, frozen, ...) is categorical: one
    # position per value, in the grid's order, labelled with the value.
    values = list(dict.fromkeys(r[key] for r in rows))
    categorical = any(number(v) != number(v) for v in values)

    def xpos(v):
        return float(values.index(v)) if categorical else number(v)

    fig = Figure(figsize=(7.0, 6.0))
    FigureCanvasAgg(fig)
    top, bottom = fig.subplots(2, 1, sharex=True)
    for i, (label, rs) in enumerate(groups.items()):
        rs = sorted(rs, key=lambda r: xpos(r[key]))
        x = [xpos(r[key]) for r in rs]
        color = f"C{i % 10}"
        top.plot(x, [100.0 * number(r["success_rate"]) for r in rs], "o-", color=color, label=label)
        med = [number(r["median_rendezvous_time_s"]) if r["median_rendezvous_time_s"] else float("nan") for r in rs]
        p90 = [number(r["p90_rendezvous_time_s"]) if r["p90_rendezvous_time_s"] else float("nan") for r in rs]
        bottom.plot(x, med, "o-", color=color, label=f"median, {label}")
        bottom.plot(x, p90, "s--", color=color, alpha=0.6, label=f"p90, {label}")
    runs = rows[0]["runs"] if rows else "?"
    top.set_ylabel("success rate [%]")
    top.set_ylim(-5, 105)
    top.set_title(f"{key}: {runs} runs per point")
    top.grid(True, alpha=0.3)
    top.legend(fontsize=7, loc="lower left")
    bottom.set_ylabel("rendezvous time [s]")
    bottom.set_xlabel(key)
    if categorical:
        bottom.set_xticks(range(len(values)))
        bottom.set_xticklabels(values)
    bottom.grid(True, alpha=0.3)
    bottom.legend(fontsize=6, ncol=2, loc="upper left")
    fig.tight_layout()
    path = os.path.join(out_dir, f"sweep_{slug(key)}.png")
    fig.savefig(path, dpi=120)
    return path


def main(argv=None):
    p = argparse.ArgumentParser(prog="rendezvous_plot.sweep", description=__doc__.splitlines()[0])
    p.add_argument("dir")
    p.add_argument("-q", action="store_true", help="print nothing on success")
    a = p.parse_args(argv)
    summary = os.path.join(a.dir, "summary.csv")
    if not os.path.isfile(summary):
        print(f"rendezvous plot sweep: error: {a.dir} is not a finished sweep (missing summary.csv)",
              file=sys.stderr)
        return 2
    try:
        keys, rows = read_summary(summary)
    except (ValueError, OSError, StopIteration) as e:
        print(f"rendezvous plot sweep: error: {e}", file=sys.stderr)
        return 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError as e:
        print(f"rendezvous plot sweep: warning: plotting needs matplotlib for {sys.executable} ({e}); "
              "no figures written", file=sys.stderr)
        return 3
    out_dir = os.path.join(a.dir, "figures")
    os.makedirs(out_dir, exist_ok=True)
    paths = [plot_key(k, keys, rows, out_dir, Figure, FigureCanvasAgg) for k in keys]
    if not keys:
        print("rendezvous plot sweep: no swept keys (seeds only); nothing to plot", file=sys.stderr)
    if not a.q:
        print(f"rendezvous plot sweep: wrote {len(paths)} figure(s) in {out_dir}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
