"""Command line: rendezvous plot DIR (also /usr/bin/python3 -m rendezvous_plot DIR)."""
import argparse
import json
import os
import sys
import threading
import time

from . import (EXIT_FAILURE, EXIT_MISSING_DEPENDENCY, EXIT_OK, EXIT_USAGE, RunDirError,
               __version__)

PROG = "rendezvous plot"
FORMATS = ("png", "svg", "pdf")

EPILOG = """\
writes DIR/figures/<name>.<fmt> for the figures
  trajectories total_distance linear_velocity rendezvous_flag   (the paper's Figs. 4-7, 9-12)
  angular_velocity (teams with a heading) lyapunov theta_hat control_inputs  (added)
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
    ap.add_argument("--dpi", type=_positive_int, default=150,
                    help="PNG resolution in dots per inch (default 150)")
    ap.add_argument("--style", choices=("default", "paper"), default="default",
                    help="paper: 3.5 in wide figures, serif 8 pt text for one column of a "
                    "two-column paper (default: default)")
    ap.add_argument("--titles", action="store_true",
                    help="put a title (what the figure shows, the scenario) on every figure; "
                    "without it figures have none, ready for a caption")
    ap.add_argument("--no-animation", action="store_true", help="skip the animation")
    ap.add_argument("--no-report", action="store_true", help="skip DIR/report.html")
    ap.add_argument("--lyapunov-scale", choices=("auto", "linear", "log"), default="auto",
                    help="y scale of the lyapunov figure; auto = log when V > 0 spans more "
                    "than two decades (default auto)")
    ap.add_argument("--video", choices=("embed", "link"), default="embed",
                    help="embed the animation in report.html as a data: URI (default) or "
                    "reference figures/animation.mp4 relatively")
    ap.add_argument("--timing", action="store_true",
                    help="print the time spent loading, on figures, animation and report")
    ap.add_argument("-q", "--quiet", action="store_true",
                    help="print nothing on success (no progress either)")
    ap.add_argument("--version", action="version", version="rendezvous_plot " + __version__)
    return ap


def _positive_int(text):
    try:
        v = int(text)
    except ValueError:
        v = 0
    if v <= 0 or v > 2400:
        raise argparse.ArgumentTypeError("expected a whole number of dots per inch in 1..2400, "
                                         "got %r" % text)
    return v


def _warn(msg):
    print("%s: warning: %s" % (PROG, msg), file=sys.stderr)


def _error(msg):
    print("%s: error: %s" % (PROG, msg), file=sys.stderr)


def main(argv=None):
    args = build_parser().parse_args(argv)  # exits 2 on bad arguments
    d = args.dir
    try:
        # stdlib-only check first, so a wrong DIR is reported even without matplotlib
        from .rundata_check import check_run_dir, read_summary
        check_run_dir(d)
        read_summary(d)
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


def _workers():
    try:
        return max(1, min(4, len(os.sched_getaffinity(0))))
    except (AttributeError, OSError):
        return max(1, min(4, os.cpu_count() or 1))


class _Tasks:
    """The work of one plot (the animation and every figure), shared by this process and
    forked helpers: each takes the next task from a counter in shared memory, so a
    helper that finishes the animation early goes on with figures."""

    # Longest first, so that the two processes end together: the animation, then the
    # figures with most panels (measured: each panel costs about as much as a figure).
    FIRST = ("control_inputs", "theta_hat", "rendezvous_flag", "trajectories")

    def __init__(self, names, animation):
        import multiprocessing
        first = [n for n in self.FIRST if n in names]
        self.tasks = (["animation"] if animation else []) + first + \
            [n for n in names if n not in first]
        self.counter = multiprocessing.Value("i", 0)

    def take(self):
        with self.counter.get_lock():
            k = self.counter.value
            self.counter.value += 1
        return self.tasks[k] if k < len(self.tasks) else None


class _Plotter:
    """Runs the tasks: the animation writes figures/animation.*, a figure writes its files
    and hands back its PNG for the report. Helpers send results over a pipe:
    `f <done> <total>` (animation frames), `a <json>` (animation result),
    `g <name> <n>` then n bytes of PNG, `e <json>` (an error)."""

    def __init__(self, args, run, figdir, look, progress):
        self.args, self.run, self.figdir, self.look = args, run, figdir, look
        self.progress = progress
        self.png = {}
        self.anim = None
        self.errors = []
        self.fig_step = None
        self.anim_step = None
        self.lock = threading.Lock()

    # --- one task, in whichever process takes it
    def do(self, task, send):
        if task == "animation":
            from .animation import write_animation
            t0 = time.perf_counter()

            def on_frame(done, total):
                send(b"f %d %d\n" % (done, total))

            path, n = write_animation(self.run, os.path.join(self.figdir, "animation"),
                                      warn=_warn, on_frame=on_frame)
            send(b"a " + json.dumps([path, n, time.perf_counter() - t0]).encode() + b"\n")
            return
        from .figures import build_figure, render
        a = self.args
        fig = build_figure(self.run, task, self.look)
        fmts = ["png"] + [f for f in a.formats if f != "png"]
        png = None
        for fmt in fmts:
            if fmt == "png" and a.no_report and "png" not in a.formats:
                continue
            data = render(fig, fmt, self.look, a.dpi)
            if fmt == "png":
                png = data
            if fmt in a.formats:
                with open(os.path.join(self.figdir, "%s.%s" % (task, fmt)), "wb") as f:
                    f.write(data)
        send(b"g %s %d\n" % (task.encode(), len(png) if png is not None else -1)
             + (png or b""))

    # --- messages, from this process or a helper's pipe
    def receive(self, kind, payload, blob=None):
        with self.lock:
            if kind == "f":
                done, total = (int(x) for x in payload.split())
                self.anim_step.total = total
                self.progress.set(self.anim_step, done)
            elif kind == "a":
                self.anim = json.loads(payload)
                self.progress.finish(self.anim_step)
            elif kind == "g":
                name = payload.split()[0]
                if blob is not None:
                    self.png[name] = blob
                self.progress.advance(self.fig_step)
            elif kind == "e":
                self.errors.append(json.loads(payload))

    def _local_send(self, msg):
        kind, _, rest = msg.partition(b" ")
        if kind == b"g":
            head, _, blob = rest.partition(b"\n")
            name, n = head.split()
            self.receive("g", name.decode(), blob if int(n) >= 0 else None)
        else:
            self.receive(kind.decode(), rest.rstrip(b"\n").decode())

    def _read_helper(self, fd):
        with os.fdopen(fd, "rb") as f:
            while True:
                line = f.readline()
                if not line:
                    break
                kind, _, rest = line.rstrip(b"\n").partition(b" ")
                if kind == b"g":
                    name, n = rest.split()
                    blob = f.read(int(n)) if int(n) >= 0 else None
                    self.receive("g", name.decode(), blob)
                else:
                    self.receive(kind.decode(), rest.decode())

    def run_all(self, names):
        tasks = _Tasks(names, not self.args.no_animation)
        if not self.args.no_animation:
            self.anim_step = self.progress.start("animation", 1, "frames")
            for stale in ("animation.mp4", "animation.gif"):
                p = os.path.join(self.figdir, stale)
                if os.path.exists(p):
                    os.remove(p)
        self.fig_step = self.progress.start("figures", len(names))
        _warm_up(self.look)  # shared by the helpers after fork
        helpers = []
        for _ in range(min(_workers(), len(tasks.tasks)) - 1):
            sys.stdout.flush()
            sys.stderr.flush()
            r, w = os.pipe()
            pid = os.fork()
            if pid == 0:  # helper
                os.close(r)
                code = EXIT_OK

                def send(msg, w=w):
                    view = memoryview(msg)
                    while view:
                        view = view[os.write(w, view):]

                try:
                    task = tasks.take()
                    while task is not None:
                        self.do(task, send)
                        task = tasks.take()
                except BaseException as e:  # reported by the parent
                    send(b"e " + json.dumps(_describe(e)).encode() + b"\n")
                    code = EXIT_FAILURE
                finally:
                    sys.stderr.flush()
                    os._exit(code)
            os.close(w)
            reader = threading.Thread(target=self._read_helper, args=(r,), daemon=True)
            reader.start()
            helpers.append((pid, reader))
        try:
            task = tasks.take()
            while task is not None:
                self.do(task, self._local_send)
                task = tasks.take()
        finally:
            for pid, reader in helpers:
                _, status = os.waitpid(pid, 0)
                reader.join()
                if not (os.WIFEXITED(status) and os.WEXITSTATUS(status) == 0) and \
                        not self.errors:
                    self.errors.append("a plotting helper process ended with status %d"
                                       % status)
        if self.errors:
            raise RuntimeError(self.errors[0])
        self.progress.finish(self.fig_step)


def _describe(e):
    import traceback
    tb = traceback.extract_tb(e.__traceback__)
    where = " (at %s:%d)" % (os.path.basename(tb[-1].filename), tb[-1].lineno) if tb else ""
    return "%s: %s%s" % (type(e).__name__, e, where)


def _warm_up(look):
    """Build matplotlib's mathtext grammar once, before the helpers fork (about 0.1 s
    that each process would otherwise pay again)."""
    import matplotlib
    from matplotlib.mathtext import MathTextParser
    with matplotlib.rc_context(look.s["rc"]):
        MathTextParser("path").parse(r"$\hat\theta_i$", 72)


def _run(args):
    from .rundata import load_run
    from .progress import Progress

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
    figdir = os.path.join(args.dir, "figures")
    os.makedirs(figdir, exist_ok=True)
    # RENDEZVOUS_PLOT_PROGRESS_INTERVAL: seconds between progress lines and before the
    # first (tests shorten it; default: a line every 3 s in a log, from 1 s on a terminal)
    interval = os.environ.get("RENDEZVOUS_PLOT_PROGRESS_INTERVAL")
    kw = {"delay": float(interval), "log_interval": float(interval),
          "tty_interval": float(interval)} if interval else {}
    progress = Progress(PROG, quiet=args.quiet, **kw)
    try:
        return _plot(args, run, figdir, notes, timing, progress)
    finally:
        progress.close()


def _plot(args, run, figdir, notes, timing, progress):
    from .figures import ALL_FIGURES, Look, applicable
    t0 = time.perf_counter()
    look = Look(style=args.style, titles=args.titles, lyapunov_scale=args.lyapunov_scale,
                dpi=args.dpi)
    names = applicable(run, ALL_FIGURES)
    plotter = _Plotter(args, run, figdir, look, progress)
    plotter.run_all(names)
    timing["figures_and_animation"] = time.perf_counter() - t0
    png = {n: plotter.png[n] for n in names if n in plotter.png}
    written = len(names) * len(args.formats)
    anim = nframes = None
    if plotter.anim is not None:
        anim, nframes, timing["animation"] = plotter.anim

    report = None
    if not args.no_report:
        from .report import write_report
        t0 = time.perf_counter()
        step = progress.start("report", 1)
        svg = {n: "figures/%s.svg" % n for n in names} if "svg" in args.formats else None
        report = write_report(run, os.path.join(args.dir, "report.html"), png, svg, anim,
                              video_mode=args.video, notes=notes)
        progress.finish(step)
        timing["report"] = time.perf_counter() - t0
    progress.close()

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
