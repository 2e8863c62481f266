"""Command line: rendezvous plot DIR (also /usr/bin/python3 -m rendezvous_plot DIR)."""
import argparse
import io
import json
import os
import sys
import time

from . import (EXIT_FAILURE, EXIT_MISSING_DEPENDENCY, EXIT_OK, EXIT_USAGE, RunDirError,
               __version__)

PROG = "rendezvous plot"
FORMATS = ("png", "svg", "pdf")

EPILOG = """\
writes DIR/figures/<name>.<fmt> for the figures
  trajectories total_distance linear_velocity rendezvous_flag   (the paper's Figs. 4-7, 9-12)
  lyapunov theta_hat control_inputs                             (added)
DIR/figures/animation.mp4 (H.264; animation.gif when ffmpeg/H.264 is missing) and
DIR/report.html (self-contained, works offline).

exit status:
  0  figures (and report) written; warnings, e.g. GIF fallback or an incomplete run, go to stderr
  1  unexpected failure while plotting
  2  bad arguments, or DIR is not a readable rendezvous run output
  3  a plotting dependency (matplotlib or numpy) is missing: nothing was written;
     the caller may warn once and carry on
"""


def _parse_formats(text):
    fmts = [f.strip().lower() for f in text.split(",") if f.strip()]
    bad = [f for f in fmts if f not in FORMATS]
    if bad or not fmts:
        raise argparse.ArgumentTypeError("unknown format %r (choose from %s)"
                                         % (",".join(bad) or text, ",".join(FORMATS)))
    return fmts


def build_parser():
    ap = argparse.ArgumentParser(
        prog=PROG, description="Figures, animation and an offline HTML report for the output "
        "directory of `rendezvous run SCENARIO --out DIR`.", epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", metavar="DIR", help="run output directory (holds summary.json, "
                    "timeseries.csv, robots.csv, scenario.yaml)")
    ap.add_argument("--formats", type=_parse_formats, default=["png", "svg"],
                    help="comma-separated figure file formats from %s (default png,svg); the "
                    "report embeds PNG in any case" % ",".join(FORMATS))
    ap.add_argument("--no-animation", action="store_true", help="skip the animation")
    ap.add_argument("--no-report", action="store_true", help="skip DIR/report.html")
    ap.add_argument("--dpi", type=int, default=150, help="PNG resolution (default 150)")
    ap.add_argument("--lyapunov-scale", choices=("auto", "linear", "log"), default="auto",
                    help="y scale of the lyapunov figure; auto = log when V > 0 spans more "
                    "than two decades (default auto)")
    ap.add_argument("--video", choices=("embed", "link"), default="embed",
                    help="embed the animation in report.html as a data: URI (default) or "
                    "reference figures/animation.mp4 relatively")
    ap.add_argument("--timing", action="store_true",
                    help="print the time spent loading, on figures, animation and report")
    ap.add_argument("-q", "--quiet", action="store_true", help="print nothing on success")
    ap.add_argument("--version", action="version", version="rendezvous_plot " + __version__)
    return ap


def _warn(msg):
    print("%s: warning: %s" % (PROG, msg), file=sys.stderr)


def _error(msg):
    print("%s: error: %s" % (PROG, msg), file=sys.stderr)


def main(argv=None):
    args = build_parser().parse_args(argv)  # exits 2 on bad arguments
    d = args.dir
    try:
        # stdlib-only check first, so a wrong DIR is reported even without matplotlib
        from .rundata_check import check_run_dir
        check_run_dir(d)
    except RunDirError as e:
        _error(str(e))
        return EXIT_USAGE
    try:
        import numpy  # noqa: F401
        import matplotlib  # noqa: F401
        matplotlib.use("Agg")
    except ImportError as e:
        _warn("plotting needs numpy and matplotlib for %s (%s); no figures written"
              % (sys.executable, e))
        return EXIT_MISSING_DEPENDENCY
    try:
        return _run(args)
    except RunDirError as e:
        _error(str(e))
        return EXIT_USAGE
    except KeyboardInterrupt:
        _error("interrupted")
        return EXIT_FAILURE
    except Exception as e:  # noqa: BLE001
        import traceback
        if os.environ.get("RENDEZVOUS_PLOT_DEBUG"):
            traceback.print_exc()
        tb = traceback.extract_tb(e.__traceback__)[-1]
        _error("plotting failed: %s: %s (at %s:%d; set RENDEZVOUS_PLOT_DEBUG=1 for the "
               "traceback)" % (type(e).__name__, e, os.path.basename(tb.filename), tb.lineno))
        return EXIT_FAILURE


def _start_animation(run, figdir):
    """Forks a child that writes figures/animation.{mp4,gif}; returns (pid, read fd)."""
    from .animation import write_animation
    for stale in ("animation.mp4", "animation.gif"):
        p = os.path.join(figdir, stale)
        if os.path.exists(p):
            os.remove(p)
    sys.stdout.flush()
    sys.stderr.flush()
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # child
        os.close(r)
        code = EXIT_OK
        try:
            t0 = time.perf_counter()
            anim, nframes = write_animation(run, os.path.join(figdir, "animation"), warn=_warn)
            os.write(w, json.dumps([anim, nframes, time.perf_counter() - t0]).encode())
        except BaseException as e:  # reported by the parent as a plotting failure
            os.write(w, json.dumps({"error": "%s: %s" % (type(e).__name__, e)}).encode())
            code = EXIT_FAILURE
        finally:
            sys.stderr.flush()
            os._exit(code)
    os.close(w)
    return pid, r


def _join_animation(job):
    pid, r = job
    chunks = []
    while True:
        chunk = os.read(r, 65536)
        if not chunk:
            break
        chunks.append(chunk)
    os.close(r)
    _, status = os.waitpid(pid, 0)
    result = json.loads(b"".join(chunks).decode() or "null")
    if isinstance(result, dict) or not os.WIFEXITED(status) or os.WEXITSTATUS(status) != 0:
        why = result.get("error") if isinstance(result, dict) else "exit status %d" % status
        raise RuntimeError("animation failed: %s" % why)
    return result[0], result[1], result[2]


def _run(args):
    from .rundata import load_run
    from .figures import ALL_FIGURES, build_figures, save_figures

    timing = {}
    t0 = time.perf_counter()
    run = load_run(args.dir)
    timing["load"] = time.perf_counter() - t0
    notes = []
    if run.incomplete:
        msg = "%s holds an INCOMPLETE run (summary.json \"complete\": false); plotting the " \
              "partial data" % args.dir
        _warn(msg)
        notes.append(msg)
    if not run.robots:
        raise RunDirError("%s/robots.csv has no samples" % args.dir)
    figdir = os.path.join(args.dir, "figures")
    os.makedirs(figdir, exist_ok=True)

    # The animation is rendered in a forked child while this process draws the
    # figures: the two are independent and take about as long as each other.
    animation_job = None if args.no_animation else _start_animation(run, figdir)

    t0 = time.perf_counter()
    figs = build_figures(run, ALL_FIGURES, lyapunov_scale=args.lyapunov_scale)
    files = [f for f in args.formats if f != "png"]
    save_figures(figs, figdir, files, dpi=args.dpi)
    png = {}
    for name, fig in figs.items():
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=args.dpi)
        png[name] = buf.getvalue()
        if "png" in args.formats:
            with open(os.path.join(figdir, name + ".png"), "wb") as f:
                f.write(png[name])
    timing["figures"] = time.perf_counter() - t0
    written = len(figs) * len(args.formats)

    anim = None
    if animation_job is not None:
        anim, nframes, timing["animation"] = _join_animation(animation_job)

    report = None
    if not args.no_report:
        from .report import write_report
        t0 = time.perf_counter()
        svg = {n: "figures/%s.svg" % n for n in figs} if "svg" in args.formats else None
        report = write_report(run, os.path.join(args.dir, "report.html"), png, svg, anim,
                              video_mode=args.video, notes=notes)
        timing["report"] = time.perf_counter() - t0

    if not args.quiet:
        what = ["%d figure files in %s" % (written, figdir)]
        if anim:
            what.append("%s (%d frames)" % (anim, nframes))
        if report:
            what.append(report)
        print("%s: wrote %s" % (PROG, ", ".join(what)))
    if args.timing:
        print("%s: timing: %s" % (PROG, ", ".join("%s %.2f s" % kv for kv in timing.items())))
    return EXIT_OK
